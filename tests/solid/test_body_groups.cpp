// BodyGroups: bodies whose deposits cannot share a cell are put in one group
// (greedy, in index order, the same on every rank); a group's deposit is, cell
// by cell, exactly the deposit of the one body whose widened box holds the
// cell; gaps between intervals go through the nearest periodic image.
#include "core/Simulation.hpp"
#include "core/solid/BodyGroups.hpp"
#include "cube/CellLoops.hpp"
#include "cube/HaloExchanger.hpp"
#include "particles/Transfer.hpp"
#include "tests/support/CaseFiles.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

using namespace cubefsi;

namespace {

std::string disc(const std::string& name, double x, double y, double r) {
    return "{name: " + name + ", shape: {type: circle, center: [" + test::exactText(x) + ", " +
           test::exactText(y) + "], radius: " + test::exactText(r) +
           "}, material: {density: 1, shear_modulus: 0.1}, particles_per_cell: 2}";
}

} // namespace

TEST_CASE("Interval gaps go through the nearest periodic image", "[solid]") {
    CHECK(intervalGap(0.1, 0.2, 0.5, 0.6, 1.0, false) == Approx(0.3));
    CHECK(intervalGap(0.5, 0.6, 0.1, 0.2, 1.0, false) == Approx(0.3));
    CHECK(intervalGap(0.1, 0.5, 0.4, 0.6, 1.0, false) == 0.0);
    CHECK(intervalGap(0.02, 0.1, 0.9, 0.97, 1.0, false) == Approx(0.8));
    CHECK(intervalGap(0.02, 0.1, 0.9, 0.97, 1.0, true) == Approx(0.05));
}

TEST_CASE("Bodies apart share a group, and a group's deposit is each body's own", "[solid][mpi]") {
    const Comm comm;
    const double h = 1.0 / 64.0, r = 0.1;
    // 0 and 1 half a cell apart; 2 far from both; 3 three cells beside 2
    // (within the widened boxes' 2 x 2 cells).
    const std::string solids =
        "solids=[" + disc("a", 0.25, 0.25, r) + ", " + disc("b", 0.25 + 2 * r + 0.5 * h, 0.25, r) +
        ", " + disc("c", 0.3, 0.75, r) + ", " + disc("d", 0.5 + 3 * h, 0.75, r) + "]";
    const CaseConfig c =
        test::loadCaseFile("soft_disc_cavity.yaml", {"mesh.cells_per_cube=16", solids});
    Simulation sim(c, comm);
    const SimulationState& s = sim.state();
    const double reach = 2.0 * h;
    BodyGroups groups(s.grid(), 4, reach);
    groups.update(s.particles, comm);
    REQUIRE(groups.numGroups() == 2);
    CHECK(groups.groupOfBody()[0] == 0);
    CHECK(groups.groupOfBody()[1] == 1);
    CHECK(groups.groupOfBody()[2] == 0);
    CHECK(groups.groupOfBody()[3] == 1);
    CHECK(groups.bodyAt(0, Vec3(0.25, 0.25, 0.0)) == 0);
    CHECK(groups.bodyAt(0, Vec3(0.3, 0.75, 0.0)) == 2);
    CHECK(groups.bodyAt(1, Vec3(0.25, 0.25, 0.0)) == -1);
    CHECK(groups.bodyAt(1, Vec3(0.25 + 2 * r, 0.25, 0.0)) == 1);
    CHECK(groups.bodyAt(0, Vec3(0.9, 0.1, 0.0)) == -1);

    // Per cell: the group's deposit equals the deposit of the body that owns
    // the cell, bit for bit, and the other members deposit nothing there.
    const CubeLayout work{2, s.layout().n, 1};
    const int cubes = s.partition().numMyCubes();
    HaloExchanger halo(s.grid(), s.partition(), comm, work, 1);
    ParticleTransfer transfer(s.grid(), s.partition());
    Field groupWeight("group", work, cubes, 1), bodyWeight("body", work, cubes, 1);
    long long mismatches = 0, owned = 0;
    for (int g = 0; g < groups.numGroups(); ++g) {
        transfer.depositToCells(s.particles, groupWeight, BodySelection(groups.groupOfBody(), g),
                                CellKernel::QuadraticBSpline);
        transfer.completeDeposit(halo, DepositFields{&groupWeight, nullptr, kCellCentred});
        for (const int b : groups.members(g)) {
            transfer.depositToCells(s.particles, bodyWeight, b, CellKernel::QuadraticBSpline);
            transfer.completeDeposit(halo, DepositFields{&bodyWeight, nullptr, kCellCentred});
            for (int cube = 0; cube < cubes; ++cube) {
                const Vec3 lo =
                    s.grid().cubeLo(s.partition().myCubes()[static_cast<std::size_t>(cube)]);
                const ConstFieldView wg = groupWeight.cview(cube);
                const ConstFieldView wb = bodyWeight.cview(cube);
                forEachCell(s.layout(), [&](int i, int j, int k) {
                    const bool mine = groups.bodyAt(g, lo + Vec3(i + 0.5, j + 0.5, 0.5) * h) == b;
                    owned += mine && wb(i, j, k) > 0.0 ? 1 : 0;
                    if (mine ? wb(i, j, k) != wg(i, j, k) : wb(i, j, k) != 0.0) {
                        ++mismatches;
                    }
                });
            }
        }
    }
    CHECK(comm.sum(mismatches) == 0);
    CHECK(comm.sum(owned) > 4 * 100); // every disc covers about 150 cells
}
