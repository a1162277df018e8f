// The loop layer (cube/CellLoops.hpp): forEachCell and forEachFace visit
// every cell or face once, in k/j/i order with i contiguous; the interior
// algebra matches the formula cell by cell and leaves ghosts alone; the dot
// product has the same bits on any rank count.
#include "core/base/Comm.hpp"
#include "core/base/ExactSum.hpp"
#include "cube/CellLoops.hpp"
#include "cube/Partition.hpp"
#include "tests/support/TestGrids.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <set>
#include <vector>

using namespace cubefsi;
using test::LatticeCase;

namespace {

using Index = std::array<int, 3>;

// The documented order, written out: k outermost, i innermost.
std::vector<Index> nestOrder(const int hi[3]) {
    std::vector<Index> out;
    for (int k = 0; k < hi[2]; ++k) {
        for (int j = 0; j < hi[1]; ++j) {
            for (int i = 0; i < hi[0]; ++i) {
                out.push_back({i, j, k});
            }
        }
    }
    return out;
}

// Deterministic, non-integer values (products and sums round), different per
// global cube and cell.
Real sample(int cube, int i, int j, int k, int salt) {
    return std::sin(0.37 * cube + 1.1 * i + 0.7 * j + 0.3 * k + salt) * (1.0 + 1e-3 * (cube % 7));
}

} // namespace

TEST_CASE("forEachCell visits every interior cell once, k outermost, i innermost and contiguous",
          "[cube]") {
    for (const CubeLayout L : {CubeLayout{2, 5, 2}, CubeLayout{3, 4, 1}, CubeLayout{3, 3, 2}}) {
        INFO("dim " << L.dim << " n " << L.n << " ghost " << L.ghost);
        std::vector<Index> seen;
        forEachCell(L, [&](int i, int j, int k) { seen.push_back({i, j, k}); });
        const int hi[3] = {L.n, L.n, L.nz()};
        CHECK(seen == nestOrder(hi));
        CHECK(std::set<Index>(seen.begin(), seen.end()).size() == seen.size());
        CHECK(seen.size() == static_cast<std::size_t>(L.n * L.n * L.nz()));
        if (L.dim == 2) {
            for (const Index& c : seen) {
                CHECK(c[2] == 0);
            }
        }
        // Consecutive visits within a row are neighbours in memory.
        Field f("f", L, 1);
        const FieldView v = f.view(0);
        const Real* previous = nullptr;
        long long steps = 0;
        forEachCell(L, [&](int i, int j, int k) {
            if (i > 0) {
                steps += &v(i, j, k) - previous == 1 ? 1 : 0;
            }
            previous = &v(i, j, k);
        });
        CHECK(steps == static_cast<long long>((L.n - 1) * L.n * L.nz()));
    }
}

TEST_CASE(
    "forEachFace visits the n+1 faces along the axis and n across it, once each, in k/j/i order",
    "[cube]") {
    for (const CubeLayout L : {CubeLayout{2, 4, 1}, CubeLayout{3, 3, 2}}) {
        for (int axis = 0; axis < L.dim; ++axis) {
            INFO("dim " << L.dim << " axis " << axis);
            std::vector<Index> seen;
            forEachFace(L, axis, [&](int i, int j, int k) { seen.push_back({i, j, k}); });
            int hi[3] = {L.n, L.n, L.nz()};
            hi[axis] += 1;
            CHECK(seen == nestOrder(hi));
            CHECK(std::set<Index>(seen.begin(), seen.end()).size() == seen.size());
            const std::size_t across =
                L.dim == 3 ? static_cast<std::size_t>(L.n * L.n) : static_cast<std::size_t>(L.n);
            CHECK(seen.size() == static_cast<std::size_t>(L.n + 1) * across);
        }
    }
}

TEST_CASE("forEachCellInBox and forEachCubeCell follow the same order", "[cube]") {
    const int lo[3] = {-1, 2, 0};
    const int hi[3] = {2, 4, 3};
    std::vector<Index> seen;
    forEachCellInBox(lo, hi, [&](int i, int j, int k) { seen.push_back({i, j, k}); });
    std::vector<Index> want;
    for (int k = 0; k < 3; ++k) {
        for (int j = 2; j < 4; ++j) {
            for (int i = -1; i < 2; ++i) {
                want.push_back({i, j, k});
            }
        }
    }
    CHECK(seen == want);

    const CubeLayout L{2, 3, 1};
    std::vector<std::array<int, 4>> cells;
    forEachCubeCell(2, L, [&](int lc, int i, int j, int k) { cells.push_back({lc, i, j, k}); });
    REQUIRE(cells.size() == 18);
    CHECK(cells.front() == std::array<int, 4>{0, 0, 0, 0});
    CHECK(cells[1] == std::array<int, 4>{0, 1, 0, 0});
    CHECK(cells[3] == std::array<int, 4>{0, 0, 1, 0});
    CHECK(cells[9] == std::array<int, 4>{1, 0, 0, 0});
}

TEST_CASE(
    "axpy, scaleAdd, subtract and dot match the formulas on the interior and leave ghosts alone",
    "[cube]") {
    for (const int dim : {2, 3}) {
        INFO("dim " << dim);
        const CubeLayout Ly{dim, 4, 2};
        const CubeLayout Lx{dim, 4, 1}; // another ghost width: only interiors line up
        const int cubes = 3;
        Field y("y", Ly, cubes);
        Field x("x", Lx, cubes);
        auto fillAll = [](Field& f, int salt) {
            for (std::size_t s = 0; s < f.data().size(); ++s) {
                f.data()[s] = std::cos(0.1 * static_cast<double>(s) + salt);
            }
        };
        fillAll(y, 1);
        fillAll(x, 2);
        const Field y0 = y;
        const Real a = 0.3;

        axpy(y, a, x);
        long long wrong = 0;
        forEachCubeCell(cubes, Ly, [&](int lc, int i, int j, int k) {
            wrong += y.view(lc)(i, j, k) != y0.view(lc)(i, j, k) + a * x.view(lc)(i, j, k) ? 1 : 0;
        });
        CHECK(wrong == 0);

        const Field y1 = y;
        scaleAdd(y, a, x);
        forEachCubeCell(cubes, Ly, [&](int lc, int i, int j, int k) {
            wrong += y.view(lc)(i, j, k) != a * y1.view(lc)(i, j, k) + x.view(lc)(i, j, k) ? 1 : 0;
        });
        CHECK(wrong == 0);

        const Field y2 = y;
        subtract(y, a);
        forEachCubeCell(cubes, Ly, [&](int lc, int i, int j, int k) {
            wrong += y.view(lc)(i, j, k) != y2.view(lc)(i, j, k) - a ? 1 : 0;
        });
        CHECK(wrong == 0);

        // Ghost cells: everything outside the interior is as it was.
        long long ghostsChanged = 0;
        for (int lc = 0; lc < cubes; ++lc) {
            const int lo[3] = {-Ly.ghost, -Ly.ghost, -Ly.gz()};
            const int hi[3] = {Ly.n + Ly.ghost, Ly.n + Ly.ghost, Ly.nz() + Ly.gz()};
            forEachCellInBox(lo, hi, [&](int i, int j, int k) {
                const bool interior =
                    i >= 0 && i < Ly.n && j >= 0 && j < Ly.n && k >= 0 && k < Ly.nz();
                if (!interior) {
                    ghostsChanged += y.view(lc)(i, j, k) != y0.view(lc)(i, j, k) ? 1 : 0;
                }
            });
        }
        CHECK(ghostsChanged == 0);

        // Per-cube partials by hand, in the documented order.
        const std::vector<double> partials = perCubeDots(y, x);
        REQUIRE(partials.size() == static_cast<std::size_t>(cubes));
        for (int lc = 0; lc < cubes; ++lc) {
            double s = 0.0;
            for (int k = 0; k < Ly.nz(); ++k) {
                for (int j = 0; j < Ly.n; ++j) {
                    for (int i = 0; i < Ly.n; ++i) {
                        s += y.view(lc)(i, j, k) * x.view(lc)(i, j, k);
                    }
                }
            }
            CHECK(partials[static_cast<std::size_t>(lc)] == s);
        }
        const Comm self(MPI_COMM_SELF);
        ExactSum exact;
        for (double p : partials) {
            exact.add(p);
        }
        CHECK(dot(self, y, x) == exact.toDouble());
    }
}

TEST_CASE("dot has the same bits on any number of ranks", "[cube][mpi]") {
    const Comm comm;
    const std::vector<LatticeCase> cases = {
        {3, {3, 2, 2}, 4, {true, false, true}},
        {2, {4, 3, 1}, 8, {false, false, false}},
    };
    for (const LatticeCase& lc : cases) {
        INFO(lc.name());
        const CubeGrid grid = lc.grid();
        const Partition part = Partition::build(grid, comm);
        const CubeLayout L{lc.dim, lc.n, 1};
        Field a("a", L, part.numMyCubes());
        Field b("b", L, part.numMyCubes());
        for (int cube : part.myCubes()) {
            const FieldView av = a.view(part.localIndex(cube));
            const FieldView bv = b.view(part.localIndex(cube));
            forEachCell(L, [&](int i, int j, int k) {
                av(i, j, k) = sample(cube, i, j, k, 0);
                bv(i, j, k) = sample(cube, i, j, k, 5);
            });
        }
        // The reference, the same on every rank and every rank count: each
        // cube's partial in the documented order, summed exactly.
        ExactSum exact;
        long double hand = 0.0L;
        for (int cube = 0; cube < grid.numCubes(); ++cube) {
            double partial = 0.0;
            forEachCell(L, [&](int i, int j, int k) {
                partial += sample(cube, i, j, k, 0) * sample(cube, i, j, k, 5);
                hand +=
                    static_cast<long double>(sample(cube, i, j, k, 0)) * sample(cube, i, j, k, 5);
            });
            exact.add(partial);
        }
        const double d = dot(comm, a, b);
        CHECK(d == exact.toDouble());
        CHECK(d == Approx(static_cast<double>(hand)).epsilon(1e-13));
        // Every rank agrees on the bits.
        CHECK(comm.max(d) == comm.min(d));
    }
}

TEST_CASE("forEachOwnedCube hands every owned cube once, in local order, with its id, corner and "
          "boundary faces") {
    const Comm comm(MPI_COMM_WORLD);
    for (const LatticeCase& c : {LatticeCase{2, {4, 3, 1}, 4, {false, true, false}},
                                 LatticeCase{3, {3, 2, 2}, 2, {true, false, false}}}) {
        INFO(c.name());
        const CubeGrid grid = c.grid();
        const Partition part = Partition::build(grid, comm);
        int visits = 0;
        int boundaryFaces = 0;
        forEachOwnedCube(grid, part, [&](const OwnedCube& cube) {
            CHECK(cube.local == visits);
            CHECK(cube.id == part.myCubes()[static_cast<std::size_t>(visits)]);
            CHECK(part.localIndex(cube.id) == cube.local);
            CHECK(cube.lo == grid.cubeLo(cube.id));
            for (int f = 0; f < kNumFaces; ++f) {
                CHECK(cube.isBoundaryFace(f) == grid.isBoundaryFace(cube.id, f));
                boundaryFaces += cube.isBoundaryFace(f) ? 1 : 0;
            }
            ++visits;
        });
        CHECK(visits == part.numMyCubes());
        // The non-periodic faces of the whole lattice, over all ranks.
        int expected = 0;
        for (int a = 0; a < c.dim; ++a) {
            if (!c.periodic[static_cast<std::size_t>(a)]) {
                expected +=
                    2 * c.cubes[0] * c.cubes[1] * c.cubes[2] / c.cubes[static_cast<std::size_t>(a)];
            }
        }
        CHECK(comm.sum(static_cast<long long>(boundaryFaces)) == expected);
    }
}

TEST_CASE("Field::cview reads what view wrote") {
    const CubeLayout L{2, 4, 1};
    Field f("f", L, 2, 2);
    f.view(1, 1)(2, 3, 0) = 7.5;
    const ConstFieldView v = f.cview(1, 1);
    CHECK(v(2, 3, 0) == 7.5);
    CHECK(f.cview(0, 0)(2, 3, 0) == 0.0);
}
