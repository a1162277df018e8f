// The velocity-gradient model (solid_model.deformation: velocity_gradient):
// for a velocity with constant gradient L (rotation, stretch, shear, a mix)
// the particles' B follows the exact B(t) = e^{Lt} e^{L^T t} to second order
// (AB2), a body at rest keeps B = I, and a disc in the lid cavity gives the
// same B on every particle, the same velocity and phi, at any rank count.
#include "cube/CellLoops.hpp"
#include "tests/support/CaseFiles.hpp"
#include "tests/support/CellFields.hpp"
#include "tests/support/ParticleTestUtil.hpp"
#include "tests/support/SerialReference.hpp"

#include <Eigen/Dense>
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <vector>

using namespace cubefsi;

namespace {

const Vec3 kDiscCentre(0.6, 0.5, 0.0);

// cases/soft_disc_cavity.yaml with the velocity-gradient model, n^2 cells
// per cube and lid speed `lid`.
CaseConfig discCase(double lid, int n) {
    return test::loadCaseFile("soft_disc_cavity.yaml",
                              {"mesh.cells_per_cube=" + std::to_string(n), "time.end=1",
                               "boundary.y_hi.velocity=[" + test::exactText(lid) + ",0]",
                               "solid_model.deformation=velocity_gradient"});
}

// u = A (x - c) at every cell centre and (component a) every low face along
// a, ghosts included: a velocity whose gradient is A everywhere.
void imposeLinearVelocity(Simulation& sim, const Eigen::Matrix2d& A) {
    SimulationState& s = sim.state();
    const CubeLayout& L = s.layout();
    const double h = s.grid().dx();
    const Vec3 lo = s.grid().lo();
    forEachOwnedCube(s.grid(), s.partition(), [&](const OwnedCube& cube) {
        const Int3 o = s.grid().cellOrigin(cube.id);
        for (int a = 0; a < 2; ++a) {
            const FieldView u = s.velocity.view(cube.local, a);
            const FieldView uf = s.faceVelocity.view(cube.local, a);
            for (int j = -L.ghost; j < L.n + L.ghost; ++j) {
                for (int i = -L.ghost; i < L.n + L.ghost; ++i) {
                    const Eigen::Vector2d x(lo[0] + (o[0] + i + 0.5) * h - kDiscCentre[0],
                                            lo[1] + (o[1] + j + 0.5) * h - kDiscCentre[1]);
                    const Eigen::Vector2d face = x - 0.5 * h * Eigen::Vector2d::Unit(a);
                    u(i, j, 0) = (A * x)[a];
                    uf(i, j, 0) = (A * face)[a];
                }
            }
        }
    });
}

// e^{M}, by its Taylor series (|M| < 1 here: 30 terms are exact to round-off).
Eigen::Matrix3d exponential(const Eigen::Matrix3d& M) {
    Eigen::Matrix3d sum = Eigen::Matrix3d::Identity(), term = Eigen::Matrix3d::Identity();
    for (int n = 1; n < 30; ++n) {
        term = term * M / n;
        sum += term;
    }
    return sum;
}

// Moves the disc's particles `steps` times by dt in the velocity of gradient
// A and returns max over particles and components of |B - e^{AT} e^{A^T T}|.
double affineError(const Eigen::Matrix2d& A, double dt, int steps, const Comm& comm) {
    Simulation sim(discCase(0.0, 16), comm);
    imposeLinearVelocity(sim, A);
    Solid& solid = *sim.solid();
    for (int n = 0; n < steps; ++n) {
        solid.runStages(SolidPhase::BeforeFluid, dt); // v^n and L^n
        solid.runStages(SolidPhase::AfterFluid,
                        dt); // B^{n+1}, the move, the migration (and the stress)
    }
    Eigen::Matrix3d A3 = Eigen::Matrix3d::Zero();
    A3.block<2, 2>(0, 0) = A;
    const double T = dt * steps;
    const Eigen::Matrix3d exact = exponential(A3 * T) * exponential(A3.transpose() * T);
    double error = 0.0;
    test::forEachParticle(sim.state().particles, [&](const ParticleSet& set, std::size_t p) {
        for (int a = 0; a < 3; ++a) {
            for (int b = a; b < 3; ++b) {
                error = std::max(error,
                                 std::abs(set.leftCauchyGreen(stressIndex(a, b))[p] - exact(a, b)));
            }
        }
    });
    return comm.max(error);
}

// Every particle's B (6 per particle), ordered by id, on every rank.
std::vector<double> gatherCauchyGreen(const ParticleContainer& particles, const Comm& comm) {
    std::vector<long long> ids;
    std::vector<double> values;
    test::forEachParticle(particles, [&](const ParticleSet& set, std::size_t p) {
        ids.push_back(static_cast<long long>(set.ids()[p]));
        for (int c = 0; c < ParticleSet::kCauchyGreenComponents; ++c) {
            values.push_back(set.leftCauchyGreen(c)[p]);
        }
    });
    const std::vector<long long> allIds = test::allGatherv(ids, MPI_LONG_LONG, comm);
    const std::vector<double> all = test::allGatherv(values, MPI_DOUBLE, comm);
    std::vector<std::size_t> order(allIds.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return allIds[a] < allIds[b]; });
    std::vector<double> sorted;
    for (const std::size_t n : order) {
        sorted.insert(sorted.end(), all.begin() + static_cast<long>(6 * n),
                      all.begin() + static_cast<long>(6 * n + 6));
    }
    return sorted;
}

} // namespace

TEST_CASE("B follows dB/dt = L B + B L^T for a constant velocity gradient to second order",
          "[solid][mpi]") {
    const Comm comm;
    Eigen::Matrix2d rotation, stretch, shear, mixed;
    rotation << 0.0, -1.0, 1.0, 0.0;
    stretch << 0.5, 0.0, 0.0, -0.5;
    shear << 0.0, 1.0, 0.0, 0.0;
    mixed << 0.3, 0.6, -0.4, -0.3;

    SECTION("a rigid rotation keeps B = I") {
        const double error = affineError(rotation, 0.01, 40, comm);
        INFO("max |B - I| " << error);
        CHECK(error < 1e-14);
    }
    SECTION("stretch, shear and a mixed gradient converge at second order") {
        for (const auto& [name, A] : {std::pair{"stretch", stretch}, std::pair{"shear", shear},
                                      std::pair{"mixed", mixed}}) {
            const double coarse = affineError(A, 0.02, 20, comm);
            const double fine = affineError(A, 0.01, 40, comm);
            const double order = std::log2(coarse / fine);
            INFO(name << ": error at dt 0.02 " << coarse << ", at 0.01 " << fine << ", order "
                      << order);
            CHECK(coarse < 0.01);
            CHECK(order > 1.8);
            CHECK(order < 2.3);
        }
    }
}

TEST_CASE("A body at rest keeps B = I with the velocity-gradient model", "[solid][mpi]") {
    const Comm comm;
    CaseConfig c = discCase(0.0, 8);
    c.time.mode = TimeStepMode::Fixed;
    c.time.dt = 0.002;
    c.time.maxSteps = 100;
    Simulation sim(c, comm);
    while (!sim.finished()) {
        sim.step();
    }
    double error = 0.0;
    test::forEachParticle(sim.state().particles, [&](const ParticleSet& set, std::size_t p) {
        for (int a = 0; a < 3; ++a) {
            for (int b = a; b < 3; ++b) {
                error = std::max(error, std::abs(set.leftCauchyGreen(stressIndex(a, b))[p] -
                                                 (a == b ? 1.0 : 0.0)));
            }
        }
    });
    error = comm.max(error);
    const SolidDiagnostics d = sim.solid()->diagnostics();
    INFO("max |B - I| " << error << ", max |sigma| " << d.maxStress);
    CHECK(error < 1e-14);
    CHECK(d.maxStress < 1e-14);
}

TEST_CASE("The velocity-gradient model does not depend on the rank count", "[solid][mpi]") {
    CaseConfig c = discCase(1.0, 8);
    c.time.maxSteps = 40;
    struct Result {
        std::vector<double> u, phi, B;
        SolidDiagnostics diagnostics;
        StressQuality quality;
    };
    const auto [parallel, serial] = test::parallelAndSerial(Comm(), [&](const Comm& comm) {
        Simulation sim(c, comm);
        while (!sim.finished()) {
            sim.step();
        }
        return Result{test::gatherCells(sim, sim.state().velocity, 0, comm),
                      test::gatherCells(sim, sim.state().volumeFraction, 0, comm),
                      gatherCauchyGreen(sim.state().particles, comm), sim.solid()->diagnostics(),
                      sim.solid()->stressQuality()};
    });
    REQUIRE(serial.B.size() == parallel.B.size());
    CHECK(test::maxAbs(serial.u) > 0.0);
    CHECK(test::maxAbsDifference(parallel.u, serial.u) == 0.0);
    CHECK(test::maxAbsDifference(parallel.phi, serial.phi) == 0.0);
    CHECK(test::maxAbsDifference(parallel.B, serial.B) == 0.0);
    // The disc has been sheared: B is not I any more.
    CHECK(serial.diagnostics.maxStress > 1e-3);
    // The groups by reference position: the annulus r - 2h < |X - c| < r
    // and the disc inside it, 4 particles per cell (r = 0.2, h = 1/32).
    const double perArea = 4.0 * 32.0 * 32.0, r = 0.2, inner = 0.2 - 2.0 / 32.0;
    CHECK(static_cast<double>(serial.quality.interfaceParticles) ==
          Approx(M_PI * (r * r - inner * inner) * perArea).epsilon(0.05));
    CHECK(static_cast<double>(serial.quality.interiorParticles) ==
          Approx(M_PI * inner * inner * perArea).epsilon(0.05));
    CHECK(parallel.quality.interfaceRoughness == serial.quality.interfaceRoughness);
    CHECK(parallel.quality.interiorRoughness == serial.quality.interiorRoughness);
    CHECK(parallel.diagnostics.detBMinus1P50 == serial.diagnostics.detBMinus1P50);
}
