#include "particles/ParticleSet.hpp"

#include "core/base/Error.hpp"

#include <algorithm>
#include <bit>
#include <numeric>
#include <utility>

namespace cubefsi {

namespace {

std::int64_t word(Real v) {
    return std::bit_cast<std::int64_t>(v);
}
Real real(std::int64_t w) {
    return std::bit_cast<Real>(w);
}

template <class T> void compactArray(std::vector<T>& v, std::span<const std::uint8_t> keep) {
    std::size_t out = 0;
    for (std::size_t p = 0; p < v.size(); ++p) {
        if (keep[p] != 0) {
            v[out++] = v[p];
        }
    }
    v.resize(out);
}

template <class T> void permuteArray(std::vector<T>& v, const std::vector<std::size_t>& order) {
    std::vector<T> sorted(v.size());
    for (std::size_t p = 0; p < order.size(); ++p) {
        sorted[p] = v[order[p]];
    }
    v.swap(sorted);
}

} // namespace

template <class Fn> void ParticleSet::forEachArray(Fn&& fn) {
    fn(m_id);
    fn(m_body);
    for (auto& a : m_x) {
        fn(a);
    }
    for (auto& a : m_refMap) {
        fn(a);
    }
    fn(m_volume);
    for (auto& a : m_vPrev) {
        fn(a);
    }
    for (auto& a : m_wrapShift) {
        fn(a);
    }
    for (auto& a : m_cauchyGreen) {
        fn(a);
    }
    for (auto& a : m_cauchyGreenRate) {
        fn(a);
    }
    for (auto& a : m_defGrad) {
        fn(a);
    }
    for (auto& a : m_sigma) {
        fn(a);
    }
}

void ParticleSet::reserve(std::size_t n) {
    forEachArray([n](auto& v) { v.reserve(n); });
}

void ParticleSet::clear() {
    forEachArray([](auto& v) { v.clear(); });
}

void ParticleSet::pushWorkDefaults() {
    // An undeformed particle: F = I, sigma = 0, until the solid model runs.
    for (int c = 0; c < kDefGradComponents; ++c) {
        m_defGrad[idx(c)].push_back(c % 4 == 0 ? 1.0 : 0.0);
    }
    for (auto& s : m_sigma) {
        s.push_back(0.0);
    }
}

void ParticleSet::push(const Particle& particle) {
    m_id.push_back(particle.id);
    m_body.push_back(particle.body);
    for (int a = 0; a < 3; ++a) {
        m_x[idx(a)].push_back(particle.x[a]);
        m_refMap[idx(a)].push_back(particle.X[a]);
        m_vPrev[idx(a)].push_back(particle.vPrev[a]);
        m_wrapShift[idx(a)].push_back(particle.wrapShift[a]);
    }
    m_volume.push_back(particle.volume);
    for (std::size_t c = 0; c < kCauchyGreenComponents; ++c) {
        m_cauchyGreen[c].push_back(particle.leftCauchyGreen[c]);
        m_cauchyGreenRate[c].push_back(particle.cauchyGreenRatePrev[c]);
    }
    pushWorkDefaults();
}

void ParticleSet::append(const ParticleSet& from, std::size_t p) {
    m_id.push_back(from.m_id[p]);
    m_body.push_back(from.m_body[p]);
    for (std::size_t a = 0; a < 3; ++a) {
        m_x[a].push_back(from.m_x[a][p]);
        m_refMap[a].push_back(from.m_refMap[a][p]);
        m_vPrev[a].push_back(from.m_vPrev[a][p]);
        m_wrapShift[a].push_back(from.m_wrapShift[a][p]);
    }
    m_volume.push_back(from.m_volume[p]);
    for (std::size_t c = 0; c < kCauchyGreenComponents; ++c) {
        m_cauchyGreen[c].push_back(from.m_cauchyGreen[c][p]);
        m_cauchyGreenRate[c].push_back(from.m_cauchyGreenRate[c][p]);
    }
    pushWorkDefaults();
}

Particle ParticleSet::particle(std::size_t p) const {
    Particle q;
    q.id = m_id[p];
    q.body = m_body[p];
    for (std::size_t a = 0; a < 3; ++a) {
        q.x[static_cast<int>(a)] = m_x[a][p];
        q.X[static_cast<int>(a)] = m_refMap[a][p];
        q.vPrev[static_cast<int>(a)] = m_vPrev[a][p];
        q.wrapShift[static_cast<int>(a)] = m_wrapShift[a][p];
    }
    q.volume = m_volume[p];
    for (std::size_t c = 0; c < kCauchyGreenComponents; ++c) {
        q.leftCauchyGreen[c] = m_cauchyGreen[c][p];
        q.cauchyGreenRatePrev[c] = m_cauchyGreenRate[c][p];
    }
    return q;
}

void ParticleSet::setPosition(std::size_t p, const Vec3& x) {
    for (std::size_t a = 0; a < 3; ++a) {
        m_x[a][p] = x[static_cast<int>(a)];
    }
}

void ParticleSet::compact(std::span<const std::uint8_t> keep) {
    if (keep.size() != size()) {
        throw InternalError("ParticleSet::compact: one keep flag per particle expected");
    }
    forEachArray([keep](auto& v) { compactArray(v, keep); });
}

bool ParticleSet::isSortedById() const {
    return std::adjacent_find(m_id.begin(), m_id.end(),
                              [](GlobalId a, GlobalId b) { return a >= b; }) == m_id.end();
}

void ParticleSet::sortById() {
    if (std::is_sorted(m_id.begin(), m_id.end())) {
        return;
    }
    std::vector<std::size_t> order(size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    // Ties (duplicate ids are a bug elsewhere) keep their order, so even then
    // the result is deterministic.
    std::stable_sort(order.begin(), order.end(),
                     [this](std::size_t a, std::size_t b) { return m_id[a] < m_id[b]; });
    forEachArray([&order](auto& v) { permuteArray(v, order); });
}

void ParticleSet::pack(std::size_t begin, std::size_t end, std::int64_t* out) const {
    for (std::size_t p = begin; p < end; ++p) {
        *out++ = m_id[p];
        *out++ = m_body[p];
        for (std::size_t a = 0; a < 3; ++a) {
            *out++ = word(m_x[a][p]);
        }
        for (std::size_t a = 0; a < 3; ++a) {
            *out++ = word(m_refMap[a][p]);
        }
        *out++ = word(m_volume[p]);
        for (std::size_t a = 0; a < 3; ++a) {
            *out++ = word(m_vPrev[a][p]);
        }
        for (std::size_t a = 0; a < 3; ++a) {
            *out++ = word(m_wrapShift[a][p]);
        }
        for (std::size_t c = 0; c < kCauchyGreenComponents; ++c) {
            *out++ = word(m_cauchyGreen[c][p]);
        }
        for (std::size_t c = 0; c < kCauchyGreenComponents; ++c) {
            *out++ = word(m_cauchyGreenRate[c][p]);
        }
    }
}

void ParticleSet::unpack(const std::int64_t* in, std::size_t count) {
    // Grow geometrically: migration unpacks one particle at a time, and an
    // exact reserve per call would reallocate on every particle.
    if (size() + count > m_id.capacity()) {
        reserve(std::max(size() + count, 2 * m_id.capacity()));
    }
    for (std::size_t n = 0; n < count; ++n) {
        m_id.push_back(*in++);
        m_body.push_back(static_cast<int>(*in++));
        for (std::size_t a = 0; a < 3; ++a) {
            m_x[a].push_back(real(*in++));
        }
        for (std::size_t a = 0; a < 3; ++a) {
            m_refMap[a].push_back(real(*in++));
        }
        m_volume.push_back(real(*in++));
        for (std::size_t a = 0; a < 3; ++a) {
            m_vPrev[a].push_back(real(*in++));
        }
        for (std::size_t a = 0; a < 3; ++a) {
            m_wrapShift[a].push_back(real(*in++));
        }
        for (std::size_t c = 0; c < kCauchyGreenComponents; ++c) {
            m_cauchyGreen[c].push_back(real(*in++));
        }
        for (std::size_t c = 0; c < kCauchyGreenComponents; ++c) {
            m_cauchyGreenRate[c].push_back(real(*in++));
        }
        pushWorkDefaults();
    }
}

} // namespace cubefsi
