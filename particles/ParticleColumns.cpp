// The per-particle value arrays of the transfers (ParticleValues) and the
// columns a deposit reads (ParticleColumns), declared in Transfer.hpp.
#include "core/base/Error.hpp"
#include "particles/Transfer.hpp"

namespace cubefsi {

// ---------------------------------------------------------------- ParticleValues

void ParticleValues::resize(const ParticleContainer& particles, int numComponents) {
    if (numComponents < 0) {
        throw InternalError("ParticleValues::resize: negative component count");
    }
    m_numComponents = numComponents;
    const auto sets = static_cast<std::size_t>(particles.numSets());
    m_sizes.resize(sets);
    m_data.resize(sets);
    for (std::size_t l = 0; l < sets; ++l) {
        m_sizes[l] = particles.set(static_cast<int>(l)).size();
        m_data[l].resize(m_sizes[l] * static_cast<std::size_t>(numComponents));
    }
}

std::span<Real> ParticleValues::values(int set, int comp) {
    const auto l = static_cast<std::size_t>(set);
    return {m_data[l].data() + static_cast<std::size_t>(comp) * m_sizes[l], m_sizes[l]};
}

std::span<const Real> ParticleValues::values(int set, int comp) const {
    const auto l = static_cast<std::size_t>(set);
    return {m_data[l].data() + static_cast<std::size_t>(comp) * m_sizes[l], m_sizes[l]};
}

// --------------------------------------------------------------- ParticleColumns

ParticleColumns::ParticleColumns(const ParticleContainer& particles)
    : m_particles(&particles), m_numSets(particles.numSets()) {}

template <class Get> void ParticleColumns::addComponent(Get&& get) {
    for (int l = 0; l < m_numSets; ++l) {
        m_spans.push_back(get(l));
    }
    ++m_numComponents;
}

void ParticleColumns::addPositions(int count) {
    for (int a = 0; a < count; ++a) {
        addComponent([&](int l) { return m_particles->set(l).x(a); });
    }
}

void ParticleColumns::addReferenceMap(int count) {
    for (int a = 0; a < count; ++a) {
        addComponent([&](int l) { return m_particles->set(l).refMap(a); });
    }
}

void ParticleColumns::addStress(int component) {
    addComponent([&](int l) { return m_particles->set(l).sigma(component); });
}

void ParticleColumns::addValues(const ParticleValues& values, int comp) {
    if (values.numSets() != m_numSets || comp < 0 || comp >= values.numComponents()) {
        throw InternalError("ParticleColumns::addValues: values do not fit this container");
    }
    addComponent([&](int l) { return values.values(l, comp); });
}

} // namespace cubefsi
