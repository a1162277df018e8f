#include "cube/CubeGrid.hpp"
#include "tests/support/TestGrids.hpp"

#include <catch2/catch.hpp>

#include <set>

using namespace cubefsi;

TEST_CASE("CubeGrid ids and lattice indices are inverse", "[cube]") {
    const CubeGrid g(3, Int3{5, 3, 2}, 4, Vec3(1, 2, 3), 0.5, {false, true, false});
    for (int id = 0; id < g.numCubes(); ++id) {
        CHECK(g.id(g.lattice(id)) == id);
    }
    CHECK(g.numCubes() == 30);
    CHECK(g.lattice(7) == Int3{2, 1, 0});
    CHECK(g.hi().isApprox(Vec3(1 + 0.5 * 4 * 5, 2 + 0.5 * 4 * 3, 3 + 0.5 * 4 * 2)));
    CHECK(g.cellOrigin(g.id({4, 2, 1})) == Int3{16, 8, 4});
    CHECK(g.numCells() == 30 * 64);
}

TEST_CASE("CubeGrid neighbours wrap in periodic directions only", "[cube]") {
    const CubeGrid g(3, Int3{3, 2, 2}, 4, Vec3::Zero(), 1.0, {true, false, false});
    CHECK(g.offsets().size() == 26);
    const int c = g.id({0, 0, 0});
    CHECK(g.neighbour(c, Offset{{-1, 0, 0}}) == g.id({2, 0, 0}));
    CHECK(g.neighbour(c, Offset{{0, -1, 0}}) == -1);
    CHECK(g.neighbour(c, Offset{{1, 1, 1}}) == g.id({1, 1, 1}));
    CHECK(g.neighbour(c, Offset{{-1, 1, 0}}) == g.id({2, 1, 0}));
    CHECK(g.isBoundaryFace(c, 2));
    CHECK(!g.isBoundaryFace(c, 0));
    CHECK(!g.isBoundaryFace(c, 1));
    CHECK(!g.isBoundaryFace(c, 3));
    CHECK(g.isBoundaryFace(g.id({1, 1, 1}), 5));
}

TEST_CASE("2D CubeGrid has 8 neighbours and no z faces", "[cube]") {
    const CubeGrid g(2, Int3{4, 4, 7}, 8, Vec3::Zero(), 0.125, {false, false, true});
    CHECK(g.cubes()[2] == 1);
    CHECK(!g.periodic(2));
    CHECK(g.offsets().size() == 8);
    for (const Offset& o : g.offsets()) {
        CHECK(o.d[2] == 0);
    }
    CHECK(!g.isBoundaryFace(0, 4));
    CHECK(!g.isBoundaryFace(0, 5));
    CHECK(g.cellsPerCubeTotal() == 64);
    CHECK(g.globalCells() == Int3{32, 32, 1});
}

TEST_CASE("A single periodic cube is its own neighbour in every direction", "[cube]") {
    const CubeGrid g(3, Int3{1, 1, 1}, 4, Vec3::Zero(), 1.0, {true, true, true});
    for (const Offset& o : g.offsets()) {
        CHECK(g.neighbour(0, o) == 0);
    }
}

TEST_CASE("cubeContaining finds the cube of a point", "[cube]") {
    const CubeGrid g(2, Int3{4, 2, 1}, 8, Vec3(-1, -1, 0), 0.0625, {true, false, false});
    // cube width 0.5: x in [-1, 1), y in [-1, 0)
    CHECK(g.cubeContaining(Vec3(-0.99, -0.99, 0)) == g.id({0, 0, 0}));
    CHECK(g.cubeContaining(Vec3(0.7, -0.2, 0)) == g.id({3, 1, 0}));
    CHECK(g.cubeContaining(Vec3(1.1, -0.5, 0)) == g.id({0, 1, 0})); // periodic wrap in x
    CHECK(g.cubeContaining(Vec3(0.1, 0.0, 0)) == g.id({2, 1, 0}));  // on the top wall
    CHECK(g.cubeContaining(Vec3(0.1, 0.01, 0)) == -1);
}
