// 3D Ethier-Steinman Beltrami flow (docs/verification.md F2) with Dirichlet data
// from the exact solution on every face: velocity errors at 16^3, 32^3, 48^3
// converge at second order (dt proportional to h).
#include "core/fluid/ExactSolutions.hpp"
#include "tests/support/FluidCases.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <iostream>

using namespace cubefsi;

namespace {

double runBeltrami(int cubes, int n, const Comm& comm) {
    CaseConfig c;
    c.name = "beltrami_test";
    c.domain.dimension = 3;
    c.domain.lo = {-1.0, -1.0, -1.0};
    c.domain.hi = {1.0, 1.0, 1.0};
    c.mesh.cubes = {cubes, cubes, cubes};
    c.mesh.cellsPerCube = n;
    c.fluid.viscosity = 0.1;
    for (auto& f : c.boundary.faces) {
        f.type = FaceType::Inflow;
        f.exactProfile = true;
    }
    c.initial.velocity = InitialVelocity::EthierSteinman;
    c.initial.amplitude = M_PI / 4.0;
    c.initial.wavenumber = M_PI / 2.0;
    const double h = 2.0 / (cubes * n);
    const double end = 0.1;
    c.time.end = end;
    c.time.mode = TimeStepMode::Fixed;
    // Advective CFL about 0.3 (sum |u_a| < 6), half the viscous limit h^2/(16 nu).
    c.time.dt = end / std::ceil(end / std::min(0.05 * h, 0.5 * h * h / (16.0 * 0.1)));
    c.poisson.tolerance = 1e-10;
    Simulation sim(c, comm);
    while (!sim.finished()) {
        sim.step();
    }
    const SimulationState& s = sim.state();
    const CubeLayout& L = s.layout();
    const EthierSteinmanFlow exact{c.initial.amplitude, c.initial.wavenumber, 0.1};
    double sum = 0.0;
    long long cells = 0;
    for (int cube = 0; cube < s.partition().numMyCubes(); ++cube) {
        const Vec3 lo = s.grid().cubeLo(s.partition().myCubes()[static_cast<std::size_t>(cube)]);
        for (int k = 0; k < L.n; ++k) {
            for (int j = 0; j < L.n; ++j) {
                for (int i = 0; i < L.n; ++i) {
                    const Vec3 x = lo + h * Vec3(i + 0.5, j + 0.5, k + 0.5);
                    const Vec3 ue = exact.velocity(x, s.time);
                    for (int a = 0; a < 3; ++a) {
                        const double d = s.velocity.view(cube, a)(i, j, k) - ue[a];
                        sum += d * d;
                    }
                    ++cells;
                }
            }
        }
    }
    return std::sqrt(comm.sum(sum) / static_cast<double>(comm.sum(cells)));
}

} // namespace

TEST_CASE("Ethier-Steinman Beltrami flow converges at second order", "[fluid][mpi]") {
    const Comm comm;
    const double e16 = runBeltrami(2, 8, comm);
    const double e32 = runBeltrami(4, 8, comm);
    const double e48 = runBeltrami(6, 8, comm);
    const double order1 = std::log2(e16 / e32);
    const double order2 = std::log(e32 / e48) / std::log(1.5);
    if (comm.isRoot()) {
        std::cout << "Beltrami L2 velocity error 16/32/48: " << e16 << " " << e32 << " " << e48 << "  order "
                  << order1 << " " << order2 << "\n";
    }
    CHECK(order1 >= 1.8);
    CHECK(order2 >= 1.8);
}
