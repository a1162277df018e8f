// Simulation: the time loop of a case. Owns the state, the halo plan, the
// boundary fill, the Poisson, fluid and solid solvers; step() runs the
// method's flowchart as a pipeline of stages built once from the solvers
// (buildPipeline, the one list of them), each timed by the loop that runs
// it. All calls are collective.
#pragma once

#include "core/base/Comm.hpp"
#include "core/base/StagePipeline.hpp"
#include "core/base/Timer.hpp"
#include "core/fluid/FluidSolver.hpp"
#include "core/fluid/ViscousSolver.hpp"
#include "core/poisson/PoissonSolver.hpp"
#include "core/solid/Solid.hpp"
#include "core/state/CaseParameters.hpp"
#include "core/state/SimulationState.hpp"
#include "cube/BoundaryFill.hpp"
#include "cube/HaloExchanger.hpp"

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace cubefsi {

// What a rebalance did (run() rebalances between steps).
struct RebalanceReport {
    long long step = 0;
    double particleImbalanceBefore = 0.0, particleImbalanceAfter = 0.0;
    double cellImbalanceBefore = 0.0, cellImbalanceAfter = 0.0;
    int cubesMoved = 0;
    double seconds = 0.0;
};

struct StepReport {
    double dt = 0.0;
    FluidStepStats fluid;
    std::optional<RebalanceReport> rebalance; // set by run() after the step, when it rebalanced
};

// A stage (its stable id and its label) and its wall seconds on this rank.
struct StageTime {
    std::string id;
    std::string label;
    double seconds = 0.0;
};

class Simulation {
public:
    // Fresh: seeds the solids and sets the initial velocity: the fluid's
    // (initial.velocity), in the cells a body covers the mixture's
    // mass-averaged velocity with the body's (solids[].velocity), projected
    // to a divergence-free field. FromCheckpoint:
    // leaves particles empty and the fields at rest; the caller fills state()
    // (io/Checkpoint) and then calls restored().
    enum class Start { Fresh, FromCheckpoint };
    // The partition of buildPartition(config, makeGrid(config), comm) (core/state/MeshSetup).
    Simulation(const CaseConfig& config, const Comm& comm, Start start = Start::Fresh);
    // With a partition the caller built (and printed) already, so it is not
    // computed twice; it must be for this case's grid and comm.
    Simulation(const CaseConfig& config, const Comm& comm, Partition partition,
               Start start = Start::Fresh);

    // After state() was filled from a checkpoint: rebuilds what follows from
    // it (solid stress, phi, mixture, Poisson coefficients) exactly as the end
    // of the step that wrote it did.
    void restored();

    SimulationState& state() { return *m_state; }
    const SimulationState& state() const { return *m_state; }
    const CaseConfig& config() const { return m_config; }
    HaloExchanger& halo() { return *m_halo; }
    BoundaryFill& boundary() { return *m_boundary; }
    FluidSolver& fluid() { return *m_fluid; }
    // Null when the case has no solids.
    Solid* solid() { return m_solid.get(); }
    const Solid* solid() const { return m_solid.get(); }

    // Sets u at every cell centre from f(x) and projects it (initial data).
    void setVelocity(const std::function<Vec3(const Vec3&)>& f);

    // One step of size dt (or the controller's choice when dt <= 0).
    // Numerical failures (NumericalError, thrown on every rank together) name
    // the step and the time; the state is then left as the failing step left
    // it, with that step's number and end time: the failure state, to be
    // written out for inspection, never checkpointed or continued.
    StepReport step(double dt = 0.0);
    bool finished() const;
    // Steps until t_end (or time.max_steps), rebalancing every
    // partition.rebalance_every steps (maybeRebalance), and calling afterStep
    // (if given) after every step with the wall seconds since run() began;
    // the run stops early when afterStep returns false.
    using StepObserver = std::function<bool(const StepReport&, double wallSeconds)>;
    void run(const StepObserver& afterStep = {});

    // The stages of a step of this case, in order, with this rank's wall
    // seconds since construction.
    std::vector<StageTime> stepStages() const;
    // stepStages(), then the rebalances (id "rebalance"); disjoint. Halo
    // time: commCounters().
    std::vector<StageTime> stageTimes() const;
    // Of the predictor's seconds, those of the implicit viscous solves
    // (crank_nicolson; 0 otherwise).
    double viscousSeconds() const;
    long long rebalances() const { return m_rebalances; }
    // The largest particle imbalance (max over ranks / mean - 1) that the
    // rebalancing checks measured so far, before any rebalance they made
    // (0 without checks); with rebalance_every = 1, over every step.
    double largestParticleImbalance() const { return m_largestParticleImbalance; }

    // Moves every cube to its owner under `to` (a partition of this grid and
    // comm), rebuilds the halo plans, boundary fill, Poisson solver, fluid
    // solver and solid model for it, and continues as a restart does
    // (restored()): the run goes on bit for bit as without the move. Returns
    // the number of cubes that changed owner. Collective.
    int rebalance(Partition to);
    // The rebalancing policy of partition.*, called by run() every
    // rebalance_every steps: measures the particle imbalance of the current
    // partition; above the threshold, partitions again with the particles in
    // each cube now and rebalances if that lowers the step-time model's cost.
    // Returns what it did, or nothing when it did not rebalance.
    // Collective; nothing without solids or on one rank.
    std::optional<RebalanceReport> maybeRebalance();

    // Of a partition, with the particles per cube: max / mean - 1 of the
    // cells and of the particles per rank, and the partitioner's step-time
    // model (heaviest rank's cells + heaviest rank's particles). Local.
    struct Imbalance {
        double cells = 0.0, particles = 0.0;
        long long stepCost = 0;
    };
    Imbalance imbalance(const Partition& partition,
                        const std::vector<long long>& particlesPerCube) const;

    // sum over cells of rho |u|^2 / 2 V_cell (collective, rank-independent).
    double kineticEnergy() const;
    // max over cells of |div U_f| now (collective).
    double maxDivergence() const;
    // The mean tangential viscous traction on each wall face, in the order
    // of wallShearComponents(config.boundary, dim) (core/fluid/WallShear;
    // collective, rank-independent).
    std::vector<double> wallShear() const;

private:
    // The halo plan and the boundary fill for the state's current partition.
    void buildHaloAndBoundaryFill();
    // The halo plan and boundary fill (when absent), Poisson, fluid and
    // solid objects for the state's current partition, and the step's
    // pipeline over them; touches no field.
    void buildSolvers();
    // The stages of a step, in order: the one list of them.
    void buildPipeline();
    // A fresh start: solids seeded, the initial velocity set and projected.
    void initialState();
    // u at every cell centre from f(x) (interior cells only).
    void fillVelocity(const std::function<Vec3(const Vec3&)>& f);
    // Ghosts of u, the projection and the body-force balance of an initial u.
    void projectInitialVelocity();

    CaseConfig m_config;
    Comm m_comm;
    std::unique_ptr<SimulationState> m_state;
    std::unique_ptr<HaloExchanger> m_halo;
    std::unique_ptr<BoundaryFill> m_boundary;
    std::unique_ptr<PoissonSolver> m_poisson;
    std::unique_ptr<ViscousSolver> m_viscous; // crank_nicolson only
    std::unique_ptr<FluidSolver> m_fluid;
    std::unique_ptr<Solid> m_solid;
    StagePipeline<double, StepReport&> m_pipeline; // (dt, the step's report)
    Timer m_rebalanceTimer;
    // Implicit viscous seconds of the fluid solvers a rebalance replaced.
    double m_viscousSecondsBefore = 0.0;
    long long m_rebalances = 0;
    double m_largestParticleImbalance = 0.0;
};

} // namespace cubefsi
