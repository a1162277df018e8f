// 2D Taylor-Green vortex (docs/verification.md F1): the L2 errors of velocity and
// pressure against the exact decaying solution at 32^2, 64^2, 128^2 converge
// at second order in space (dt proportional to h, so AB2's dt^2 error scales
// alike), and the face velocities stay discretely divergence-free.
#include "cube/CellLoops.hpp"
#include "tests/support/CaseFiles.hpp"
#include "tests/support/CellFields.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <iostream>
#include <string>
#include <vector>

using namespace cubefsi;

namespace {

// cases/taylor_green2d.yaml (4 x 4 cubes, nu = 0.05) with n^2 cells per cube
// and a fixed step dt to t = end, the pressure solved to 1e-10.
CaseConfig taylorGreenCase(int n, double dt, double end) {
    return test::loadCaseFile("taylor_green2d.yaml",
                              {"mesh.cells_per_cube=" + std::to_string(n),
                               test::setting("time.dt", dt), test::setting("time.end", end),
                               "poisson.tolerance=1e-10"});
}

struct Errors {
    double velocity = 0.0; // L2 (RMS over cells) of |u - u_exact|
    double pressure = 0.0; // L2 of (p - mean p) - p_exact
    double maxDivergence = 0.0;
};

// dt: 0 for CFL 0.25 (|u|+|v| <= 2), ending on t = 0.2.
Errors runTaylorGreen(int n, const Comm& comm,
                      ViscousIntegration viscous = ViscousIntegration::Explicit, double dt = 0.0) {
    const double h = 2.0 * M_PI / (4 * n);
    if (dt <= 0.0) {
        dt = 0.2 / std::ceil(0.2 / (0.125 * h));
    }
    CaseConfig c = taylorGreenCase(n, dt, 0.2);
    const double nu = c.fluid.viscosity / c.fluid.density;
    c.fluid.viscousIntegration = viscous;
    c.fluid.viscousTolerance = 1e-10;
    Simulation sim(c, comm);
    double maxDiv = 0.0;
    while (!sim.finished()) {
        sim.step();
        maxDiv = std::max(maxDiv, sim.maxDivergence());
    }
    const SimulationState& s = sim.state();
    const double t = s.time;
    const double decay = std::exp(-2.0 * nu * t);
    const CubeLayout& L = s.layout();
    double sumU = 0.0;
    double sumP = 0.0;
    double sumPe = 0.0;
    double sumDp2 = 0.0;
    long long cells = 0;
    // Pressure is defined up to a constant: compare mean-removed fields.
    forEachOwnedCube(s.grid(), s.partition(), [&](const OwnedCube& cube) {
        const Vec3& lo = cube.lo;
        for (int j = 0; j < L.n; ++j) {
            for (int i = 0; i < L.n; ++i) {
                const double x = lo[0] + (i + 0.5) * h;
                const double y = lo[1] + (j + 0.5) * h;
                const double ue = -std::cos(x) * std::sin(y) * decay;
                const double ve = std::sin(x) * std::cos(y) * decay;
                const double pex = -0.25 * (std::cos(2 * x) + std::cos(2 * y)) * decay * decay;
                const double du = s.velocity.view(cube.local, 0)(i, j) - ue;
                const double dv = s.velocity.view(cube.local, 1)(i, j) - ve;
                sumU += du * du + dv * dv;
                sumP += s.pressure.view(cube.local)(i, j);
                sumPe += pex;
                ++cells;
            }
        }
    });
    const double meanP = comm.sum(sumP) / static_cast<double>(comm.sum(cells));
    const double meanPe = comm.sum(sumPe) / static_cast<double>(comm.sum(cells));
    forEachOwnedCube(s.grid(), s.partition(), [&](const OwnedCube& cube) {
        const Vec3& lo = cube.lo;
        for (int j = 0; j < L.n; ++j) {
            for (int i = 0; i < L.n; ++i) {
                const double x = lo[0] + (i + 0.5) * h;
                const double y = lo[1] + (j + 0.5) * h;
                const double pex = -0.25 * (std::cos(2 * x) + std::cos(2 * y)) * decay * decay;
                const double d = (s.pressure.view(cube.local)(i, j) - meanP) - (pex - meanPe);
                sumDp2 += d * d;
            }
        }
    });
    const double total = static_cast<double>(comm.sum(cells));
    Errors e;
    e.velocity = std::sqrt(comm.sum(sumU) / total);
    e.pressure = std::sqrt(comm.sum(sumDp2) / total);
    e.maxDivergence = maxDiv;
    return e;
}

// A decaying shear wave u_x = sin(4 y) on the periodic square, 32^2, to t = 1
// at a fixed dt: no advection and no pressure, so the fixed-mesh differences
// between step sizes are the viscous time integration's own error.
std::vector<double> shearWave(double dt, const Comm& comm) {
    CaseConfig c = taylorGreenCase(8, dt, 1.0);
    c.initial.velocity = InitialVelocity::Rest;
    c.fluid.viscousIntegration = ViscousIntegration::CrankNicolson;
    c.fluid.viscousTolerance = 1e-12;
    Simulation sim(c, comm);
    sim.setVelocity([](const Vec3& x) { return Vec3(std::sin(4.0 * x[1]), 0.0, 0.0); });
    while (!sim.finished()) {
        sim.step();
    }
    return test::gatherCells(sim, sim.state().velocity, 0, comm);
}

// Max over cells of |u_a - u_b| between two runs' velocity fields.
double velocityDistance(int n, double dtA, double dtB, const Comm& comm,
                        ViscousIntegration viscous) {
    auto velocities = [&](double dt) {
        CaseConfig c = taylorGreenCase(n, dt, 0.4);
        c.fluid.viscousIntegration = viscous;
        c.fluid.viscousTolerance = 1e-12;
        c.poisson.tolerance = 1e-12;
        Simulation sim(c, comm);
        while (!sim.finished()) {
            sim.step();
        }
        std::vector<double> u = test::gatherCells(sim, sim.state().velocity, 0, comm);
        const std::vector<double> v = test::gatherCells(sim, sim.state().velocity, 1, comm);
        u.insert(u.end(), v.begin(), v.end());
        return u;
    };
    return test::maxAbsDifference(velocities(dtA), velocities(dtB));
}

} // namespace

TEST_CASE("Taylor-Green vortex converges at second order", "[fluid][mpi]") {
    const Comm comm;
    const Errors e32 = runTaylorGreen(8, comm);
    const Errors e64 = runTaylorGreen(16, comm);
    const Errors e128 = runTaylorGreen(32, comm);
    const double orderU1 = std::log2(e32.velocity / e64.velocity);
    const double orderU2 = std::log2(e64.velocity / e128.velocity);
    const double orderP = std::log2(e64.pressure / e128.pressure);
    if (comm.isRoot()) {
        std::cout << "Taylor-Green L2 velocity error 32/64/128: " << e32.velocity << " "
                  << e64.velocity << " " << e128.velocity << "  order " << orderU1 << " " << orderU2
                  << "\n"
                  << "Taylor-Green L2 pressure error 32/64/128: " << e32.pressure << " "
                  << e64.pressure << " " << e128.pressure << "  order "
                  << std::log2(e32.pressure / e64.pressure) << " " << orderP << "\nmax |div U_f| "
                  << e128.maxDivergence << "\n";
    }
    CHECK(orderU1 >= 1.9);             // measured 2.91
    CHECK(orderU2 >= 1.9);             // measured 2.92
    CHECK(orderP >= 1.0);              // measured 1.56
    CHECK(e128.velocity < 1.5e-5);     // measured 7.5e-6
    CHECK(e128.maxDivergence < 3e-13); // measured 1.4e-13 (the largest over the run's steps)
}

TEST_CASE(
    "Taylor-Green vortex with Crank-Nicolson viscosity at CFL 0.5: second order in space and time",
    "[fluid][mpi][viscous]") {
    const Comm comm;
    // The step of CFL 0.5 (|u| + |v| <= 2), rounded down to end on t = 0.2: the
    // controller's own steps would leave a partial last step whose size
    // jumps from mesh to mesh, and with it the error at t = 0.2.
    auto cfl05 = [](int n) {
        const double h = 2.0 * M_PI / (4 * n);
        return 0.2 / std::ceil(0.2 / (0.25 * h));
    };
    const Errors e32 = runTaylorGreen(8, comm, ViscousIntegration::CrankNicolson, cfl05(8));
    const Errors e64 = runTaylorGreen(16, comm, ViscousIntegration::CrankNicolson, cfl05(16));
    const Errors e128 = runTaylorGreen(32, comm, ViscousIntegration::CrankNicolson, cfl05(32));
    const double orderU1 = std::log2(e32.velocity / e64.velocity);
    const double orderU2 = std::log2(e64.velocity / e128.velocity);
    // In time. The shear wave isolates the viscous integration: its fixed-mesh
    // differences fall by 4 per halving of dt (second order). The
    // Taylor-Green vortex's fixed-mesh differences are dominated instead by
    // the collocated Rhie-Chow term, O(dt h^2) (docs/method.md): at the same
    // dt pair they fall by 4 from 32^2 to 64^2, with the spatial error.
    const auto w1 = shearWave(0.1, comm);
    const auto w2 = shearWave(0.05, comm);
    const auto w3 = shearWave(0.025, comm);
    const double s1 = test::maxAbsDifference(w1, w2);
    const double s2 = test::maxAbsDifference(w2, w3);
    const double dCoarse = velocityDistance(8, 0.04, 0.02, comm, ViscousIntegration::CrankNicolson);
    const double dFine = velocityDistance(16, 0.04, 0.02, comm, ViscousIntegration::CrankNicolson);
    if (comm.isRoot()) {
        std::cout << "Taylor-Green (crank_nicolson, cfl 0.5) L2 velocity error 32/64/128: "
                  << e32.velocity << " " << e64.velocity << " " << e128.velocity << "  order "
                  << orderU1 << " " << orderU2
                  << "\nshear wave (crank_nicolson) differences dt 0.1/0.05/0.025: " << s1 << " "
                  << s2 << "  ratio " << s1 / s2
                  << "\nTaylor-Green dt 0.04 vs 0.02 at 32^2 / 64^2: " << dCoarse << " " << dFine
                  << "  ratio " << dCoarse / dFine << "\nmax |div U_f| " << e128.maxDivergence
                  << "\n";
    }
    CHECK(orderU1 >= 1.9);
    CHECK(orderU2 >= 1.9);
    CHECK(e128.velocity < 3e-5); // measured 1.40e-5 (the explicit test's, at half the step: 7.5e-6)
    CHECK(e128.maxDivergence < 5.5e-13); // measured 2.7e-13 (the largest over the run's steps)
    CHECK(s1 / s2 >= 3.5);
    CHECK(dCoarse / dFine >= 3.5);
}
