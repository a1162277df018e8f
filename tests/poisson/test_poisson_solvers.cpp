// The three Poisson solvers (rbsor, multigrid, mgcg) through the factory:
// agreement, bit-identical results for any rank count and partition, failure
// reporting, and the contract of a solve (zero rhs, converged guesses, ghosts
// on return, the constant rhs of a singular problem).
//
// Every expected value is independent of the rank count, and every REQUIRE
// tests a value that is identical on all ranks (global reductions), so a
// failure never leaves some ranks waiting in a collective.
#include "core/base/Comm.hpp"
#include "core/base/Error.hpp"
#include "tests/support/PoissonProblems.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

using namespace cubefsi;
using namespace cubefsi::test;

// ===========================================================================
// Agreement, partition independence

namespace {

void requireAgreement(const ProblemSpec& s, Real ratio) {
    const Comm comm;
    Problem pr(s, comm);
    pr.setDensity(blobDensity(s, ratio, 2.0));
    setNoisyRhs(pr);
    const Run sor = solveOn(pr, PoissonSolverKind::RbSor, 1e-10, 100000);
    const Run mg = solveOn(pr, PoissonSolverKind::Multigrid, 1e-10, 100);
    const Run cg = solveOn(pr, PoissonSolverKind::MgCg, 1e-10, 100);
    double dSorMg = 0.0;
    double dCgMg = 0.0;
    for (std::size_t c = 0; c < mg.solution.size(); ++c) {
        dSorMg = std::max(dSorMg, std::abs(sor.solution[c] - mg.solution[c]));
        dCgMg = std::max(dCgMg, std::abs(cg.solution[c] - mg.solution[c]));
    }
    INFO("iterations rbsor " << sor.stats.iterations << ", multigrid " << mg.stats.iterations
                             << ", mgcg " << cg.stats.iterations << "; max differences " << dSorMg
                             << ", " << dCgMg << " of max |p| " << mg.maxAbs);
    REQUIRE(mg.maxAbs > 0.0);
    CHECK(dSorMg <= 1e-6 * mg.maxAbs);
    CHECK(dCgMg <= 1e-6 * mg.maxAbs);
}

} // namespace

TEST_CASE("Poisson: rbsor, multigrid and mgcg give the same solution", "[poisson][mpi]") {
    SECTION("2D, walls (singular), density ratio 1000") {
        requireAgreement(spec(2, 32, 8), kRatio);
    }
    SECTION("3D, outflow and a periodic axis, density ratio 10") {
        requireAgreement(spec(3, 16, 8, AxisKind::Outflow, AxisKind::Periodic, AxisKind::Walls),
                         10.0);
    }
}

TEST_CASE("Poisson: results are bitwise independent of rank count and partition",
          "[poisson][mpi]") {
    const Comm world;
    const Comm self(MPI_COMM_SELF);
    const std::vector<ProblemSpec> problems = {
        spec(2, 64, 8, AxisKind::Periodic, AxisKind::Walls),
        spec(3, 32, 8, AxisKind::Walls, AxisKind::Outflow, AxisKind::Periodic),
    };
    for (const ProblemSpec& s : problems) {
        const int numCubes = makeGrid(s).numCubes();
        std::vector<int> roundRobin(static_cast<std::size_t>(numCubes));
        for (int c = 0; c < numCubes; ++c) {
            roundRobin[static_cast<std::size_t>(c)] = (c * 7 + 3) % world.size();
        }
        for (PoissonSolverKind kind :
             {PoissonSolverKind::RbSor, PoissonSolverKind::Multigrid, PoissonSolverKind::MgCg}) {
            const double tol = kind == PoissonSolverKind::RbSor ? 1e-6 : 1e-10;
            auto run = [&](const Comm& comm, const std::vector<int>* owners) {
                Problem pr(s, comm, owners);
                pr.setDensity(blobDensity(s, kRatio, 2.0));
                setNoisyRhs(pr);
                return solveOn(pr, kind, tol, 20000);
            };
            // The reference: every rank solves the whole problem alone (all
            // ranks build the same objects, so halo tags stay in step).
            const Run serial = run(self, nullptr);
            const Run metis = run(world, nullptr);
            const Run scattered = run(world, &roundRobin);
            INFO(s.dim << "D " << kindName(kind) << ": iterations serial "
                       << serial.stats.iterations << ", metis " << metis.stats.iterations
                       << ", round robin " << scattered.stats.iterations);
            CHECK(metis.stats.iterations == serial.stats.iterations);
            CHECK(scattered.stats.iterations == serial.stats.iterations);
            CHECK(metis.stats.relativeResidual == serial.stats.relativeResidual);
            CHECK(scattered.stats.relativeResidual == serial.stats.relativeResidual);
            // Every rank compares its own serial run: reduce the verdict.
            const bool same =
                metis.solution == serial.solution && scattered.solution == serial.solution;
            CHECK(world.allTrue(same));
        }
    }
}

// ===========================================================================
// Contract: errors, zero rhs, ghosts

TEST_CASE("Poisson: non-convergence and NaN throw NumericalError", "[poisson][mpi]") {
    const Comm comm;
    const ProblemSpec s = spec(2, 32, 8);
    Problem pr(s, comm);
    pr.setDensity(blobDensity(s, kRatio, 2.0));
    setNoisyRhs(pr);
    for (PoissonSolverKind kind :
         {PoissonSolverKind::RbSor, PoissonSolverKind::Multigrid, PoissonSolverKind::MgCg}) {
        auto solver =
            makePoissonSolver(config(kind, 1e-10, 1), pr.grid, pr.part, comm, pr.halo, pr.fill);
        solver->setDensity(pr.rho);
        pr.p.fill(0.0);
        REQUIRE_THROWS_AS(solver->solve(pr.p, pr.rhs), NumericalError);
        pr.p.fill(0.0);
        REQUIRE_THROWS_WITH(solver->solve(pr.p, pr.rhs),
                            Catch::Contains(kindName(kind)) && Catch::Contains("1 iterations"));
    }
    // A NaN anywhere in rhs (here in one cell of cube 0) poisons the global norm on every rank.
    if (pr.part.isMine(0)) {
        pr.rhs.view(pr.part.localIndex(0))(1, 2) = std::numeric_limits<double>::quiet_NaN();
    }
    auto solver = makePoissonSolver(config(PoissonSolverKind::MgCg, 1e-10, 50), pr.grid, pr.part,
                                    comm, pr.halo, pr.fill);
    solver->setDensity(pr.rho);
    REQUIRE_THROWS_AS(solver->solve(pr.p, pr.rhs), NumericalError);
}

TEST_CASE("Poisson: zero rhs, converged guesses and valid ghosts on return", "[poisson][mpi]") {
    const Comm comm;
    const ProblemSpec s = spec(2, 32, 8, AxisKind::Outflow);
    Problem pr(s, comm);
    pr.setDensity(blobDensity(s, kRatio, 2.0));
    for (PoissonSolverKind kind :
         {PoissonSolverKind::RbSor, PoissonSolverKind::Multigrid, PoissonSolverKind::MgCg}) {
        auto solver =
            makePoissonSolver(config(kind, 1e-8, 5000), pr.grid, pr.part, comm, pr.halo, pr.fill);
        solver->setDensity(pr.rho);
        // Zero rhs: p = 0 at once, whatever the guess.
        pr.rhs.fill(0.0);
        pr.p.fill(3.0);
        PoissonStats st = solver->solve(pr.p, pr.rhs);
        CHECK(st.iterations == 0);
        CHECK(st.converged);
        CHECK(pr.gather(pr.p) == std::vector<double>(pr.gather(pr.p).size(), 0.0));
        // A solution is returned with both ghost layers exchanged and filled,
        // and solving again from it takes no iteration.
        setNoisyRhs(pr);
        pr.p.fill(0.0);
        st = solver->solve(pr.p, pr.rhs);
        CHECK(st.converged);
        CHECK(st.relativeResidual <= 1e-8);
        CHECK(solver->relativeResidual(pr.p, pr.rhs) == Approx(st.relativeResidual).epsilon(1e-6));
        Field copy = pr.p;
        pr.halo.exchange(copy);
        pr.fill.fillScalar(copy, ScalarBoundary::Pressure);
        CHECK(comm.allTrue(copy.data() == pr.p.data()));
        CHECK(solver->solve(pr.p, pr.rhs).iterations == 0);
        // residual() is rhs - A p with the rhs as given.
        Field r("r", pr.layout, pr.part.numMyCubes());
        solver->residual(pr.p, pr.rhs, r);
        std::vector<double> sq(static_cast<std::size_t>(pr.part.numMyCubes()), 0.0);
        std::vector<double> bb(sq.size(), 0.0);
        pr.forCells([&](int lc, int i, int j, int k) {
            sq[static_cast<std::size_t>(lc)] += r.view(lc)(i, j, k) * r.view(lc)(i, j, k);
            bb[static_cast<std::size_t>(lc)] += pr.rhs.view(lc)(i, j, k) * pr.rhs.view(lc)(i, j, k);
        });
        CHECK(std::sqrt(pr.sumReproducible(sq) / pr.sumReproducible(bb)) ==
              Approx(st.relativeResidual).epsilon(1e-6));
    }
}

TEST_CASE("Poisson: a constant rhs of a singular problem is the zero rhs", "[poisson][mpi]") {
    const Comm comm;
    const ProblemSpec s = spec(2, 32, 8, AxisKind::Periodic);
    Problem pr(s, comm);
    pr.setDensity([](const Vec3&) { return 1.0; });
    pr.rhs.fill(0.7);
    auto solver = makePoissonSolver(config(PoissonSolverKind::Multigrid, 1e-8, 20), pr.grid,
                                    pr.part, comm, pr.halo, pr.fill);
    solver->setDensity(pr.rho);
    pr.p.fill(1.0);
    REQUIRE(solver->singular());
    const PoissonStats st = solver->solve(pr.p, pr.rhs);
    CHECK(st.iterations == 0);
    CHECK(st.converged);
}
