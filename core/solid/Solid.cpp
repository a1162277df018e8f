#include "core/solid/Solid.hpp"

#include "core/base/Error.hpp"
#include "core/solid/KinematicsFactory.hpp"
#include "core/state/SolidSeeding.hpp"

namespace cubefsi {

Solid::Solid(const SolidSections& sections, SimulationState& state, const Comm& comm,
             HaloExchanger& halo, BoundaryFill& boundary)
    : m_state(state), m_comm(comm), m_solids(sections.solids),
      m_materials(
          makeMaterials(sections.solids, sections.model.artificialViscosity, state.grid().dx())),
      m_work(state, comm, static_cast<int>(sections.solids.size()),
             sections.model.volumeFractionKernel),
      m_motion(sections.model.particleVelocity, state, comm, halo, boundary, m_work.transfer),
      m_kinematics(makeKinematics(sections.model, static_cast<int>(sections.solids.size()), state,
                                  comm, m_work, boundary)),
      m_contact(sections.solids, sections.contact, sections.boundary, state, comm, m_work,
                boundary),
      m_toMesh(sections.model, sections.fluid, sections.contact.enabled, state, halo, boundary,
               m_work, m_materials),
      m_roughness(sections.solids, state, m_work.layout, m_work.halo, boundary, m_work.transfer) {}

void Solid::initialise() {
    seedSolids(m_solids, m_state.grid(), m_state.partition(), m_state.particles);
    if (m_state.particles.globalCount(m_comm) == 0) {
        throw InputError(
            "solids: no particle was seeded; every body lies outside the domain or is thinner "
            "than the particle spacing");
    }
    update();
}

std::vector<SolidStage> Solid::stages(SolidPhase phase) {
    const std::vector<KinematicsStage> model = m_kinematics->stages();
    std::vector<SolidStage> list;
    const auto addModel = [&](KinematicsPlace place) {
        for (const KinematicsStage& s : model) {
            if (s.place == place) {
                list.push_back({s.id, s.label, s.run});
            }
        }
    };
    if (phase == SolidPhase::BeforeFluid) {
        list.push_back({"particle_velocity", "particle velocity (v^n at x^n)",
                        [this](double) { m_motion.sampleVelocity(); }});
        addModel(KinematicsPlace::AfterParticleVelocity);
        return list;
    }
    addModel(KinematicsPlace::BeforeParticleMove);
    list.push_back(
        {"particle_move", "particle move (AB2)", [this](double dt) { m_motion.move(dt); }});
    list.push_back({"migration", "particle migration", [this](double) { migrateParticles(); }});
    addModel(KinematicsPlace::AfterMigration);
    list.push_back({"particle_stress", "sigma on particles", [this](double) { particleStress(); }});
    if (m_contact.forcesOn()) {
        list.push_back({"contact", "contact gaps and forces", [this](double) { contact(); }});
    }
    list.push_back(
        {"solid_to_mesh", "stress and phi to the mesh", [this](double) { solidToMesh(); }});
    return list;
}

void Solid::runStages(SolidPhase phase, double dt) {
    for (const SolidStage& stage : stages(phase)) {
        stage.run(dt);
    }
}

void Solid::migrateParticles() {
    m_motion.migrate();
    m_work.updateGroups(m_state.particles, m_comm);
}

void Solid::update() {
    m_work.updateGroups(m_state.particles, m_comm);
    m_contact.invalidate(); // the particles may have changed without a move
    for (const KinematicsStage& s : m_kinematics->stages()) {
        if (s.place == KinematicsPlace::AfterMigration) {
            s.run(0.0);
        }
    }
    particleStress();
    if (m_contact.forcesOn()) {
        contact();
    }
    solidToMesh();
}

void Solid::solidToMesh() {
    m_toMesh.write(m_contact.forcePerVolume());
}

void Solid::imposeBodyVelocities(Field& velocity) {
    std::vector<std::array<double, 3>> velocities;
    for (const SolidConfig& s : m_solids) {
        velocities.push_back(s.velocity);
    }
    m_toMesh.imposeBodyVelocities(velocities, velocity);
}

SolidDiagnostics Solid::diagnostics() {
    if (!m_contact.current(m_motion.moves())) {
        contact();
    }
    return diagnoseSolid(m_state, m_comm, m_contact, m_toMesh.bodyClippedVolume());
}

} // namespace cubefsi
