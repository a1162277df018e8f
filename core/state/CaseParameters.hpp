// CaseParameters: the typed parameters of a case, as plain structs with
// defaults. io/CaseConfig parses and validates YAML into them; the solver
// layers read them. No behaviour beyond trivial derived values lives here.
// Each enum that YAML names has its table of names beside it
// (core/base/EnumNames.hpp), the one place those names are spelled.
#pragma once

#include "core/base/EnumNames.hpp"
#include "cube/FaceType.hpp"

#include <array>
#include <string>
#include <vector>

namespace cubefsi {

struct FaceConfig {
    FaceType type = FaceType::Wall;
    std::array<double, 3> velocity{0.0, 0.0, 0.0}; // wall (tangential) / inflow velocity
    bool exactProfile =
        false; // wall/inflow: velocity from the exact solution of `initial` at time t
    double oscillation = 0.0; // wall/inflow: omega > 0 makes the velocity velocity * sin(omega t)
    bool operator==(const FaceConfig&) const = default;
};

struct DomainConfig {
    int dimension = 3;                       // 2 or 3
    std::array<double, 3> lo{0.0, 0.0, 0.0}; // in 2D the z entry is ignored (may be omitted)
    std::array<double, 3> hi{1.0, 1.0, 1.0};
    bool operator==(const DomainConfig&) const = default;
};

struct MeshConfig {
    std::array<int, 3> cubes{1, 1, 1}; // cubes per direction (z = 1 in 2D)
    int cellsPerCube = 16;             // N: a power of two in [4, 64]
    bool operator==(const MeshConfig&) const = default;
};

// How the viscous stress is integrated in time (key fluid.viscous_time_integration):
// `explicit`: all of it AB2, under the viscous time-step bound;
// `crank_nicolson` (default): its compact face-normal part implicit
// (theta = 1/2, a Helmholtz solve per component, core/fluid/ViscousSolver), the
// transposed gradient's tangential derivatives AB2 (core/TimeStepControl
// gives the bound that part keeps: none where mu is uniform).
enum class ViscousIntegration { Explicit, CrankNicolson };
inline constexpr EnumName<ViscousIntegration> kViscousIntegrationNames[] = {
    {ViscousIntegration::Explicit, "explicit"},
    {ViscousIntegration::CrankNicolson, "crank_nicolson"}};

struct FluidConfig {
    double density = 1.0;                         // > 0
    double viscosity = 0.0;                       // dynamic, >= 0, required
    std::array<double, 3> gravity{0.0, 0.0, 0.0}; // body force per unit mass
    ViscousIntegration viscousIntegration = ViscousIntegration::CrankNicolson;
    // crank_nicolson: the Helmholtz solves stop at ||rhs - H u|| <= tol ||rhs||
    // (key fluid.viscous_tolerance, in (0, 1)).
    double viscousTolerance = 1e-8;
    bool operator==(const FluidConfig&) const = default;
};

struct BoundaryConfig {
    std::array<FaceConfig, kNumFaces> faces{}; // default: no-slip walls
    bool periodic(int axis) const { return faces[2 * axis].type == FaceType::Periodic; }
    // A face bodies can touch (contact): a wall, no-slip or slip.
    bool touchable(int face) const {
        const FaceType type = faces[static_cast<std::size_t>(face)].type;
        return type == FaceType::Wall || type == FaceType::Slip;
    }
    bool operator==(const BoundaryConfig&) const = default;
};

enum class ShapeKind { Circle, Sphere, Rectangle, Box, Slab, Union, Difference };
inline constexpr EnumName<ShapeKind> kShapeKindNames[] = {{ShapeKind::Circle, "circle"},
                                                          {ShapeKind::Sphere, "sphere"},
                                                          {ShapeKind::Rectangle, "rectangle"},
                                                          {ShapeKind::Box, "box"},
                                                          {ShapeKind::Slab, "slab"},
                                                          {ShapeKind::Union, "union"},
                                                          {ShapeKind::Difference, "difference"}};
struct ShapeConfig {
    ShapeKind kind = ShapeKind::Circle;
    std::array<double, 3> center{0.0, 0.0, 0.0}; // circle / sphere
    double radius = 0.0;                         // circle / sphere, > 0
    std::array<double, 3> lo{0.0, 0.0, 0.0};     // rectangle / box
    std::array<double, 3> hi{0.0, 0.0, 0.0};
    int axis = 1;                   // slab: normal axis (0 x, 1 y, 2 z)
    double from = 0.0, to = 0.0;    // slab: extent along axis (from < to)
    std::vector<ShapeConfig> parts; // union / difference (first minus the rest)
    bool operator==(const ShapeConfig&) const = default;
};

struct MaterialConfig {
    double density = 1.0;      // > 0
    double shearModulus = 0.0; // G > 0
    double viscosity = 0.0;    // >= 0
    bool operator==(const MaterialConfig&) const = default;
};

// How particles get their velocity: `face` interpolates each component from
// its own (divergence-free) face velocities, `cell` the paper's cell-centred
// velocity (kept to show the difference, see docs/method.md); `solid_face`
// is `face` with each face's weight scaled by its solid fraction, so that
// a surface particle moves with the solid side of its stencil.
enum class ParticleVelocity { Face, Cell, SolidFace };
inline constexpr EnumName<ParticleVelocity> kParticleVelocityNames[] = {
    {ParticleVelocity::Face, "face"},
    {ParticleVelocity::Cell, "cell"},
    {ParticleVelocity::SolidFace, "solid_face"}};

// Where F cannot be differenced centrally at a body's edge (key
// solid_model.edge_differences): `one_sided` differences there, `extend`
// leaves those cells to the extension from the interior.
enum class EdgeDifferences { OneSided, Extend };
inline constexpr EnumName<EdgeDifferences> kEdgeDifferencesNames[] = {
    {EdgeDifferences::OneSided, "one_sided"}, {EdgeDifferences::Extend, "extend"}};

// Where a body's wall contact is evaluated (key contact.walls): at its
// particles, or at the cell rows along the wall from its volume fraction.
enum class WallContact { Particles, Cells };
inline constexpr EnumName<WallContact> kWallContactNames[] = {{WallContact::Particles, "particles"},
                                                              {WallContact::Cells, "cells"}};

// Kernel of the volume-fraction deposit (key solid_model.volume_fraction_kernel):
// the quadratic B-spline (default) or the tent of the other transfers.
enum class VolumeFractionKernel { Quadratic, Tent };
inline constexpr EnumName<VolumeFractionKernel> kVolumeFractionKernelNames[] = {
    {VolumeFractionKernel::Quadratic, "quadratic"}, {VolumeFractionKernel::Tent, "tent"}};

// How the particles' stress reaches the faces (key solid_model.stress_transfer):
// `cells` (default) deposits it to the cell centres (normalised inside the
// solid) and takes the mean of the two cells of each face, so the force is
// the central divergence of the cell stress, the adjoint of the central
// differences that give F; `faces` deposits it to each face family directly.
// `cells` conserves the discrete energy far better (S4) and gives S1 its
// order and S3 a run with the default damping (docs/method.md, "The solid").
enum class StressTransfer { Cells, Faces };
inline constexpr EnumName<StressTransfer> kStressTransferNames[] = {
    {StressTransfer::Cells, "cells"}, {StressTransfer::Faces, "faces"}};

// What the particles' stress is computed from (key solid_model.deformation):
// `reference_map` (default, the method of docs/method.md) differentiates the
// reference map X at the cells, F^-1 = dX/dx, and takes B = F F^T at the
// particles; `velocity_gradient` (the earlier marker-particle model the
// method improves on) carries B on each particle and advances
// dB/dt = L B + B L^T with L = grad u interpolated from the mesh.
enum class DeformationModel { ReferenceMap, VelocityGradient };
inline constexpr EnumName<DeformationModel> kDeformationModelNames[] = {
    {DeformationModel::ReferenceMap, "reference_map"},
    {DeformationModel::VelocityGradient, "velocity_gradient"}};

struct SolidConfig {
    std::string name; // default "solid<index>"
    ShapeConfig shape;
    MaterialConfig material;
    std::array<int, 3> particlesPerCell{2, 2, 2}; // per direction; a scalar sets all
    std::array<double, 3> velocity{0.0, 0.0, 0.0};
    bool operator==(const SolidConfig&) const = default;
};

// Initial velocity (see core/fluid/ExactSolutions.hpp for the formulas):
//   taylor_green     u = -A cos(kx) sin(ky), v = A sin(kx) cos(ky)  (F1)
//   ethier_steinman  the 3D Beltrami flow of F2 with a = A, d = k
enum class InitialVelocity { Rest, TaylorGreen, EthierSteinman };
inline constexpr EnumName<InitialVelocity> kInitialVelocityNames[] = {
    {InitialVelocity::Rest, "rest"},
    {InitialVelocity::TaylorGreen, "taylor_green"},
    {InitialVelocity::EthierSteinman, "ethier_steinman"}};
struct InitialConfig {
    InitialVelocity velocity = InitialVelocity::Rest;
    double amplitude = 1.0;  // A (taylor_green) or a (ethier_steinman)
    double wavenumber = 1.0; // k (taylor_green) or d (ethier_steinman), > 0
    bool operator==(const InitialConfig&) const = default;
};

// Not named in YAML (no table): the mode is which of time.dt and time.cfl is given.
enum class TimeStepMode { Fixed, Cfl };
struct TimeConfig {
    double end = 0.0; // t_end > 0, required
    TimeStepMode mode = TimeStepMode::Fixed;
    double dt = 0.0;            // fixed mode (key dt)
    double cfl = 0.5;           // cfl mode (key cfl), in (0, 1]
    double maxDt = 0.0;         // cfl mode upper bound, 0 = none
    long long maxSteps = 0;     // 0 = no limit
    double walltimeLimit = 0.0; // seconds, 0 = none
    bool operator==(const TimeConfig&) const = default;
};

enum class PoissonSolverKind { RbSor, Multigrid, MgCg };
inline constexpr EnumName<PoissonSolverKind> kPoissonSolverKindNames[] = {
    {PoissonSolverKind::RbSor, "rbsor"},
    {PoissonSolverKind::Multigrid, "multigrid"},
    {PoissonSolverKind::MgCg, "mgcg"}};
struct PoissonConfig {
    PoissonSolverKind solver = PoissonSolverKind::Multigrid;
    double tolerance = 1e-8; // relative residual, in (0, 1)
    int maxIterations = 200; // > 0
    double sorOmega = 0.0;   // 0 = automatic; else in (0, 2)
    // Red-black sweeps before and after each coarse correction of the
    // multigrid V-cycle (`multigrid` and `mgcg`), and their relaxation factor
    // (the defaults keep the V-cycle count flat as the mesh is refined:
    // docs/method.md, multigrid smoother).
    int multigridSweeps = 3;      // >= 1
    double multigridOmega = 1.15; // in (0, 2)
    bool operator==(const PoissonConfig&) const = default;
};

struct OutputConfig {
    std::string directory = "output"; // non-empty
    long long everySteps = 0;         // 0 = off
    double everyTime = 0.0;           // 0 = off
    std::vector<std::string> fields{"velocity", "pressure"};
    bool overwrite = false;
    bool operator==(const OutputConfig&) const = default;
};

struct CheckpointConfig {
    long long everySteps = 0;
    double everyTime = 0.0;
    double everyMinutes = 0.0;
    int keep = 2; // >= 1
    bool operator==(const CheckpointConfig&) const = default;
};

struct MonitorsConfig {
    long long everySteps = 1;     // >= 1
    long long progressEvery = 10; // progress line every k steps, >= 1
    // The solid stress roughness columns (stress_roughness): a deposit and an
    // interpolation per row, so off unless asked for.
    bool stressRoughness = false;
    bool operator==(const MonitorsConfig&) const = default;
};

// Dynamic rebalancing (keys partition.rebalance_every, rebalance_threshold).
// Every rebalance_every steps the run measures the particle imbalance of the
// current partition (max over ranks / mean - 1 of the particles now on each
// rank); above the threshold it partitions again with the weights the
// initial partition used (cells, and the particles where they are now) and
// moves whole cubes if the new partition is cheaper by the partitioner's
// step-time model. Results do not depend on the partition, so this changes
// only where the work is done, never the answer; hence on by default: a
// moving body otherwise gathers its particles on few ranks for the rest of
// the run. Every 100 steps: a check is one reduction of a count per cube,
// nothing beside 100 steps, while the particles per cube change only as
// bodies cross cubes, which takes tens of steps per cube even at the CFL
// limit (a particle moves less than a cell per step). Threshold 0.1: twice
// the particle tolerance the partitioner itself allows (5 %), so a partition
// just made does not normally trigger the next check, and a smaller gain
// would hardly pay for moving the state. Nothing is checked without
// solids (nothing moves) or on one rank.
struct PartitionConfig {
    long long rebalanceEvery = 100;  // steps, >= 0; 0 = off
    double rebalanceThreshold = 0.1; // max / mean - 1 that triggers it, > 0
    bool operator==(const PartitionConfig&) const = default;
};

// Section solid_model: how the particles and the mesh exchange the solid.
struct SolidModelConfig {
    ParticleVelocity particleVelocity = ParticleVelocity::Face; // particle_velocity
    // Numerical Kelvin-Voigt damping of the solids (artificial_viscosity):
    // each body's viscosity gains alpha rho_s c_s h (c_s = sqrt(G / rho_s)), O(h).
    double artificialViscosity = 0.1;
    VolumeFractionKernel volumeFractionKernel =
        VolumeFractionKernel::Quadratic;                           // volume_fraction_kernel
    StressTransfer stressTransfer = StressTransfer::Cells;         // stress_transfer
    DeformationModel deformation = DeformationModel::ReferenceMap; // deformation
    EdgeDifferences edgeDifferences = EdgeDifferences::OneSided;   // edge_differences
    bool operator==(const SolidModelConfig&) const = default;
};

// Short-range repulsion between bodies and between a body and a wall (key
// contact; off when the section is absent): particle pairs of two bodies, or
// a particle and a wall, closer than `range` cells (surface to surface)
// repel with stiffness * G * s^(d-1) (1 - gap / range)^2, s the particle
// spacing; each body's total is spread over its particles by volume
// (docs/method.md, "Contact").
struct ContactConfig {
    bool enabled = false;
    double range = 1.0;                         // cells, > 0
    double stiffness = 1.0;                     // > 0, relative to the shear modulus
    WallContact walls = WallContact::Particles; // walls
    bool operator==(const ContactConfig&) const = default;
};

struct CaseConfig {
    std::string name = "case";
    DomainConfig domain;
    MeshConfig mesh;
    FluidConfig fluid;
    BoundaryConfig boundary;
    std::vector<SolidConfig> solids;
    SolidModelConfig solidModel;
    ContactConfig contact;
    InitialConfig initial;
    TimeConfig time;
    PoissonConfig poisson;
    OutputConfig output;
    CheckpointConfig checkpoint;
    MonitorsConfig monitors;
    PartitionConfig partition;
    bool operator==(const CaseConfig&) const = default;

    // Cell size, identical in every direction (validated).
    double dx() const {
        return (domain.hi[0] - domain.lo[0]) /
               (static_cast<double>(mesh.cubes[0]) * mesh.cellsPerCube);
    }
    int numCubes() const {
        return mesh.cubes[0] * mesh.cubes[1] * (domain.dimension == 3 ? mesh.cubes[2] : 1);
    }
};

} // namespace cubefsi
