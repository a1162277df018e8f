// The same flow on 1, 2, 3, 4 ranks: after 20 steps every cell value equals
// the serial answer bit for bit, recomputed on a one-rank communicator.
#include "tests/support/CaseFiles.hpp"
#include "tests/support/CellFields.hpp"
#include "tests/support/SerialReference.hpp"

#include <catch2/catch.hpp>

#include <vector>

using namespace cubefsi;

TEST_CASE("Lid cavity fields after 20 steps do not depend on the rank count", "[fluid][mpi]") {
    const CaseConfig c =
        test::loadCaseFile("cavity2d_re100.yaml",
                           {"mesh.cells_per_cube=8", "time.end=1", "time.max_steps=20"}); // 32^2
    const auto [parallel, serial] = test::parallelAndSerial(Comm(), [&](const Comm& comm) {
        Simulation sim(c, comm);
        while (!sim.finished()) {
            sim.step();
        }
        return std::vector<std::vector<double>>{
            test::gatherCells(sim, sim.state().velocity, 0, comm),
            test::gatherCells(sim, sim.state().velocity, 1, comm),
            test::gatherCells(sim, sim.state().pressure, 0, comm)};
    });
    const double du = test::maxRelativeDifference(parallel[0], serial[0]);
    const double dv = test::maxRelativeDifference(parallel[1], serial[1]);
    const double dp = test::maxRelativeDifference(parallel[2], serial[2]);
    INFO("relative differences u " << du << " v " << dv << " p " << dp);
    // Bit for bit (measured 0 at 2-4 ranks): the solvers' reductions do not
    // depend on the rank count (Comm::sumReproducible).
    CHECK(du == 0.0);
    CHECK(dv == 0.0);
    CHECK(dp == 0.0);
}
