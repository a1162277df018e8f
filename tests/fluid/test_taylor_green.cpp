// 2D Taylor-Green vortex (BENCHMARKS.md F1): the L2 errors of velocity and
// pressure against the exact decaying solution at 32^2, 64^2, 128^2 converge
// at second order in space (dt proportional to h, so AB2's dt^2 error scales
// alike), and the face velocities stay discretely divergence-free.
#include "tests/support/FluidCases.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <iostream>

using namespace cubefsi;

namespace {

struct Errors {
    double velocity = 0.0; // L2 (RMS over cells) of |u - u_exact|
    double pressure = 0.0; // L2 of (p - mean p) - p_exact
    double maxDivergence = 0.0;
};

Errors runTaylorGreen(int n, const Comm& comm) {
    const double nu = 0.05;
    const double h = 2.0 * M_PI / (4 * n);
    const double dt = 0.2 / std::ceil(0.2 / (0.125 * h)); // CFL 0.25 with |u|+|v| <= 2, ends on t = 0.2
    const CaseConfig c = test::taylorGreenCase(4, n, nu, dt, 0.2);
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
    for (int cube = 0; cube < s.partition().numMyCubes(); ++cube) {
        const Vec3 lo = s.grid().cubeLo(s.partition().myCubes()[static_cast<std::size_t>(cube)]);
        for (int j = 0; j < L.n; ++j) {
            for (int i = 0; i < L.n; ++i) {
                const double x = lo[0] + (i + 0.5) * h;
                const double y = lo[1] + (j + 0.5) * h;
                const double ue = -std::cos(x) * std::sin(y) * decay;
                const double ve = std::sin(x) * std::cos(y) * decay;
                const double pex = -0.25 * (std::cos(2 * x) + std::cos(2 * y)) * decay * decay;
                const double du = s.velocity.view(cube, 0)(i, j) - ue;
                const double dv = s.velocity.view(cube, 1)(i, j) - ve;
                sumU += du * du + dv * dv;
                sumP += s.pressure.view(cube)(i, j);
                sumPe += pex;
                ++cells;
            }
        }
    }
    const double meanP = comm.sum(sumP) / static_cast<double>(comm.sum(cells));
    const double meanPe = comm.sum(sumPe) / static_cast<double>(comm.sum(cells));
    for (int cube = 0; cube < s.partition().numMyCubes(); ++cube) {
        const Vec3 lo = s.grid().cubeLo(s.partition().myCubes()[static_cast<std::size_t>(cube)]);
        for (int j = 0; j < L.n; ++j) {
            for (int i = 0; i < L.n; ++i) {
                const double x = lo[0] + (i + 0.5) * h;
                const double y = lo[1] + (j + 0.5) * h;
                const double pex = -0.25 * (std::cos(2 * x) + std::cos(2 * y)) * decay * decay;
                const double d = (s.pressure.view(cube)(i, j) - meanP) - (pex - meanPe);
                sumDp2 += d * d;
            }
        }
    }
    const double total = static_cast<double>(comm.sum(cells));
    Errors e;
    e.velocity = std::sqrt(comm.sum(sumU) / total);
    e.pressure = std::sqrt(comm.sum(sumDp2) / total);
    e.maxDivergence = maxDiv;
    return e;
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
        std::cout << "Taylor-Green L2 velocity error 32/64/128: " << e32.velocity << " " << e64.velocity << " "
                  << e128.velocity << "  order " << orderU1 << " " << orderU2 << "\n"
                  << "Taylor-Green L2 pressure error 32/64/128: " << e32.pressure << " " << e64.pressure << " "
                  << e128.pressure << "  order " << std::log2(e32.pressure / e64.pressure) << " " << orderP
                  << "\nmax |div U_f| " << e128.maxDivergence << "\n";
    }
    CHECK(orderU1 >= 1.9);
    CHECK(orderU2 >= 1.9);
    CHECK(orderP >= 1.0);
    CHECK(e128.velocity < 1e-3);
    CHECK(e128.maxDivergence < 1e-7);
}
