#include "core/Simulation.hpp"

#include "core/TimeStepControl.hpp"
#include "core/base/Error.hpp"
#include "core/fluid/ExactSolutions.hpp"
#include "core/fluid/WallShear.hpp"
#include "core/poisson/PoissonFactory.hpp"
#include "core/state/MeshSetup.hpp"
#include "cube/CellLoops.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace cubefsi {

namespace {

// A solver knows where it failed, not when: the step and time go first.
NumericalError atStep(const NumericalError& e, long long step, double time, double dt) {
    std::ostringstream s;
    s.precision(6);
    s << "at step " << step << ", t = " << time;
    if (dt > 0.0) {
        s << " (dt = " << dt << ")";
    }
    s << ": " << e.what();
    return NumericalError(s.str());
}

} // namespace

Simulation::Simulation(const CaseConfig& config, const Comm& comm, Start start)
    : Simulation(config, comm, buildPartition(config, makeGrid(config), comm), start) {}

Simulation::Simulation(const CaseConfig& config, const Comm& comm, Partition partition, Start start)
    : m_config(config), m_comm(comm) {
    CubeGrid grid = makeGrid(config);
    m_state = std::make_unique<SimulationState>(std::move(grid), std::move(partition));
    SimulationState& s = *m_state;
    buildHaloAndBoundaryFill();
    s.density.fill(config.fluid.density);
    s.viscosity.fill(config.fluid.viscosity);
    m_halo->exchange({&s.velocity, &s.pressure, &s.density, &s.viscosity});
    m_boundary->fillVector(s.velocity);
    m_boundary->fillScalar(s.pressure, ScalarBoundary::Pressure);
    m_boundary->fillScalar(s.density, ScalarBoundary::ZeroGradient);
    m_boundary->fillScalar(s.viscosity, ScalarBoundary::ZeroGradient);
    buildSolvers();
    if (start == Start::Fresh) {
        try {
            initialState();
        } catch (const NumericalError& e) {
            throw atStep(e, s.step, s.time, 0.0);
        }
    }
}

void Simulation::initialState() {
    if (m_solid) {
        m_solid->initialise(); // particles, phi, rho, mu, stress of the initial state
        m_fluid->densityChanged();
    }
    const bool movingBodies =
        std::any_of(m_config.solids.begin(), m_config.solids.end(), [](const SolidConfig& b) {
            return b.velocity != std::array<double, 3>{0.0, 0.0, 0.0};
        });
    if (m_config.initial.velocity == InitialVelocity::Rest && !movingBodies) {
        m_fluid->balanceBodyForce(); // (projectInitialVelocity does it after its projection)
        return;
    }
    if (m_config.initial.velocity == InitialVelocity::Rest) {
        m_state->velocity.fill(0.0);
    } else {
        fillVelocity([this](const Vec3& x) { return exactVelocity(m_config, x, 0.0); });
    }
    if (movingBodies) {
        m_solid->imposeBodyVelocities(m_state->velocity); // the mixture's mass-averaged velocity
    }
    projectInitialVelocity();
}

void Simulation::buildHaloAndBoundaryFill() {
    const SimulationState& s = *m_state;
    m_halo =
        std::make_unique<HaloExchanger>(s.grid(), s.partition(), m_comm, s.layout(), kGhostWidth);
    m_boundary =
        std::make_unique<BoundaryFill>(s.grid(), s.partition(), makeFaceBoundaries(m_config));
}

void Simulation::buildSolvers() {
    SimulationState& s = *m_state;
    if (!m_halo) {
        buildHaloAndBoundaryFill();
    }
    m_poisson =
        makePoissonSolver(m_config.poisson, s.grid(), s.partition(), m_comm, *m_halo, *m_boundary);
    const auto& g = m_config.fluid.gravity;
    m_viscous.reset();
    if (m_config.fluid.viscousIntegration == ViscousIntegration::CrankNicolson) {
        m_viscous =
            std::make_unique<ViscousSolver>(s.grid(), s.partition(), m_comm, *m_boundary,
                                            m_config.poisson, m_config.fluid.viscousTolerance, 0.5);
    }
    m_fluid = std::make_unique<FluidSolver>(s, m_comm, *m_halo, *m_boundary, *m_poisson,
                                            Vec3(g[0], g[1], g[2]), m_viscous.get());
    for (int f = 0; f < kNumFaces; ++f) {
        const FaceConfig& face = m_config.boundary.faces[static_cast<std::size_t>(f)];
        if (face.exactProfile) {
            m_boundary->setProfile(
                f, [this](const Vec3& x, double t) { return exactVelocity(m_config, x, t); });
        } else if (face.oscillation > 0.0) {
            const Vec3 v(face.velocity[0], face.velocity[1], face.velocity[2]);
            const double omega = face.oscillation;
            m_boundary->setProfile(
                f, [v, omega](const Vec3&, double t) { return Vec3(v * std::sin(omega * t)); });
        }
    }
    if (!m_config.solids.empty()) {
        m_solid = std::make_unique<Solid>(solidSections(m_config), s, m_comm, *m_halo, *m_boundary);
    }
    buildPipeline();
}

void Simulation::buildPipeline() {
    m_pipeline = {};
    const auto addSolid = [this](SolidPhase phase) {
        for (SolidStage& stage : m_solid->stages(phase)) {
            m_pipeline.add({stage.id, stage.label,
                            [run = std::move(stage.run)](double dt, StepReport&) { run(dt); }});
        }
    };
    if (m_solid) {
        addSolid(SolidPhase::BeforeFluid); // v^n at x^n: the move's AB2 needs it before the
                                           // predictor overwrites U_f
    }
    m_pipeline.add({"predictor", "predictor (u*, Rhie-Chow U*_f)",
                    [this](double dt, StepReport& r) { r.fluid.viscous = m_fluid->predict(dt); }});
    m_pipeline.add({"poisson", "pressure Poisson",
                    [this](double, StepReport& r) { r.fluid.poisson = m_fluid->solvePressure(); }});
    m_pipeline.add({"correction", "velocity correction",
                    [this](double dt, StepReport&) { m_fluid->correct(dt); }});
    if (m_solid) {
        addSolid(SolidPhase::AfterFluid);
        m_pipeline.add({"poisson_coefficients", "Poisson coefficients from rho",
                        [this](double, StepReport&) { m_fluid->densityChanged(); }});
    }
}

void Simulation::setVelocity(const std::function<Vec3(const Vec3&)>& f) {
    fillVelocity(f);
    projectInitialVelocity();
}

void Simulation::fillVelocity(const std::function<Vec3(const Vec3&)>& f) {
    SimulationState& s = *m_state;
    const CubeLayout& L = s.layout();
    const Real h = s.grid().dx();
    forEachOwnedCube(s.grid(), s.partition(), [&](const OwnedCube& cube) {
        forEachCell(L, [&](int i, int j, int k) {
            const Vec3 u = f(cube.lo + h * Vec3(i + 0.5, j + 0.5, L.dim == 3 ? k + 0.5 : 0.0));
            for (int a = 0; a < L.dim; ++a) {
                s.velocity.view(cube.local, a)(i, j, k) = u[a];
            }
        });
    });
}

void Simulation::projectInitialVelocity() {
    SimulationState& s = *m_state;
    m_halo->exchange(s.velocity);
    m_boundary->fillVector(s.velocity);
    m_fluid->projectVelocity();
    m_fluid->balanceBodyForce(); // the projection leaves p = 0
}

void Simulation::restored() {
    // The checkpoint holds every field with its ghost layers as they were
    // (halo copies do not depend on the partition), so nothing is refilled:
    // refilling would not reproduce the running state bit for bit.
    try {
        if (m_solid) {
            m_solid->update(); // F, sigma on particles, phi, mixture: as the last step left them
        }
        m_fluid->densityChanged();
    } catch (const NumericalError& e) {
        throw atStep(e, m_state->step, m_state->time, 0.0);
    }
}

bool Simulation::finished() const {
    const SimulationState& s = *m_state;
    const TimeConfig& t = m_config.time;
    return s.time >= t.end * (1.0 - 1e-14) || (t.maxSteps > 0 && s.step >= t.maxSteps);
}

StepReport Simulation::step(double dt) {
    SimulationState& s = *m_state;
    StepReport report;
    const double waveSpeed = m_solid ? m_solid->maxWaveSpeed() : 0.0;
    report.dt = dt > 0.0 ? dt : nextTimeStep(s, m_config, m_comm, waveSpeed);
    dt = report.dt;
    m_boundary->setTime(s.time + dt); // boundary data of t^{n+1}
    try {
        m_pipeline.run(dt, report);
    } catch (const NumericalError& e) {
        // The state is what the failing step left; it takes that step's
        // number and end time, as after checkHealth, so that it can be
        // written out as the failure state.
        s.time += dt;
        ++s.step;
        throw atStep(e, s.step, s.time, dt);
    }
    s.time += dt;
    ++s.step;
    checkHealth(s, dt, m_comm); // NaN or CFL > 1 stops the run here
    return report;
}

std::vector<StageTime> Simulation::stepStages() const {
    std::vector<StageTime> list;
    for (std::size_t i = 0; i < m_pipeline.size(); ++i) {
        list.push_back({m_pipeline.stage(i).id, m_pipeline.stage(i).label, m_pipeline.seconds(i)});
    }
    return list;
}

std::vector<StageTime> Simulation::stageTimes() const {
    std::vector<StageTime> list = stepStages();
    list.push_back({"rebalance", "rebalance (check, partition, move)", m_rebalanceTimer.seconds()});
    return list;
}

double Simulation::viscousSeconds() const {
    return m_viscousSecondsBefore + m_fluid->viscousSeconds();
}

namespace {

// max / mean - 1 of per-rank sums of a per-cube weight (0 when it is all 0).
double imbalanceOf(const std::vector<long long>& perCube, const std::vector<int>& owners,
                   int ranks) {
    std::vector<long long> load(static_cast<std::size_t>(ranks), 0);
    long long total = 0;
    for (std::size_t c = 0; c < perCube.size(); ++c) {
        load[static_cast<std::size_t>(owners[c])] += perCube[c];
        total += perCube[c];
    }
    if (total == 0) {
        return 0.0;
    }
    const double mean = static_cast<double>(total) / ranks;
    return static_cast<double>(*std::max_element(load.begin(), load.end())) / mean - 1.0;
}

long long maxLoad(const std::vector<long long>& perCube, const std::vector<int>& owners,
                  int ranks) {
    std::vector<long long> load(static_cast<std::size_t>(ranks), 0);
    for (std::size_t c = 0; c < perCube.size(); ++c) {
        load[static_cast<std::size_t>(owners[c])] += perCube[c];
    }
    return *std::max_element(load.begin(), load.end());
}

} // namespace

Simulation::Imbalance Simulation::imbalance(const Partition& partition,
                                            const std::vector<long long>& particles) const {
    const int ranks = partition.numParts();
    const std::vector<long long> cells(partition.owners().size(),
                                       m_state->grid().cellsPerCubeTotal());
    Imbalance b;
    b.cells = imbalanceOf(cells, partition.owners(), ranks);
    b.particles = imbalanceOf(particles, partition.owners(), ranks);
    // The partitioner's step-time model: the cell and the particle stages are
    // separated by halo exchanges, so each waits for its heaviest rank.
    b.stepCost =
        maxLoad(cells, partition.owners(), ranks) + maxLoad(particles, partition.owners(), ranks);
    return b;
}

std::optional<RebalanceReport> Simulation::maybeRebalance() {
    if (!m_solid || m_comm.size() == 1) {
        return std::nullopt;
    }
    const ScopedTimer timed(m_rebalanceTimer);
    const double start = MPI_Wtime();
    SimulationState& s = *m_state;
    const std::vector<long long> particles =
        s.particles.globalCountPerCube(m_comm, s.grid().numCubes());
    const Imbalance before = imbalance(s.partition(), particles);
    m_largestParticleImbalance = std::max(m_largestParticleImbalance, before.particles);
    if (before.particles <= m_config.partition.rebalanceThreshold) {
        return std::nullopt;
    }
    // The same weights as the initial partition (core/state/MeshSetup),
    // with the particles where they are now; every rank gets the same owners.
    const Partition built = Partition::build(s.grid(), m_comm, {}, particles);
    Partition next(s.grid(),
                   Partition::matchLabels(built.owners(), s.partition().owners(), m_comm.size()),
                   m_comm.size(), m_comm.rank());
    const Imbalance after = imbalance(next, particles);
    if (after.stepCost >= before.stepCost) {
        return std::nullopt; // no cheaper partition: moving would only cost
    }
    RebalanceReport report;
    report.step = s.step;
    report.particleImbalanceBefore = before.particles;
    report.particleImbalanceAfter = after.particles;
    report.cellImbalanceBefore = before.cells;
    report.cellImbalanceAfter = after.cells;
    report.cubesMoved = rebalance(std::move(next));
    report.seconds = MPI_Wtime() - start;
    return report;
}

int Simulation::rebalance(Partition to) {
    // Everything below refers to the old partition's cubes; drop it before
    // the state changes under it, keeping the timers' totals.
    m_viscousSecondsBefore += m_fluid->viscousSeconds();
    m_solid.reset();
    m_fluid.reset();
    m_viscous.reset();
    m_poisson.reset();
    m_boundary.reset();
    m_halo.reset();
    const int moved = m_state->repartition(std::move(to), m_comm);
    const StagePipeline<double, StepReport&> before = std::move(m_pipeline);
    buildSolvers();
    m_pipeline.adopt(before);
    // The moved state is what a checkpoint of this step holds (the same
    // fields, ghost layers, particles and scalars), so continue exactly as a
    // restart from one does.
    restored();
    ++m_rebalances;
    return moved;
}

double Simulation::maxDivergence() const {
    return m_fluid->maxFaceDivergence();
}

double Simulation::kineticEnergy() const {
    const SimulationState& s = *m_state;
    const CubeLayout& L = s.layout();
    const double cell = std::pow(s.grid().dx(), L.dim);
    std::vector<double> perCube(static_cast<std::size_t>(s.partition().numMyCubes()), 0.0);
    forEachOwnedCube(s.grid(), s.partition(), [&](const OwnedCube& cube) {
        const ConstFieldView rho = s.density.view(cube.local);
        double e = 0.0;
        for (int a = 0; a < L.dim; ++a) {
            const ConstFieldView u = s.velocity.view(cube.local, a);
            forEachCell(
                L, [&](int i, int j, int k) { e += 0.5 * rho(i, j, k) * u(i, j, k) * u(i, j, k); });
        }
        perCube[static_cast<std::size_t>(cube.local)] = e * cell;
    });
    return m_comm.sumReproducible(perCube);
}

std::vector<double> Simulation::wallShear() const {
    return cubefsi::wallShear(*m_state, m_config.boundary, m_comm);
}

void Simulation::run(const StepObserver& afterStep) {
    const double wallStart = MPI_Wtime();
    const long long rebalanceEvery = m_config.partition.rebalanceEvery;
    while (!finished()) {
        StepReport r = step();
        if (rebalanceEvery > 0 && m_state->step % rebalanceEvery == 0 && !finished()) {
            r.rebalance = maybeRebalance();
        }
        if (afterStep && !afterStep(r, MPI_Wtime() - wallStart)) {
            break;
        }
    }
}

} // namespace cubefsi
