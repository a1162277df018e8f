// SolidModel: the marker-particle solid of docs/method.md, one call per
// stage of the step (Simulation::step runs them in this order):
//
//   sampleVelocity()              v^n_p = U_f^n at x^n_p (or the cell velocity),
//                                 before the fluid step overwrites U_f^n
//   moveParticles(dt)             x^{n+1} = x^n + dt (3/2 v^n - 1/2 v^{n-1}) (AB2
//                                 as the paper's eq. 10, variable-dt weights,
//                                 Euler first), kept inside walls
//   migrateParticles()            to the cubes (and ranks) that now hold them
//   referenceMapToCells()         X at cell centres from the particles
//   deformationGradientAtCells()  F^-1 = dX/dx at cells, F (valid cells,
//                                 extended two cells)
//   particleStress()              F at particles (masked), sigma_p = G (B - I),
//                                 B = F F^T
//   solidToMesh()                 stress on faces (normalised inside the
//                                 solid), phi -> rho, mu
//
// update() runs the last four (a restart or a rebalance rebuilds with it).
//
// F at cells comes from core/solid/DeformationGradient (differences of the
// particles' mean maps, exact for affine maps, extended two cells).
//
// With solid_model.deformation: velocity_gradient the particles carry B
// instead (core/solid/VelocityGradientModel): sampleVelocity() also samples
// L = grad u, moveParticles() advances B with it, the two cell stages do
// nothing (usesReferenceMap() is false), and particleStress() takes
// sigma_p = G (B - I) from the particle's B; its F work array then holds the
// Cholesky factor of B, a deformation gradient with that B (the model does
// not know the rotation), so det F = sqrt(det B) as in the other model.
// Either way the particle's B is left in ParticleSet::leftCauchyGreen.
//
// The solid stress reaches the fluid through state.solidStress on faces.
// Default (solid_model.stress_transfer: cells): sigma_c = (sum w sigma_p /
// sum w) min(phi_c, 1) at the cells (tent weights, phi_c = sum w V_p / V)
// and each face the mean of its two cells, so the force, the compact
// divergence of the face values, is the central divergence of sigma_c: the
// adjoint of the central differences that give F, blind like them to the
// grid-scale (odd-even) velocity. Option `faces`: sigma_f = (sum w sigma_p /
// sum w) min(phi_f, 1) per face family; it forces the odd-even velocity, and
// the discrete system gains energy that way (docs/verification.md, S4). Both
// normalise inside the solid, so particle-density noise does not become
// force. All calls are collective.
#pragma once

#include "core/state/CaseParameters.hpp"
#include "core/solid/BodyContact.hpp"
#include "core/solid/BodyGroups.hpp"
#include "core/solid/CellWallContact.hpp"
#include "core/solid/DeformationGradient.hpp"
#include "core/solid/StressRoughness.hpp"
#include "core/solid/VelocityGradientModel.hpp"
#include "core/state/SimulationState.hpp"
#include "core/base/Comm.hpp"
#include "cube/BoundaryFill.hpp"
#include "cube/HaloExchanger.hpp"
#include "particles/Migration.hpp"
#include "particles/Transfer.hpp"

#include <memory>
#include <vector>

namespace cubefsi {

// sqrt(G / rho_s): the speed of a solid's elastic (shear) waves.
double elasticWaveSpeed(const MaterialConfig& material);
// A body's viscosity in the mixture: mu_s plus the artificial Kelvin-Voigt
// damping alpha rho_s c_s h (key solid_model.artificial_viscosity = alpha).
double dampedSolidViscosity(const MaterialConfig& material, double artificialViscosity, double h);

struct SolidBodyDiagnostics {
    Vec3 centroid = Vec3::Zero();      // volume-weighted mean of x - wrapShift
    Vec3 meanVelocity = Vec3::Zero();  // volume-weighted mean of vPrev
    double particleVolume = 0.0;       // sum V_p
    long long particles = 0;
    double clippedMeshVolume = 0.0;    // sum min(phi_body, 1) V_cell of the last update
    double detFMin = 0.0, detFMax = 0.0; // over the body's particles
    double maxStress = 0.0;            // max |sigma_p| (Frobenius) over them
    // Smallest surface gap to a wall and to another body (BodyContact;
    // infinity when none is within reach), and the contact force on it.
    double wallGap = BodyContact::kNone, bodyGap = BodyContact::kNone;
    Vec3 contactForce = Vec3::Zero();
};

struct SolidDiagnostics {
    std::vector<SolidBodyDiagnostics> bodies;
    double meshVolume = 0.0;        // sum phi V_cell (conserved by the weights)
    double clippedMeshVolume = 0.0; // sum min(phi, 1) V_cell (what is meaningful)
    double overfullFraction = 0.0;  // solid cells (phi > 0.5) with phi > 1.05, fraction
    double detFMin = 0.0, detFMax = 0.0;
    double detFP01 = 0.0, detFP99 = 0.0; // 1st and 99th percentiles over particles
    long long detFOutside = 0;           // particles with det F outside [0.5, 2]
    double maxStress = 0.0;              // max |sigma_p| (Frobenius)
    // det B - 1 = (det F)^2 - 1 (zero for an incompressible solid): 1st, 50th
    // and 99th percentiles over particles.
    double detBMinus1P01 = 0.0, detBMinus1P50 = 0.0, detBMinus1P99 = 0.0;
};

class SolidModel {
public:
    SolidModel(const CaseConfig& config, SimulationState& state, const Comm& comm, HaloExchanger& halo,
               BoundaryFill& boundary);

    bool empty() const { return m_materials.empty(); }
    // False for the velocity-gradient model, whose stress needs neither X at
    // the cells nor F^-1 = dX/dx (those two stages are then not run).
    bool usesReferenceMap() const { return m_gradientModel == nullptr; }

    // Seeds every body (deterministic, rank-independent) and computes F, sigma,
    // phi, rho and mu of the initial state.
    void initialise();
    // The stages, in the order of a step (see above).
    // Interpolates the current velocity to the particles (v^n at x^n).
    void sampleVelocity();
    // Moves the particles over dt with v^n and v^{n-1} (AB2); vPrev becomes v^n.
    void moveParticles(double dt);
    // Hands every particle to the cube that holds it now (collective).
    void migrateParticles();
    // X at cell centres from the particles (DeformationGradient).
    void referenceMapToCells();
    // F^-1 = dX/dx by central differences, F, and its mask (valid, extended).
    void deformationGradientAtCells();
    // F at the particles (masked), B = F F^T, sigma_p = G (B - I).
    void particleStress();
    // The stress on the faces, phi, rho and mu (ghosts valid).
    void solidToMesh();
    // referenceMapToCells() to solidToMesh(): everything the particles imply.
    void update();
    // The initial velocity of the bodies (solids[].velocity) in the cells
    // they cover: u becomes the mixture's mass-averaged velocity
    // ((1 - phi) rho_f u + sum_b phi_b rho_b u_b) / rho, with phi clipped at
    // 1 as in rho (with equal densities: (1 - phi) u + sum_b phi_b u_b).
    // Interior cells only; after update().
    void imposeBodyVelocities(Field& velocity);

    // The fastest elastic wave speed sqrt(G / rho_s) over the bodies (0: none).
    double maxWaveSpeed() const;

    SolidDiagnostics diagnostics() const;
    // The roughness of the particles' stress near the bodies' boundaries and
    // inside (core/solid/StressRoughness).
    StressQuality stressQuality() const;

    // Output hooks (cell fields of the last update; particles are in
    // state.particles with x, X, sigma and F). F at cells, row-major dim x dim,
    // zero where unknown; the mask is 1 at valid cells, 2 at extended ones.
    const Field& deformationGradient() const { return m_deformation.values(); }
    const Field& deformationMask() const { return m_deformation.mask(); }
    // X at cell centres (DeformationGradient::referenceMapAtCells). Local.
    void referenceMapAtCells(Field& out) const;
    // Particles that found no valid cell for F in the last update (collective sum).
    long long unsupportedParticles() const { return m_unsupported; }

private:
    void stressFromReferenceMap();
    void stressFromCauchyGreen();
    void faceStress();
    void cellStressToFaces();
    void volumeFractionAndMixture();
    // m_cellWeight = sum of phi_b V_cell over the selected bodies, folded and
    // complete (collective).
    void depositBodyVolume(BodySelection select);
    // The bodies' deposit groups as of the current particles (collective;
    // formed lazily, so also from the const contact evaluation).
    const BodyGroups& bodyGroups() const;
    // The kernel of solid_model.volume_fraction_kernel.
    CellKernel volumeFractionKernel() const;
    // The contact force of every body per unit of its volume (contact on
    // only); volumeFractionAndMixture() then spreads it as F_b phi_b / V_b
    // into state.bodyForce.
    void contactForceToMesh();
    // phi of the selected bodies at the cells (fractions of a cell), folded
    // and complete but ghosts not exchanged (collective; scratch m_transfer).
    void depositFraction(BodySelection select, Field& phi) const;
    // m_contact as of the current particles (collective).
    void evaluateContact() const;
    // Per body: the wall forces of contact.walls: cells from m_contactFraction
    // (collective).
    std::vector<Vec3> cellWallForces() const;

    struct Material {
        double density, shearModulus, viscosity;
    };

    CaseConfig m_config;
    SimulationState& m_state;
    Comm m_comm;
    HaloExchanger& m_halo;
    BoundaryFill& m_boundary;
    mutable ParticleTransfer m_transfer; // scratch of deposits, also in the const diagnostics
    MigrationPlan m_migration;
    std::vector<Material> m_materials;
    int m_dim;
    // The model's own cell fields need one ghost layer (deposits and stencils
    // reach layer 1 only), not the state's two: a third less memory in 3D.
    CubeLayout m_workLayout;
    mutable HaloExchanger m_workHalo; // also serves the const diagnostics' deposits

    DeformationGradient m_deformation;
    // Folded sums w V at cells: scratch of m_deformation.rebuild() and the
    // cell stress transfer, then phi V_cell (the volume-fraction deposit, last).
    Field m_cellWeight;
    Field m_faceWeight; // face transfer: sum w V per face family
    Field m_faceValues; // face transfer: sum w V sigma per face family
    Field m_cellStress; // the unique stress components at cells (cellStressToFaces)
    ParticleValues m_velocity;
    std::unique_ptr<VelocityGradientModel> m_gradientModel; // velocity_gradient only
    // Scratch of diagnostics(), which only reads the particles' state.
    mutable StressRoughness m_roughness;
    mutable BodyContact m_contact;
    long long m_moves = 0;                 // particle moves so far (this object's)
    mutable BodyGroups m_groups;
    mutable long long m_groupsMoves = -1;  // m_moves when m_groups was formed
    mutable long long m_contactMoves = -1; // m_moves when m_contact was evaluated
    std::vector<Vec3> m_contactPerVolume;  // F_b / V_b of every body
    mutable Field m_contactFraction;       // phi of all bodies, for the contact's particles
    mutable ParticleValues m_particleFraction;
    CellWallContact m_cellWall;               // contact.walls: cells
    mutable Field m_contactGroupFraction;     // one group's phi (cells, several bodies only)
    long long m_unsupported = 0;
    // Per body, per local cube: sum min(phi_b, 1) V_cell of the last update.
    std::vector<std::vector<double>> m_bodyClippedVolume;
};

} // namespace cubefsi
