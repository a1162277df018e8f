// Fluid at rest under gravity in a closed box (docs/verification.md S5's box without
// the disc): the pressure is hydrostatic, dp/dy = rho g_y, and nothing moves.
#include "tests/support/CaseFiles.hpp"
#include "tests/support/CellFields.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <iostream>

using namespace cubefsi;

TEST_CASE("Hydrostatic balance in a closed box", "[fluid][mpi]") {
    const Comm comm;
    // cases/heavy_disc_settling.yaml without its disc, 16 x 32 cells, the
    // default (crank_nicolson) viscous step, 100 fixed steps of 0.005.
    const CaseConfig c = test::loadCaseFile("heavy_disc_settling.yaml",
                                            {"solids=null", "mesh.cells_per_cube=8",
                                             "fluid.viscous_time_integration=crank_nicolson",
                                             "time.cfl=null", "time.dt=0.005", "time.end=0.5"});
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
        auto at = [&](int row) {
            return p[static_cast<std::size_t>((row / 8) * 2 * 64 + 3 + 8 * (row % 8))];
        };
        worstSlope = std::max(worstSlope, std::abs((at(gj + 1) - at(gj)) / h + 1.0));
    }
    if (comm.isRoot()) {
        std::cout << "hydrostatic: max |u| " << maxSpeed << ", max |dp/dy - rho g| " << worstSlope
                  << "\n";
    }
    // Both are round-off (at 1-4 ranks: 1.2e-15 and 1.8e-15; the slope's own
    // scale is eps max|p| / h ~ 7e-15).
    CHECK(maxSpeed < 1e-14);
    CHECK(worstSlope < 1e-14);
}
