// Fluid at rest under gravity in a closed box (docs/verification.md S5's box without
// the disc): the pressure is hydrostatic, dp/dy = rho g_y, and nothing moves.
#include "tests/support/FluidCases.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <iostream>

using namespace cubefsi;

TEST_CASE("Hydrostatic balance in a closed box", "[fluid][mpi]") {
    const Comm comm;
    CaseConfig c;
    c.domain.dimension = 2;
    c.domain.lo = {0.0, 0.0, 0.0};
    c.domain.hi = {1.0, 2.0, 1.0};
    c.mesh.cubes = {2, 4, 1};
    c.mesh.cellsPerCube = 8;
    c.fluid.density = 1.0;
    c.fluid.viscosity = 0.01;
    c.fluid.gravity = {0.0, -1.0, 0.0};
    c.time.mode = TimeStepMode::Fixed;
    c.time.dt = 0.005;
    c.time.end = 0.5;
    Simulation sim(c, comm);
    while (!sim.finished()) {
        sim.step();
    }
    double maxSpeed = 0.0;
    for (int comp = 0; comp < 2; ++comp) {
        for (double v : test::gatherCells(sim, sim.state().velocity, comp, comm)) {
            maxSpeed = std::max(maxSpeed, std::abs(v));
        }
    }
    const auto p = test::gatherCells(sim, sim.state().pressure, 0, comm);
    // p along the column i = 3 of the cubes in x = 0: rows j in cube (0, cy).
    const double h = 1.0 / 16;
    double worstSlope = 0.0;
    for (int gj = 0; gj + 1 < 32; ++gj) {
        auto at = [&](int row) { return p[static_cast<std::size_t>((row / 8) * 2 * 64 + 3 + 8 * (row % 8))]; };
        worstSlope = std::max(worstSlope, std::abs((at(gj + 1) - at(gj)) / h + 1.0));
    }
    if (comm.isRoot()) {
        std::cout << "hydrostatic: max |u| " << maxSpeed << ", max |dp/dy - rho g| " << worstSlope << "\n";
    }
    CHECK(maxSpeed < 1e-10);
    CHECK(worstSlope < 1e-8);
}
