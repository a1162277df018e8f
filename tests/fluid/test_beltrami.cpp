// 3D Ethier-Steinman Beltrami flow (docs/verification.md F2) with Dirichlet data
// from the exact solution on every face: velocity errors at 16^3, 32^3, 48^3
// converge at second order (dt proportional to h).
#include "core/Simulation.hpp"
#include "core/fluid/ExactSolutions.hpp"
#include "cube/CellLoops.hpp"
#include "tests/support/CaseFiles.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>

using namespace cubefsi;

namespace {

// cases/beltrami3d.yaml with cubes^3 cubes (of 8^3 cells) to t = 0.1, at a
// fixed step proportional to h, the pressure solved to 1e-10.
double runBeltrami(int cubes, const Comm& comm) {
    const double end = 0.1; // the case's end time
    const double nu = 0.1;  // its viscosity (density 1)
    const double h = 2.0 / (cubes * 8);
    // Advective CFL about 0.3 (sum |u_a| < 6), half the viscous limit h^2/(16 nu).
    const double dt = end / std::ceil(end / std::min(0.05 * h, 0.5 * h * h / (16.0 * nu)));
    const std::string c3 = std::to_string(cubes);
    const CaseConfig c = test::loadCaseFile(
        "beltrami3d.yaml", {"mesh.cubes=[" + c3 + "," + c3 + "," + c3 + "]", "time.cfl=null",
                            test::setting("time.dt", dt), "poisson.tolerance=1e-10"});
    REQUIRE(c.time.end == end);
    REQUIRE(c.fluid.viscosity == nu);
    REQUIRE(c.mesh.cellsPerCube == 8);
    Simulation sim(c, comm);
    while (!sim.finished()) {
        sim.step();
    }
    const SimulationState& s = sim.state();
    const CubeLayout& L = s.layout();
    const EthierSteinmanFlow exact{c.initial.amplitude, c.initial.wavenumber, nu};
    double sum = 0.0;
    long long cells = 0;
    forEachOwnedCube(s.grid(), s.partition(), [&](const OwnedCube& cube) {
        const Vec3& lo = cube.lo;
        for (int k = 0; k < L.n; ++k) {
            for (int j = 0; j < L.n; ++j) {
                for (int i = 0; i < L.n; ++i) {
                    const Vec3 x = lo + h * Vec3(i + 0.5, j + 0.5, k + 0.5);
                    const Vec3 ue = exact.velocity(x, s.time);
                    for (int a = 0; a < 3; ++a) {
                        const double d = s.velocity.view(cube.local, a)(i, j, k) - ue[a];
                        sum += d * d;
                    }
                    ++cells;
                }
            }
        }
    });
    return std::sqrt(comm.sum(sum) / static_cast<double>(comm.sum(cells)));
}

} // namespace

TEST_CASE("Ethier-Steinman Beltrami flow converges at second order", "[fluid][mpi]") {
    const Comm comm;
    const double e16 = runBeltrami(2, comm);
    const double e32 = runBeltrami(4, comm);
    const double e48 = runBeltrami(6, comm);
    const double order1 = std::log2(e16 / e32);
    const double order2 = std::log(e32 / e48) / std::log(1.5);
    if (comm.isRoot()) {
        std::cout << "Beltrami L2 velocity error 16/32/48: " << e16 << " " << e32 << " " << e48
                  << "  order " << order1 << " " << order2 << "\n";
    }
    CHECK(order1 >= 1.8); // measured 2.00
    CHECK(order2 >= 1.8); // measured 1.96
    CHECK(e48 < 6e-4);    // measured 3.0e-4
}
