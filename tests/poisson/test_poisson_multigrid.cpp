// The Poisson multigrid hierarchy: its coarse levels replicated on a copy
// with the largest cubes (the default layout, and the V-cycle the distributed
// levels would run), and the symmetry of the mgcg preconditioner.
//
// Every expected value is independent of the rank count, and every REQUIRE
// tests a value that is identical on all ranks (global reductions), so a
// failure never leaves some ranks waiting in a collective.
#include "core/poisson/Multigrid.hpp"
#include "core/poisson/PoissonLevel.hpp"
#include "core/poisson/ReplicatedCoarseSolver.hpp"
#include "tests/support/PoissonLevels.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace cubefsi;
using namespace cubefsi::test;

namespace {

double maxAbsDiff(const LevelSetup& set, const Field& a, const Field& b, double& size) {
    double diff = 0.0;
    size = 0.0;
    for (int lc = 0; lc < set.part.numMyCubes(); ++lc) {
        for (int k = 0; k < set.layout.nz(); ++k) {
            for (int j = 0; j < set.layout.n; ++j) {
                for (int i = 0; i < set.layout.n; ++i) {
                    diff = std::max(diff, std::abs(a.view(lc)(i, j, k) - b.view(lc)(i, j, k)));
                    size = std::max(size, std::abs(a.view(lc)(i, j, k)));
                }
            }
        }
    }
    size = set.comm.max(size);
    return set.comm.max(diff);
}

} // namespace

TEST_CASE("Poisson: multigrid replicates its coarse levels on a copy with the largest cubes",
          "[poisson][multigrid][mpi]") {
    const Comm comm;
    struct Case {
        int dim;
        Int3 cubes;
        int n;
        int distributed; // levels solved distributed, the gathered one included
        int copyN;       // cells per cube side of the copy
        int levels;      // of the whole hierarchy
        int cycles;      // copy V-cycles per coarse solve
    };
    // Defaults: replicate below min(4096, finest / 64) cells; the copy
    // coarsens to 256 cells; 2 copy cycles unless the copy is solved
    // directly or is larger than 4096 cells.
    const std::vector<Case> cases = {
        {2, {2, 2, 1}, 64, 4, 16, 4, 1},   // 64, 32, 16, 8 (256 cells) | copy 16^2, direct
        {2, {4, 4, 1}, 64, 4, 32, 5, 2},   // 64, 32, 16, 8 (1024) | copy 32^2 (one cube) -> 16^2
        {2, {8, 8, 1}, 16, 4, 16, 4, 1},   // 16, 8, 4, 2 (256) | copy 16^2, direct
        {2, {20, 20, 1}, 4, 3, 4, 4, 2},   // 4, 2, the lattice (400) | 5 x 5 cubes of 4 -> 2
        {3, {2, 2, 2}, 16, 3, 8, 4, 2},    // 16, 8, 4 (512) | copy 8^3 -> 4^3
        {2, {100, 100, 1}, 2, 2, 4, 4, 1}, // 2, the lattice (10^4) | 25^2 cubes of 4 -> 2 -> 1
    };
    for (const Case& c : cases) {
        LevelSetup set(c.dim, c.cubes, c.n, kAllWalls, comm);
        set.roughDensity();
        PoissonLevel fine(set.grid, set.part, comm, set.fill, c.n, 1, 0.1);
        Multigrid mg(fine, comm, set.fill, true, MultigridOptions{});
        INFO(c.dim << "D, " << c.cubes[0] << " x " << c.cubes[1] << " cubes of " << c.n);
        CHECK(mg.numDistributedLevels() == c.distributed);
        CHECK(mg.numLevels() == c.levels);
        REQUIRE(mg.replicated() != nullptr);
        CHECK(mg.replicated()->copyGrid().cellsPerCube() == c.copyN);
        CHECK(mg.replicated()->coarseCycles() == c.cycles);
        // Iterated to convergence it solves the same problem as the hierarchy
        // distributed down to a direct solve.
        MultigridOptions distributed;
        distributed.coarsest = MultigridOptions::Coarsest::Direct;
        Multigrid reference(fine, comm, set.fill, true, distributed);
        Field b("b", set.layout, set.part.numMyCubes());
        set.noisy(b, 5);
        removeMean(fine, b);
        Field x1("x1", set.layout, set.part.numMyCubes());
        Field x2("x2", set.layout, set.part.numMyCubes());
        mg.setDensity(set.rho);
        // The rough density (1 to 1000 from cell to cell) converges slowly: many cycles.
        for (int it = 0; it < 200; ++it) {
            mg.vcycle(x1, b);
        }
        reference.setDensity(set.rho);
        for (int it = 0; it < 200; ++it) {
            reference.vcycle(x2, b);
        }
        removeMean(fine, x1);
        removeMean(fine, x2);
        double size = 0.0;
        const double diff = maxAbsDiff(set, x1, x2, size);
        CHECK(diff <= 1e-9 * size);
    }
}

TEST_CASE("Poisson: the replicated copy runs the V-cycle the distributed levels would run",
          "[poisson][multigrid][mpi]") {
    // One V-cycle with one copy cycle against the same hierarchy distributed
    // (its cubes smaller, its direct solve at the same size): equal to
    // round-off, so the copy's operator, boundary folding, colouring and
    // transfers are those of the distributed levels (any mismatch of a face
    // coefficient, a boundary type or the parity shows at O(1)).
    const Comm comm;
    struct Case {
        int dim;
        Int3 cubes;
        int n;
        std::array<FaceType, kNumFaces> faces;
    };
    const std::vector<Case> cases = {
        {2, {8, 8, 1}, 16, kAllWalls},        // copy: one cube 32^2 -> 16^2, direct
        {2, {4, 6, 1}, 16, kMixed},           // copy: 2 x 3 cubes of 8 -> 4, direct
        {2, {4, 4, 1}, 16, kPeriodicOutflow}, // singular; the copy, one cube, is its own neighbour
        {3, {2, 2, 2}, 16, kPeriodicOutflow}, // copy: one cube 8^3 -> 4^3, direct
        {3, {3, 2, 2}, 8, kMixed},            // copy solved directly (96 cells)
    };
    for (const Case& c : cases) {
        for (auto restriction :
             {MultigridOptions::Restriction::Average, MultigridOptions::Restriction::Transposed}) {
            LevelSetup set(c.dim, c.cubes, c.n, c.faces, comm);
            set.roughDensity();
            const bool singular = !hasOutflow(c.faces, c.dim);
            PoissonLevel fine(set.grid, set.part, comm, set.fill, c.n, 1, 0.1);
            MultigridOptions replicated;
            replicated.coarseCycles = 1;
            replicated.replicateBelowFraction = 16; // copies with levels of their own
            replicated.restriction = restriction;
            MultigridOptions distributed = replicated;
            distributed.coarsest = MultigridOptions::Coarsest::Direct;
            Multigrid mg(fine, comm, set.fill, singular, replicated);
            Multigrid reference(fine, comm, set.fill, singular, distributed);
            INFO(c.dim << "D, " << c.cubes[0] << " x " << c.cubes[1] << " x " << c.cubes[2]
                       << " cubes of " << c.n << ", transposed restriction "
                       << (restriction == MultigridOptions::Restriction::Transposed));
            REQUIRE(mg.numLevels() == reference.numLevels());
            Field b("b", set.layout, set.part.numMyCubes());
            set.noisy(b, 9);
            if (singular) {
                removeMean(fine, b);
            }
            Field x1("x1", set.layout, set.part.numMyCubes());
            Field x2("x2", set.layout, set.part.numMyCubes());
            mg.setDensity(set.rho);
            mg.vcycle(x1, b);
            reference.setDensity(set.rho);
            reference.vcycle(x2, b);
            double size = 0.0;
            const double diff = maxAbsDiff(set, x1, x2, size);
            CHECK(diff <= 1e-11 * size);
            CHECK(size > 0.0);
        }
    }
}

TEST_CASE("Poisson: the mgcg V-cycle is a symmetric negative definite operator",
          "[poisson][multigrid][mpi]") {
    const Comm comm;
    for (int dim : {2, 3}) {
        for (const auto& faces : {kAllWalls, kMixed}) {
            const int n = 8;
            LevelSetup set(dim, Int3{3, 2, 2}, n, faces, comm);
            set.roughDensity();
            const bool singular = !hasOutflow(faces, dim);
            PoissonLevel fine(set.grid, set.part, comm, set.fill, n, 1, 0.1);
            MultigridOptions options;
            options.restriction = MultigridOptions::Restriction::Transposed;
            Multigrid mg(fine, comm, set.fill, singular, options);
            mg.setDensity(set.rho);
            Field r1("r1", set.layout, set.part.numMyCubes());
            Field r2("r2", set.layout, set.part.numMyCubes());
            Field z1("z1", set.layout, set.part.numMyCubes());
            Field z2("z2", set.layout, set.part.numMyCubes());
            set.noisy(r1, 1);
            set.noisy(r2, 2);
            if (singular) {
                removeMean(fine, r1);
                removeMean(fine, r2);
            }
            mg.vcycle(z1, r1);
            mg.vcycle(z2, r2);
            const double a = fine.globalSum(fine.dots(z1, r2));
            const double b = fine.globalSum(fine.dots(r1, z2));
            const double self = fine.globalSum(fine.dots(z1, r1));
            INFO(dim << "D, singular " << singular << ": <V r1, r2> = " << a
                     << ", <r1, V r2> = " << b);
            CHECK(std::abs(a - b) <=
                  1e-11 * std::sqrt(std::abs(self * fine.globalSum(fine.dots(z2, r2)))));
            CHECK(self < 0.0);
        }
    }
}
