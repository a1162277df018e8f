// Multigrid efficiency: iteration counts to 1e-8 that stay bounded under
// refinement (multigrid), robustness of mgcg for a density ratio of 1000, and
// the larger sweeps with their tables (not run by default).
//
// Every expected value is independent of the rank count, and every REQUIRE
// tests a value that is identical on all ranks (global reductions), so a
// failure never leaves some ranks waiting in a collective.
#include "core/poisson/PoissonMultigrid.hpp"
#include "tests/support/PoissonProblems.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

using namespace cubefsi;
using namespace cubefsi::test;

namespace {

enum class DensityKind { Constant, Blob };

// Iterations to 1e-8 from p = 0 for the noisy rhs (walls everywhere).
// smootherOmega > 0: a multigrid solver with that smoother factor instead.
int iterationsTo1e8(int dim, int cells, int n, PoissonSolverKind kind, DensityKind density,
                    Real smootherOmega = 0.0) {
    const Comm comm;
    const ProblemSpec s = spec(dim, cells, n);
    Problem pr(s, comm);
    if (density == DensityKind::Constant) {
        pr.setDensity([](const Vec3&) { return 1.0; });
    } else {
        pr.setDensity(blobDensity(s, kRatio, 2.0));
    }
    setNoisyRhs(pr);
    if (smootherOmega <= 0.0) {
        return solveOn(pr, kind, 1e-8, kind == PoissonSolverKind::RbSor ? 100000 : 50)
            .stats.iterations;
    }
    PoissonConfig c = config(kind, 1e-8, 50);
    c.multigridOmega = smootherOmega;
    PoissonMultigrid solver(c, pr.grid, pr.part, comm, pr.halo, pr.fill);
    solver.setDensity(pr.rho);
    pr.p.fill(0.0);
    return solver.solve(pr.p, pr.rhs).iterations;
}

// max - min of the counts
int spread(const std::vector<int>& v) {
    return *std::max_element(v.begin(), v.end()) - *std::min_element(v.begin(), v.end());
}

std::string list(const std::vector<int>& v) {
    std::string s;
    for (int x : v) {
        s += (s.empty() ? "" : " ") + std::to_string(x);
    }
    return s;
}

} // namespace

// ===========================================================================
// Multigrid efficiency

TEST_CASE("Poisson: multigrid V-cycles to 1e-8 stay bounded under refinement in 2D",
          "[poisson][multigrid][mpi]") {
    for (DensityKind d : {DensityKind::Constant, DensityKind::Blob}) {
        std::vector<int> counts;
        for (int cells : {64, 128, 256, 512}) {
            counts.push_back(iterationsTo1e8(2, cells, 16, PoissonSolverKind::Multigrid, d));
        }
        INFO((d == DensityKind::Constant ? "constant rho" : "rho ratio 1000")
             << ": " << list(counts));
        CHECK(spread(counts) <= 3);
        CHECK(*std::max_element(counts.begin(), counts.end()) <=
              10); // benchmark B4's target (docs/benchmarks.md)
    }
}

TEST_CASE("Poisson: multigrid V-cycles to 1e-8 stay bounded under refinement in 3D",
          "[poisson][multigrid][mpi]") {
    for (DensityKind d : {DensityKind::Constant, DensityKind::Blob}) {
        std::vector<int> counts;
        for (int cells : {32, 64}) {
            counts.push_back(iterationsTo1e8(3, cells, 16, PoissonSolverKind::Multigrid, d));
        }
        INFO((d == DensityKind::Constant ? "constant rho" : "rho ratio 1000")
             << ": " << list(counts));
        CHECK(spread(counts) <= 3);
        CHECK(*std::max_element(counts.begin(), counts.end()) <=
              10); // benchmark B4's target (docs/benchmarks.md)
    }
}

TEST_CASE("Poisson: mgcg is robust for density ratio 1000", "[poisson][multigrid][mpi]") {
    std::vector<int> counts;
    for (int cells : {64, 128, 256}) {
        counts.push_back(iterationsTo1e8(2, cells, 16, PoissonSolverKind::MgCg, DensityKind::Blob));
    }
    counts.push_back(iterationsTo1e8(3, 32, 16, PoissonSolverKind::MgCg, DensityKind::Blob));
    INFO("mgcg, rho ratio 1000: " << list(counts));
    CHECK(*std::max_element(counts.begin(), counts.end()) <= 8);
}

// ===========================================================================
// Larger sweeps, not run by default: `test_poisson_iterations "[.large]"` prints the
// tables (iteration counts, observed orders).

TEST_CASE("Poisson: large sweeps and report", "[.large][poisson]") {
    const Comm comm;
    const bool root = comm.isRoot();
    if (root) {
        std::printf("Iterations to 1e-8 from p = 0 (walls, noisy rhs; ratio 1000 = tanh ball, "
                    "2-cell interface)\n");
    }
    auto row = [&](const char* label, int dim, const std::vector<int>& sizes,
                   PoissonSolverKind kind, DensityKind d, Real omega = 0.0) {
        std::vector<int> counts;
        for (int c : sizes) {
            counts.push_back(iterationsTo1e8(dim, c, 16, kind, d, omega));
        }
        if (root) {
            std::printf("  %-10s %dD %-10s", kindName(kind).c_str(), dim, label);
            if (omega > 0.0) {
                std::printf(" smoother omega %.2f", omega);
            }
            std::printf(" sizes");
            for (int c : sizes) {
                std::printf(" %d", c);
            }
            std::printf(": %s\n", list(counts).c_str());
        }
        return counts;
    };
    for (PoissonSolverKind kind : {PoissonSolverKind::Multigrid, PoissonSolverKind::MgCg}) {
        for (DensityKind d : {DensityKind::Constant, DensityKind::Blob}) {
            const char* label = d == DensityKind::Constant ? "constant" : "ratio 1000";
            row(label, 2, {64, 128, 256, 512}, kind, d);
            const auto c3 = row(label, 3, {32, 64, 128}, kind, d);
            CHECK(spread(c3) <= 3);
            CHECK(*std::max_element(c3.begin(), c3.end()) <= 15);
        }
    }
    // The smoother's over-relaxation (Yavneh): measured, not better here.
    for (Real omega : {1.0, 1.15, 1.3}) {
        for (DensityKind d : {DensityKind::Constant, DensityKind::Blob}) {
            const char* label = d == DensityKind::Constant ? "constant" : "ratio 1000";
            row(label, 2, {256}, PoissonSolverKind::Multigrid, d, omega);
            row(label, 3, {64}, PoissonSolverKind::Multigrid, d, omega);
        }
    }
    for (DensityKind d : {DensityKind::Constant, DensityKind::Blob}) {
        const char* label = d == DensityKind::Constant ? "constant" : "ratio 1000";
        row(label, 2, {64, 128, 256}, PoissonSolverKind::RbSor, d);
        row(label, 3, {32, 64}, PoissonSolverKind::RbSor, d);
    }
    // Wall time per solve (rho ratio 1000, to 1e-8).
    for (int dim : {2, 3}) {
        const ProblemSpec s = spec(dim, dim == 2 ? 512 : 128, 16);
        Problem pr(s, comm);
        pr.setDensity(blobDensity(s, kRatio, 2.0));
        setNoisyRhs(pr);
        for (PoissonSolverKind kind : {PoissonSolverKind::Multigrid, PoissonSolverKind::MgCg}) {
            auto solver =
                makePoissonSolver(config(kind, 1e-8, 50), pr.grid, pr.part, comm, pr.halo, pr.fill);
            const double t0 = MPI_Wtime();
            solver->setDensity(pr.rho);
            const double t1 = MPI_Wtime();
            pr.p.fill(0.0);
            const PoissonStats st = solver->solve(pr.p, pr.rhs);
            const double t2 = MPI_Wtime();
            if (root) {
                std::printf("  %-10s %dD %d^%d on %d ranks: setDensity %.3f s, solve %.3f s (%d "
                            "iterations, %.4f s each)\n",
                            kindName(kind).c_str(), dim, s.cells, dim, comm.size(), t1 - t0,
                            t2 - t1, st.iterations, (t2 - t1) / st.iterations);
            }
        }
    }
    if (root) {
        std::printf("Observed orders (mgcg, smooth rho with ratio 1000)\n");
    }
    for (AxisKind x : {AxisKind::Walls, AxisKind::Periodic, AxisKind::Outflow}) {
        requireSecondOrder(spec(2, 32, 16, x), {32, 64, 128, 256, 512}, PoissonSolverKind::MgCg,
                           true);
        requireSecondOrder(spec(3, 32, 16, x), {32, 64, 128}, PoissonSolverKind::MgCg, true);
    }
}
