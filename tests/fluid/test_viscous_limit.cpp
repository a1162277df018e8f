// The explicit viscous limit of AB2 with the full 2 mu D on faces is
// dt = h^2 / (4 (d+1) nu) (core/TimeStepControl.hpp): the grid checkerboard
// u_x = eps (-1)^(i+j[+k]) is its least stable mode. Just below the limit it
// decays, just above it grows -- in 2D and 3D.
#include "core/TimeStepControl.hpp"
#include "tests/support/FluidCases.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace cubefsi;

namespace {

// Max |u_x| after `steps` steps of a periodic checkerboard at dt = factor * limit.
double checkerboardAmplitude(int dim, double factor, int steps, const Comm& comm) {
    const double nu = 0.1;
    const int cubes = 2;
    const int n = 8;
    CaseConfig c;
    c.domain.dimension = dim;
    c.domain.lo = {0.0, 0.0, 0.0};
    c.domain.hi = {1.0, 1.0, 1.0};
    c.mesh.cubes = {cubes, cubes, dim == 3 ? cubes : 1};
    c.mesh.cellsPerCube = n;
    c.fluid.viscosity = nu;
    for (int f = 0; f < 2 * dim; ++f) {
        c.boundary.faces[static_cast<std::size_t>(f)].type = FaceType::Periodic;
    }
    const double h = 1.0 / (cubes * n);
    const double limit = h * h / (4.0 * (dim + 1) * nu);
    c.time.mode = TimeStepMode::Fixed;
    c.time.dt = factor * limit;
    c.time.end = 1e9;
    c.time.maxSteps = steps;
    Simulation sim(c, comm);
    // The controller's limit is the one derived here.
    CHECK(timeStepLimits(sim.state(), comm).viscous == Approx(limit).epsilon(1e-14));
    sim.setVelocity([h, dim](const Vec3& x) {
        int parity = static_cast<int>(std::floor(x[0] / h)) + static_cast<int>(std::floor(x[1] / h));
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
        CHECK(checkerboardAmplitude(dim, 0.97, 100, comm) < 1e-6);
        CHECK(checkerboardAmplitude(dim, 1.05, 100, comm) > 1e-5);
    }
}
