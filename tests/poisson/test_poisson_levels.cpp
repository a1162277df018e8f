// Building blocks of the Poisson multigrid: the grid transfers (linear
// functions reproduced, prolongAdd's fine ghosts), the coarse face
// coefficients, and the coarsest-level direct solve.
//
// Every expected value is independent of the rank count, and every REQUIRE
// tests a value that is identical on all ranks (global reductions), so a
// failure never leaves some ranks waiting in a collective.
#include "core/poisson/PoissonCoarseSolver.hpp"
#include "core/poisson/PoissonLevel.hpp"
#include "core/poisson/PoissonTransfer.hpp"
#include "tests/support/PoissonLevels.hpp"
#include "tests/support/PoissonProblems.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

using namespace cubefsi;
using namespace cubefsi::test;

TEST_CASE("Poisson: transfers reproduce linear functions", "[poisson]") {
    for (int dim : {2, 3}) {
        const int nc = 4;
        // Cell centres in units of the coarse cell: coarse I at I + 1/2, fine i at (i + 1/2) / 2.
        auto linear = [dim](Real x, Real y, Real z) {
            return 0.3 + 1.7 * x - 0.9 * y + (dim == 3 ? 0.6 * z : 0.0);
        };
        Field coarse("coarse", CubeLayout{dim, nc, 1}, 1);
        Field fine("fine", CubeLayout{dim, 2 * nc, 2}, 1);
        Field back("back", CubeLayout{dim, nc, 1}, 1);
        const int gz = dim == 3 ? 1 : 0;
        const FieldView c = coarse.view(0);
        for (int k = -gz; k < (dim == 3 ? nc : 1) + gz; ++k) {
            for (int j = -1; j <= nc; ++j) {
                for (int i = -1; i <= nc; ++i) {
                    c(i, j, k) = linear(i + 0.5, j + 0.5, k + 0.5);
                }
            }
        }
        prolongAdd(coarse, fine);
        restrictAverage(fine, back);
        double errP = 0.0;
        double errR = 0.0;
        const ConstFieldView f = fine.cview(0);
        // The first ghost layer of fine too (prolongAdd writes it).
        for (int k = -gz; k < (dim == 3 ? 2 * nc : 1) + gz; ++k) {
            for (int j = -1; j <= 2 * nc; ++j) {
                for (int i = -1; i <= 2 * nc; ++i) {
                    errP = std::max(errP, std::abs(f(i, j, k) - linear((i + 0.5) / 2, (j + 0.5) / 2,
                                                                       (k + 0.5) / 2)));
                }
            }
        }
        for (int k = 0; k < (dim == 3 ? nc : 1); ++k) {
            for (int j = 0; j < nc; ++j) {
                for (int i = 0; i < nc; ++i) {
                    errR = std::max(errR, std::abs(back.view(0)(i, j, k) - c(i, j, k)));
                }
            }
        }
        CHECK(errP < 1e-13);
        CHECK(errR < 1e-13);
    }
}

TEST_CASE("Poisson: prolongAdd leaves the fine ghosts equal to the neighbours' new values",
          "[poisson][mpi]") {
    // The V-cycle relies on it instead of exchanging after the prolongation.
    const Comm comm;
    for (const ProblemSpec& s : {spec(2, 32, 8, AxisKind::Periodic, AxisKind::Outflow),
                                 spec(3, 16, 4, AxisKind::Outflow, AxisKind::Periodic)}) {
        Problem pr(s, comm);
        const CubeLayout fineLayout{s.dim, s.n, 1};
        const CubeLayout coarseLayout{s.dim, s.n / 2, 1};
        HaloExchanger fineHalo(pr.grid, pr.part, comm, fineLayout, 1);
        HaloExchanger coarseHalo(pr.grid, pr.part, comm, coarseLayout, 1);
        Field fine("fine", fineLayout, pr.part.numMyCubes());
        Field coarse("coarse", coarseLayout, pr.part.numMyCubes());
        pr.forCells([&](int lc, int i, int j, int k) {
            const std::uint64_t g = pr.globalCell(lc, i, j, k);
            fine.view(lc)(i, j, k) = noise(g);
            if (i < s.n / 2 && j < s.n / 2 && (s.dim == 2 || k < s.n / 2)) { // the coarse interior
                coarse.view(lc)(i, j, k) = noise(g + 7919);
            }
        });
        for (auto [field, halo] : {std::pair<Field*, HaloExchanger*>{&fine, &fineHalo},
                                   std::pair<Field*, HaloExchanger*>{&coarse, &coarseHalo}}) {
            halo->exchange(*field);
            pr.fill.fillScalar(*field, ScalarBoundary::Pressure, 1);
        }
        prolongAdd(coarse, fine);
        pr.fill.fillScalar(fine, ScalarBoundary::Pressure, 1);
        Field exchanged = fine;
        fineHalo.exchange(exchanged);
        pr.fill.fillScalar(exchanged, ScalarBoundary::Pressure, 1);
        CHECK(comm.allTrue(exchanged.data() == fine.data()));
    }
}

TEST_CASE("Poisson: coarse face coefficients are the mean of the fine faces they cover",
          "[poisson][mpi]") {
    const Comm comm;
    for (int dim : {2, 3}) {
        LevelSetup fineSet(dim, Int3{2, 3, 2}, 4, kMixed, comm);
        fineSet.roughDensity();
        PoissonLevel fine(fineSet.grid, fineSet.part, comm, fineSet.fill, 4, 1, 0.1);
        PoissonLevel coarse(fineSet.grid, fineSet.part, comm, fineSet.fill, 2, 1, 0.2);
        fine.setRawFromDensity(fineSet.rho);
        coarse.setRawFromFiner(fine);
        long long bad = 0;
        for (int lc = 0; lc < fineSet.part.numMyCubes(); ++lc) {
            const ConstFieldView rho = fineSet.rho.cview(lc);
            for (int a = 0; a < dim; ++a) {
                const ConstFieldView cc = coarse.coupling().view(lc, a);
                int hi[3] = {2, 2, dim == 3 ? 2 : 1};
                hi[a] += 1;
                for (int K = 0; K < hi[2]; ++K) {
                    for (int J = 0; J < hi[1]; ++J) {
                        for (int I = 0; I < hi[0]; ++I) {
                            // The fine faces of the coarse face, from rho directly.
                            double sum = 0.0;
                            int count = 0;
                            for (int t = 0; t < (dim == 3 ? 4 : 2); ++t) {
                                int f[3] = {2 * I, 2 * J, dim == 3 ? 2 * K : 0};
                                int bit = 0;
                                for (int b = 0; b < dim; ++b) {
                                    if (b != a) {
                                        f[b] += (t >> bit++) & 1;
                                    }
                                }
                                int g[3] = {f[0], f[1], f[2]};
                                g[a] -= 1;
                                sum += 2.0 / (rho(f[0], f[1], f[2]) + rho(g[0], g[1], g[2]));
                                ++count;
                            }
                            bad +=
                                std::abs(cc(I, J, K) - sum / count) > 1e-14 * (sum / count) ? 1 : 0;
                        }
                    }
                }
            }
        }
        CHECK(comm.sum(bad) == 0);
    }
}

TEST_CASE("Poisson: the coarsest-level direct solve inverts the operator exactly (1, 2, 4 cells "
          "per cube)",
          "[poisson][mpi]") {
    const Comm comm;
    struct Case {
        int dim;
        Int3 cubes;
        std::array<FaceType, kNumFaces> faces;
    };
    // Single periodic cubes (their own neighbours) and pairs (two faces to the same neighbour)
    // included.
    const std::vector<Case> cases = {
        {2, {5, 4, 1}, kAllWalls}, {2, {1, 6, 1}, kMixed}, {2, {2, 3, 1}, kMixed},
        {3, {3, 2, 4}, kAllWalls}, {3, {2, 3, 2}, kMixed}, {3, {1, 2, 3}, kPeriodicOutflow},
    };
    for (const int n : {1, 2, 4}) {
        for (const Case& c : cases) {
            LevelSetup set(c.dim, c.cubes, n, c.faces, comm);
            set.roughDensity();
            const bool singular = !hasOutflow(c.faces, c.dim);
            PoissonLevel level(set.grid, set.part, comm, set.fill, n, 1, 0.1);
            level.setRawFromDensity(set.rho);
            level.finalise();
            PoissonCoarseSolver coarse(set.grid, set.part, comm, set.fill, ScalarBoundary::Pressure,
                                       singular);
            coarse.factorise(level);
            Field b("b", set.layout, set.part.numMyCubes());
            Field x("x", set.layout, set.part.numMyCubes());
            Field r("r", set.layout, set.part.numMyCubes());
            set.noisy(b, 17);
            if (singular) {
                removeMean(level, b);
            }
            coarse.solve(b, x);
            // The coarse solver writes x's ghosts itself: they must be what the
            // halo exchange and boundary fill give.
            Field y = x;
            level.exchange(y);
            CHECK(comm.allTrue(y.data() == x.data()));
            level.residual(x, b, r);
            const double rel = std::sqrt(level.globalSum(level.squares(r, 0.0)) /
                                         level.globalSum(level.squares(b, 0.0)));
            INFO(c.dim << "D, " << n << " cells per cube, lattice " << c.cubes[0] << "x"
                       << c.cubes[1] << "x" << c.cubes[2] << ": relative residual " << rel);
            CHECK(rel < 1e-12);
            if (singular) {
                CHECK(std::abs(level.globalSum(level.sums(x))) < 1e-12 * set.grid.numCells());
            }
        }
    }
}
