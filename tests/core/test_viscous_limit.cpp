// The explicit viscous limit of AB2 with the full 2 mu D on faces is
// dt = h^2 / (4 (d+1) nu) (core/TimeStepControl.hpp): the grid checkerboard
// u_x = eps (-1)^(i+j[+k]) is its least stable mode. Just below the limit it
// decays, just above it grows -- in 2D and 3D. With crank_nicolson and a
// uniform viscosity there is no viscous bound: noise decays far beyond it.
#include "core/TimeStepControl.hpp"
#include "tests/support/CellFields.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <utility>

using namespace cubefsi;

namespace {

constexpr double kNu = 0.1;
constexpr int kCubes = 2;
constexpr int kCells = 8; // per cube side
constexpr double kH = 1.0 / (kCubes * kCells);

// The periodic unit box of these tests, kCubes^d cubes of kCells, viscosity
// kNu, `steps` fixed steps of dt. Built here, not read from cases/: no case
// is a periodic unit box in 2D and 3D, and the tests set its step as a
// multiple of the limit they derive from kH and kNu.
CaseConfig periodicBox(int dim, ViscousIntegration viscous, double dt, int steps) {
    CaseConfig c;
    c.domain.dimension = dim;
    c.domain.hi = {1.0, 1.0, 1.0};
    c.mesh.cubes = {kCubes, kCubes, dim == 3 ? kCubes : 1};
    c.mesh.cellsPerCube = kCells;
    c.fluid.viscosity = kNu;
    c.fluid.viscousIntegration = viscous;
    for (int f = 0; f < 2 * dim; ++f) {
        c.boundary.faces[static_cast<std::size_t>(f)].type = FaceType::Periodic;
    }
    c.time.mode = TimeStepMode::Fixed;
    c.time.dt = dt;
    c.time.end = 1e9;
    c.time.maxSteps = steps;
    return c;
}

// Max |u_x| after `steps` steps of a periodic checkerboard at dt = factor * limit.
double checkerboardAmplitude(int dim, double factor, int steps, const Comm& comm) {
    const double h = kH;
    const double limit = h * h / (4.0 * (dim + 1) * kNu);
    Simulation sim(periodicBox(dim, ViscousIntegration::Explicit, factor * limit, steps), comm);
    // The controller's limit is the one derived here.
    CHECK(timeStepLimits(sim.state(), comm).viscous == Approx(limit).epsilon(1e-14));
    sim.setVelocity([h, dim](const Vec3& x) {
        int parity =
            static_cast<int>(std::floor(x[0] / h)) + static_cast<int>(std::floor(x[1] / h));
        if (dim == 3) {
            parity += static_cast<int>(std::floor(x[2] / h));
        }
        return Vec3(parity % 2 == 0 ? 1e-6 : -1e-6, 0.0, 0.0);
    });
    while (!sim.finished()) {
        sim.step();
    }
    double amplitude = 0.0;
    for (double v : test::gatherCells(sim, sim.state().velocity, 0, comm)) {
        amplitude = std::max(amplitude, std::abs(v));
    }
    return amplitude;
}

} // namespace

TEST_CASE("Viscous time-step limit: stable below, unstable above", "[fluid][mpi]") {
    const Comm comm;
    for (int dim : {2, 3}) {
        INFO("dimension " << dim);
        const double below = checkerboardAmplitude(dim, 0.97, 100, comm);
        const double above = checkerboardAmplitude(dim, 1.05, 100, comm);
        if (comm.isRoot()) {
            std::printf("viscous limit %dD: checkerboard 1e-6 after 100 steps at 0.97 / 1.05 x the "
                        "limit: %.3e / %.3e\n",
                        dim, below, above);
        }
        // Measured in 2D and 3D: 5.5e-9 below, 2.3e-4 above.
        CHECK(below < 1.2e-8);
        CHECK(above > 1.1e-4);
    }
}

namespace {

// Max |u - mean u| after `steps` steps from noise of 1e-6 in every component,
// crank_nicolson, at dt = factor * h^2 / ((d-1) nu); also checks that the
// controller sets no viscous bound there (mu is uniform).
double noiseAmplitude(int dim, double factor, int steps, const Comm& comm) {
    const double h = kH;
    const double limit = h * h / ((dim - 1) * kNu);
    Simulation sim(periodicBox(dim, ViscousIntegration::CrankNicolson, factor * limit, steps),
                   comm);
    CHECK(timeStepLimits(sim.state(), comm, 0.0, ViscousIntegration::CrankNicolson).viscous == 0.0);
    sim.setVelocity([h](const Vec3& x) {
        const int i = static_cast<int>(std::floor(x[0] / h)),
                  j = static_cast<int>(std::floor(x[1] / h)),
                  k = static_cast<int>(std::floor(x[2] / h));
        auto hash = [](unsigned v) { // an integer hash: reproducible noise in [-1/2, 1/2]
            v ^= v >> 16;
            v *= 0x7feb352dU;
            v ^= v >> 15;
            v *= 0x846ca68bU;
            v ^= v >> 16;
            return (v & 0xffff) / 65535.0 - 0.5;
        };
        const unsigned key = static_cast<unsigned>(i + 97 * j + 9973 * k);
        return Vec3(1e-6 * hash(key), 1e-6 * hash(key + 1234567U), 1e-6 * hash(key + 7654321U));
    });
    while (!sim.finished()) {
        sim.step();
    }
    // The mean flow (the noise's mean) is not damped: measure about it.
    double amplitude = 0.0;
    for (int a = 0; a < dim; ++a) {
        const std::vector<double> u = test::gatherCells(sim, sim.state().velocity, a, comm);
        double mean = 0.0;
        for (double v : u) {
            mean += v / static_cast<double>(u.size());
        }
        for (double v : u) {
            amplitude = std::max(amplitude, std::abs(v - mean));
        }
    }
    return amplitude;
}

} // namespace

TEST_CASE("Crank-Nicolson viscosity: constant mu has no viscous time-step bound",
          "[fluid][mpi][viscous]") {
    const Comm comm;
    for (int dim : {2, 3}) {
        INFO("dimension " << dim);
        // Noise of 1e-6 in every component decays at up to 128 times the
        // explicit cross term's own bound rho h^2 / ((d-1) mu) (slowly there:
        // Crank-Nicolson's amplification of the stiffest modes tends to -1).
        // The bounds of the amplitude after 200 steps, twice the larger of the
        // 2D and 3D measurements (1.9e-15 / 5.9e-15, 2.1e-11 / 2.1e-13,
        // 8.5e-8 / 9.9e-8).
        for (const auto& [factor, bound] :
             {std::pair{1.0, 1.2e-14}, std::pair{8.0, 5e-11}, std::pair{128.0, 2e-7}}) {
            INFO("factor " << factor);
            const double amplitude = noiseAmplitude(dim, factor, 200, comm);
            if (comm.isRoot()) {
                std::printf(
                    "crank_nicolson %dD: noise 1e-6 after 200 steps at %g x the bound: %.3e\n", dim,
                    factor, amplitude);
            }
            CHECK(amplitude < bound);
        }
    }
}
