// Solid: the marker-particle solid of docs/method.md, the owner of its parts,
// each with one job:
//
//   ParticleMotion   v^n at the particles, the AB2 move, the migration
//   Kinematics       F, B and sigma_p at the particles, the reference map or
//                    the velocity-gradient model (KinematicsFactory)
//   Contact          gaps and repulsion between bodies and walls
//   SolidToMesh      the stress on faces, phi, rho, mu, the body force
//   diagnoseSolid    what the monitors report (SolidDiagnostics)
//
// They share a SolidWorkspace (work layout and halo, transfer, deposit
// groups) and the material table (Materials). stages() lists the solid's
// part of the step as data, in step order:
//
//   before the fluid step:  particle_velocity, the model's (L^n)
//   after the correction:   the model's (B^{n+1}), particle_move, migration,
//                           the model's (X to cells, F), particle_stress,
//                           contact (contact on), solid_to_mesh
//
// update() runs what follows from the particles (a fresh start, a restart
// and a rebalance rebuild with it). All calls are collective.
#pragma once

#include "core/base/Comm.hpp"
#include "core/solid/Contact.hpp"
#include "core/solid/Kinematics.hpp"
#include "core/solid/Materials.hpp"
#include "core/solid/ParticleMotion.hpp"
#include "core/solid/SolidDiagnostics.hpp"
#include "core/solid/SolidToMesh.hpp"
#include "core/solid/SolidWorkspace.hpp"
#include "core/solid/StressRoughness.hpp"
#include "core/state/CaseParameters.hpp"
#include "core/state/SimulationState.hpp"
#include "cube/BoundaryFill.hpp"
#include "cube/HaloExchanger.hpp"

#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace cubefsi {

class DeformationGradient;

// The sections of a case the solid reads (copied where kept).
struct SolidSections {
    const std::vector<SolidConfig>& solids;
    const SolidModelConfig& model;
    const ContactConfig& contact;
    const FluidConfig& fluid;       // the fluid's part of the mixture
    const BoundaryConfig& boundary; // which faces bodies touch
};

inline SolidSections solidSections(const CaseConfig& c) {
    return SolidSections{c.solids, c.solidModel, c.contact, c.fluid, c.boundary};
}

// A stage of the step that the solid runs.
struct SolidStage {
    std::string id;    // stable, for timing.json and scripts
    std::string label; // for people
    std::function<void(double dt)> run;
};

enum class SolidPhase { BeforeFluid, AfterFluid };

class Solid {
public:
    // halo and boundary: the state's.
    Solid(const SolidSections& sections, SimulationState& state, const Comm& comm,
          HaloExchanger& halo, BoundaryFill& boundary);

    // Seeds every body (deterministic, rank-independent), then update().
    void initialise();
    // The solid's stages of one phase of the step, in order (see above). The
    // Solid must outlive the returned calls.
    std::vector<SolidStage> stages(SolidPhase phase);
    // Runs the stages of a phase (tests that move the solid without the fluid).
    void runStages(SolidPhase phase, double dt);
    // The migration stage: particles to the cubes that hold them now, and the
    // deposit groups for their positions.
    void migrateParticles();
    // Everything the particles imply: the model's cell stages, the stress,
    // contact and the mesh fields (the particles may have changed in any way).
    void update();
    // The bodies' initial velocities (solids[].velocity) in the cells they
    // cover, as the mixture's mass-averaged velocity; after update().
    void imposeBodyVelocities(Field& velocity);

    // The fastest elastic wave speed over the bodies (0: none).
    double maxWaveSpeed() const { return cubefsi::maxWaveSpeed(m_materials); }
    // The monitors' view of the solid; measures the gaps first when the
    // contact stage did not run for the particles now.
    SolidDiagnostics diagnostics();
    // The roughness of the particles' stress near the bodies' boundaries and
    // inside (StressRoughness).
    StressQuality stressQuality() { return m_roughness.measure(m_comm); }

    // Output: F at the cells and its mask (null when the model has none), X
    // at cell centres (local; zero without a reference map).
    const DeformationGradient* cellDeformation() const { return m_kinematics->cellDeformation(); }
    void referenceMapAtCells(Field& out) const { m_kinematics->referenceMapAtCells(out); }
    // Particles that found no valid cell for F in the last stress (collective sum).
    long long unsupportedParticles() const { return m_kinematics->unsupportedParticles(); }

private:
    void particleStress() { m_kinematics->particleStress(m_materials); }
    void contact() { m_contact.update(m_motion.moves()); }
    void solidToMesh();

    SimulationState& m_state;
    Comm m_comm;
    std::vector<SolidConfig> m_solids;
    std::vector<Material> m_materials;
    SolidWorkspace m_work;
    ParticleMotion m_motion;
    std::unique_ptr<Kinematics> m_kinematics;
    Contact m_contact;
    SolidToMesh m_toMesh;
    StressRoughness m_roughness;
};

} // namespace cubefsi
