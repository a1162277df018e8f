// Pressure Poisson solvers (rbsor, multigrid, mgcg) and their building blocks:
// second-order accuracy against manufactured solutions with a density ratio
// of 1000 (Neumann walls, a periodic axis, an outflow face), bounded multigrid
// iteration counts under refinement, agreement of the three solvers,
// bit-identical results for any rank count and partition, failure reporting,
// and unit checks of the coarse coefficients, the coarsest-level solve and the
// symmetry of the mgcg preconditioner.
//
// Every expected value is independent of the rank count, and every REQUIRE
// tests a value that is identical on all ranks (global reductions), so a
// failure never leaves some ranks waiting in a collective.
#include "core/poisson/Multigrid.hpp"
#include "core/poisson/PoissonCoarseSolver.hpp"
#include "core/poisson/PoissonLevel.hpp"
#include "core/poisson/PoissonMultigrid.hpp"
#include "core/poisson/PoissonFactory.hpp"
#include "core/poisson/PoissonTransfer.hpp"
#include "core/poisson/ReplicatedCoarseSolver.hpp"
#include "core/base/Comm.hpp"
#include "core/base/Error.hpp"
#include "cube/BoundaryFill.hpp"
#include "cube/HaloExchanger.hpp"
#include "cube/Partition.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

using namespace cubefsi;

namespace {

constexpr Real kPi = std::numbers::pi;
constexpr Real kRatio = 1000.0;

// ---------------------------------------------------------------------------
// Problem set-up on the unit square / cube.

// Boundary of each axis: walls on both sides, periodic, or a wall at lo and
// an outflow face (p = 0) at hi.
enum class AxisKind { Walls, Periodic, Outflow };

struct ProblemSpec {
    int dim = 2;
    int cells = 64; // per side of [0, 1]^d
    int n = 16;     // cells per cube side
    std::array<AxisKind, 3> axes{AxisKind::Walls, AxisKind::Walls, AxisKind::Walls};
};

ProblemSpec spec(int dim, int cells, int n, AxisKind x = AxisKind::Walls,
                 AxisKind y = AxisKind::Walls, AxisKind z = AxisKind::Walls) {
    return ProblemSpec{dim, cells, n, {x, y, z}};
}

CubeGrid makeGrid(const ProblemSpec& s) {
    const int c = s.cells / s.n;
    std::array<bool, 3> periodic{};
    for (std::size_t a = 0; a < 3; ++a) {
        periodic[a] = s.axes[a] == AxisKind::Periodic;
    }
    return CubeGrid(s.dim, Int3{c, c, s.dim == 3 ? c : 1}, s.n, Vec3::Zero(), 1.0 / s.cells,
                    periodic);
}

std::array<FaceBoundary, kNumFaces> makeFaces(const ProblemSpec& s) {
    std::array<FaceBoundary, kNumFaces> faces{};
    for (std::size_t a = 0; a < 3; ++a) {
        const AxisKind k = s.axes[a];
        faces[2 * a].type = k == AxisKind::Periodic ? FaceType::Periodic : FaceType::Wall;
        faces[2 * a + 1].type = k == AxisKind::Periodic  ? FaceType::Periodic
                                : k == AxisKind::Outflow ? FaceType::Outflow
                                                         : FaceType::Wall;
    }
    return faces;
}

using Function = std::function<Real(const Vec3&)>;

// Everything one solve needs, on one communicator and one partition
// (METIS by default, or explicit owners).
struct Problem {
    Problem(const ProblemSpec& s, const Comm& c, const std::vector<int>* owners = nullptr)
        : spec(s), comm(c), grid(makeGrid(s)),
          part(owners ? Partition(grid, *owners, comm.size(), comm.rank())
                      : Partition::build(grid, comm)),
          layout{s.dim, s.n, 2}, halo(grid, part, comm, layout, 2), fill(grid, part, makeFaces(s)),
          rho("rho", layout, part.numMyCubes()), p("p", layout, part.numMyCubes()),
          rhs("rhs", layout, part.numMyCubes()) {}

    int cube(int lc) const { return part.myCubes()[static_cast<std::size_t>(lc)]; }
    Vec3 centre(int lc, int i, int j, int k) const {
        return grid.cubeLo(cube(lc)) +
               grid.dx() * Vec3(i + 0.5, j + 0.5, spec.dim == 3 ? k + 0.5 : 0.0);
    }
    std::uint64_t globalCell(int lc, int i, int j, int k) const {
        const Int3 o = grid.cellOrigin(cube(lc));
        const Int3 t = grid.globalCells();
        return static_cast<std::uint64_t>(o[0] + i) +
               static_cast<std::uint64_t>(t[0]) * (static_cast<std::uint64_t>(o[1] + j) +
                                                   static_cast<std::uint64_t>(t[1]) * (o[2] + k));
    }
    template <class Fn> void forCells(Fn&& fn) const {
        for (int lc = 0; lc < part.numMyCubes(); ++lc) {
            for (int k = 0; k < layout.nz(); ++k) {
                for (int j = 0; j < layout.n; ++j) {
                    for (int i = 0; i < layout.n; ++i) {
                        fn(lc, i, j, k);
                    }
                }
            }
        }
    }
    void set(Field& f, const Function& fn) const {
        forCells(
            [&](int lc, int i, int j, int k) { f.view(lc)(i, j, k) = fn(centre(lc, i, j, k)); });
    }
    // Density ghosts exchanged and filled with zero gradient, as the flow
    // solver does before setDensity().
    void setDensity(const Function& fn) {
        set(rho, fn);
        halo.exchange(rho);
        fill.fillScalar(rho, ScalarBoundary::ZeroGradient);
    }
    double sumReproducible(const std::vector<double>& perCube) const {
        return comm.sumReproducible(perCube);
    }
    // The interior of f in global cube order, on every rank (exact: every
    // entry has exactly one non-zero contribution).
    std::vector<double> gather(const Field& f) const {
        const auto per = static_cast<std::size_t>(grid.cellsPerCubeTotal());
        std::vector<double> local(per * static_cast<std::size_t>(grid.numCubes()), 0.0);
        forCells([&](int lc, int i, int j, int k) {
            const std::size_t idx = static_cast<std::size_t>(i + layout.n * (j + layout.n * k));
            local[static_cast<std::size_t>(cube(lc)) * per + idx] = f.view(lc)(i, j, k);
        });
        std::vector<double> global(local.size(), 0.0);
        MPI_Allreduce(local.data(), global.data(), static_cast<int>(local.size()), MPI_DOUBLE,
                      MPI_SUM, comm.raw());
        return global;
    }

    ProblemSpec spec;
    Comm comm;
    CubeGrid grid;
    Partition part;
    CubeLayout layout;
    HaloExchanger halo;
    BoundaryFill fill;
    Field rho;
    Field p;
    Field rhs;
};

PoissonConfig config(PoissonSolverKind kind, double tolerance, int maxIterations) {
    PoissonConfig c;
    c.solver = kind;
    c.tolerance = tolerance;
    c.maxIterations = maxIterations;
    return c;
}

std::string kindName(PoissonSolverKind k) {
    return k == PoissonSolverKind::RbSor       ? "rbsor"
           : k == PoissonSolverKind::Multigrid ? "multigrid"
                                               : "mgcg";
}

// ---------------------------------------------------------------------------
// Densities and right-hand sides.

Real cosProduct(const Vec3& x, int dim) {
    Real c = 1.0;
    for (int a = 0; a < dim; ++a) {
        c *= std::cos(2.0 * kPi * x[a]);
    }
    return c;
}

Vec3 cosProductGrad(const Vec3& x, int dim) {
    Vec3 g = Vec3::Zero();
    for (int a = 0; a < dim; ++a) {
        Real v = -2.0 * kPi * std::sin(2.0 * kPi * x[a]);
        for (int b = 0; b < dim; ++b) {
            if (b != a) {
                v *= std::cos(2.0 * kPi * x[b]);
            }
        }
        g[a] = v;
    }
    return g;
}

// rho = exp(lambda (1 - C) / 2), C = prod cos(2 pi x_a): smooth, from 1 to
// `ratio`, even about every face of the unit box (its zero-gradient ghosts are
// second-order exact there) and periodic.
Real smoothDensity(const Vec3& x, int dim, Real ratio) {
    return std::exp(std::log(ratio) * 0.5 * (1.0 - cosProduct(x, dim)));
}

// A heavy disc / ball of radius 1/4 in the middle with an interface of
// `deltaCells` cells: the sharp-interface case of FSI runs.
Function blobDensity(const ProblemSpec& s, Real ratio, Real deltaCells) {
    const Real delta = deltaCells / s.cells;
    const int dim = s.dim;
    return [=](const Vec3& x) {
        Vec3 c(0.5, 0.5, dim == 3 ? 0.5 : 0.0);
        const Real r = (x - c).norm();
        return 1.0 + (ratio - 1.0) * 0.5 * (1.0 - std::tanh((r - 0.25) / delta));
    };
}

// Manufactured p = prod_a cos(k_a x_a + phi_a): per axis cos(pi x) between
// walls (zero normal derivative), sin(2 pi x) along a periodic axis, and
// cos(pi x / 2) with an outflow face at x = 1 (zero slope at 0, p = 0 at 1).
struct Manufactured {
    Function p;
    std::function<Vec3(const Vec3&)> grad;
    Function lap;
};

Manufactured manufactured(const ProblemSpec& s) {
    const int dim = s.dim;
    std::array<Real, 3> k{};
    std::array<Real, 3> phi{};
    for (std::size_t a = 0; a < 3; ++a) {
        k[a] = s.axes[a] == AxisKind::Periodic  ? 2.0 * kPi
               : s.axes[a] == AxisKind::Outflow ? 0.5 * kPi
                                                : kPi;
        phi[a] = s.axes[a] == AxisKind::Periodic ? -0.5 * kPi : 0.0;
    }
    Real k2 = 0.0;
    for (int a = 0; a < dim; ++a) {
        k2 += k[static_cast<std::size_t>(a)] * k[static_cast<std::size_t>(a)];
    }
    auto factor = [=](const Vec3& x, int a) {
        return std::cos(k[static_cast<std::size_t>(a)] * x[a] + phi[static_cast<std::size_t>(a)]);
    };
    Manufactured m;
    m.p = [=](const Vec3& x) {
        Real v = 1.0;
        for (int a = 0; a < dim; ++a) {
            v *= factor(x, a);
        }
        return v;
    };
    m.grad = [=](const Vec3& x) {
        Vec3 g = Vec3::Zero();
        for (int a = 0; a < dim; ++a) {
            const auto ua = static_cast<std::size_t>(a);
            Real v = -k[ua] * std::sin(k[ua] * x[a] + phi[ua]);
            for (int b = 0; b < dim; ++b) {
                if (b != a) {
                    v *= factor(x, b);
                }
            }
            g[a] = v;
        }
        return g;
    };
    m.lap = [=](const Vec3& x) { return -k2 * m.p(x); };
    return m;
}

// Deterministic noise in [-1, 1] from a global cell index (splitmix64).
Real noise(std::uint64_t v) {
    v += 0x9e3779b97f4a7c15ULL;
    v = (v ^ (v >> 30)) * 0xbf58476d1ce4e5b9ULL;
    v = (v ^ (v >> 27)) * 0x94d049bb133111ebULL;
    v ^= v >> 31;
    return static_cast<Real>(v >> 11) * (2.0 / 9007199254740992.0) - 1.0;
}

// A smooth field plus 10% cell noise: every frequency present.
void setNoisyRhs(Problem& pr) {
    const Manufactured m = manufactured(pr.spec);
    pr.forCells([&](int lc, int i, int j, int k) {
        pr.rhs.view(lc)(i, j, k) =
            m.lap(pr.centre(lc, i, j, k)) * (1.0 + 0.1 * noise(pr.globalCell(lc, i, j, k)));
    });
}

// ---------------------------------------------------------------------------
// Runs.

struct Run {
    PoissonStats stats;
    std::vector<double> solution; // gathered, global cube order
    double maxAbs = 0.0;
};

Run solveOn(Problem& pr, PoissonSolverKind kind, double tolerance, int maxIterations) {
    auto solver = makePoissonSolver(config(kind, tolerance, maxIterations), pr.grid, pr.part,
                                        pr.comm, pr.halo, pr.fill);
    solver->setDensity(pr.rho);
    pr.p.fill(0.0);
    Run run;
    run.stats = solver->solve(pr.p, pr.rhs);
    run.solution = pr.gather(pr.p);
    for (double v : run.solution) {
        run.maxAbs = std::max(run.maxAbs, std::abs(v));
    }
    return run;
}

struct ErrorNorms {
    double l2 = 0.0;
    double max = 0.0;
    int iterations = 0;
};

// Solves with rhs = div(beta grad p_exact) at cell centres (the continuous
// operator, not A_h p_exact) and returns the error against p_exact (zero-mean
// parts when the problem is singular).
ErrorNorms manufacturedError(const ProblemSpec& s, PoissonSolverKind kind) {
    const Comm comm;
    Problem pr(s, comm);
    const Manufactured m = manufactured(s);
    const Real lambda = std::log(kRatio);
    pr.setDensity([&](const Vec3& x) { return smoothDensity(x, s.dim, kRatio); });
    pr.set(pr.rhs, [&](const Vec3& x) {
        // div(beta grad p) = beta (lap p + (lambda/2) grad C . grad p)
        const Real beta = 1.0 / smoothDensity(x, s.dim, kRatio);
        return beta * (m.lap(x) + 0.5 * lambda * cosProductGrad(x, s.dim).dot(m.grad(x)));
    });
    auto solver =
        makePoissonSolver(config(kind, 1e-10, 100), pr.grid, pr.part, comm, pr.halo, pr.fill);
    solver->setDensity(pr.rho);
    pr.p.fill(0.0);
    const PoissonStats stats = solver->solve(pr.p, pr.rhs);
    std::vector<double> sums(static_cast<std::size_t>(pr.part.numMyCubes()), 0.0);
    pr.forCells([&](int lc, int i, int j, int k) {
        sums[static_cast<std::size_t>(lc)] += m.p(pr.centre(lc, i, j, k));
    });
    const double shift =
        solver->singular() ? pr.sumReproducible(sums) / static_cast<double>(pr.grid.numCells()) : 0.0;
    std::vector<double> sq(sums.size(), 0.0);
    double localMax = 0.0;
    pr.forCells([&](int lc, int i, int j, int k) {
        const double d = pr.p.view(lc)(i, j, k) - (m.p(pr.centre(lc, i, j, k)) - shift);
        sq[static_cast<std::size_t>(lc)] += d * d;
        localMax = std::max(localMax, std::abs(d));
    });
    ErrorNorms e;
    e.l2 = std::sqrt(pr.sumReproducible(sq) / static_cast<double>(pr.grid.numCells()));
    e.max = comm.max(localMax);
    e.iterations = stats.iterations;
    return e;
}

// Observed orders between consecutive grids (each twice as fine).
void requireSecondOrder(const ProblemSpec& base, const std::vector<int>& cells,
                        PoissonSolverKind kind, bool print = false) {
    std::vector<ErrorNorms> errs;
    for (int c : cells) {
        ProblemSpec s = base;
        s.cells = c;
        errs.push_back(manufacturedError(s, kind));
    }
    for (std::size_t g = 1; g < errs.size(); ++g) {
        const double orderL2 = std::log2(errs[g - 1].l2 / errs[g].l2);
        const double orderMax = std::log2(errs[g - 1].max / errs[g].max);
        if (print && Comm().isRoot()) {
            std::printf("  %dD axes %d%d%d  %4d -> %4d: L2 %.3e -> %.3e order %.3f, max %.3e -> "
                        "%.3e order %.3f\n",
                        base.dim, static_cast<int>(base.axes[0]), static_cast<int>(base.axes[1]),
                        static_cast<int>(base.axes[2]), cells[g - 1], cells[g], errs[g - 1].l2,
                        errs[g].l2, orderL2, errs[g - 1].max, errs[g].max, orderMax);
        }
        INFO(base.dim << "D, " << cells[g - 1] << " -> " << cells[g] << " cells: L2 "
                      << errs[g - 1].l2 << " -> " << errs[g].l2 << ", max " << errs[g - 1].max
                      << " -> " << errs[g].max);
        CHECK(orderL2 >= 1.8);
        CHECK(orderMax >= 1.8);
    }
}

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
// Accuracy

TEST_CASE("Poisson: second order with density ratio 1000 in 2D (walls, periodic, outflow)",
          "[poisson][accuracy][mpi]") {
    for (AxisKind x : {AxisKind::Walls, AxisKind::Periodic, AxisKind::Outflow}) {
        requireSecondOrder(spec(2, 32, 8, x), {32, 64, 128}, PoissonSolverKind::MgCg);
    }
}

TEST_CASE("Poisson: second order with density ratio 1000 in 3D (walls, outflow)",
          "[poisson][accuracy][mpi]") {
    requireSecondOrder(spec(3, 32, 8), {32, 64}, PoissonSolverKind::MgCg);
    requireSecondOrder(spec(3, 16, 8, AxisKind::Outflow, AxisKind::Walls, AxisKind::Periodic),
                       {16, 32}, PoissonSolverKind::MgCg);
}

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
        CHECK(*std::max_element(counts.begin(), counts.end()) <= 10); // #6's B4 target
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
        CHECK(*std::max_element(counts.begin(), counts.end()) <= 10); // #6's B4 target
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
    auto solver = makePoissonSolver(config(PoissonSolverKind::MgCg, 1e-10, 50), pr.grid,
                                        pr.part, comm, pr.halo, pr.fill);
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
        auto solver = makePoissonSolver(config(kind, 1e-8, 5000), pr.grid, pr.part, comm,
                                            pr.halo, pr.fill);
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

// ===========================================================================
// Building blocks

namespace {

// A level with one cell per cube (the lattice) or more, with its own fields.
struct LevelSetup {
    LevelSetup(int dim, Int3 cubes, int n, std::array<FaceType, kNumFaces> types, const Comm& c)
        : comm(c), grid(dim, cubes, n, Vec3::Zero(), 0.1,
                        {types[0] == FaceType::Periodic, types[2] == FaceType::Periodic,
                         types[4] == FaceType::Periodic}),
          part(Partition::build(grid, comm)), layout{dim, n, 1}, faces(toFaces(types)),
          fill(grid, part, faces), halo(grid, part, comm, layout, 1),
          rho("rho", layout, part.numMyCubes()) {}

    static std::array<FaceBoundary, kNumFaces> toFaces(const std::array<FaceType, kNumFaces>& t) {
        std::array<FaceBoundary, kNumFaces> f{};
        for (std::size_t i = 0; i < f.size(); ++i) {
            f[i].type = t[i];
        }
        return f;
    }
    Int3 global(int lc, int i, int j, int k) const {
        const Int3 o = grid.cellOrigin(part.myCubes()[static_cast<std::size_t>(lc)]);
        return Int3{o[0] + i, o[1] + j, o[2] + k};
    }
    std::uint64_t key(const Int3& g) const {
        return static_cast<std::uint64_t>(g[0]) +
               4096ULL * (static_cast<std::uint64_t>(g[1]) + 4096ULL * g[2]);
    }
    // rho between 1 and 1000, rough (cell noise), ghosts filled.
    void roughDensity() {
        for (int lc = 0; lc < part.numMyCubes(); ++lc) {
            for (int k = 0; k < layout.nz(); ++k) {
                for (int j = 0; j < layout.n; ++j) {
                    for (int i = 0; i < layout.n; ++i) {
                        rho.view(lc)(i, j, k) =
                            std::pow(10.0, 1.5 * (1.0 + noise(key(global(lc, i, j, k)))));
                    }
                }
            }
        }
        halo.exchange(rho);
        fill.fillScalar(rho, ScalarBoundary::ZeroGradient);
    }
    void noisy(Field& f, std::uint64_t salt) const {
        for (int lc = 0; lc < part.numMyCubes(); ++lc) {
            for (int k = 0; k < layout.nz(); ++k) {
                for (int j = 0; j < layout.n; ++j) {
                    for (int i = 0; i < layout.n; ++i) {
                        f.view(lc)(i, j, k) = noise(key(global(lc, i, j, k)) * 31 + salt);
                    }
                }
            }
        }
    }

    Comm comm;
    CubeGrid grid;
    Partition part;
    CubeLayout layout;
    std::array<FaceBoundary, kNumFaces> faces;
    BoundaryFill fill;
    HaloExchanger halo;
    Field rho;
};

bool hasOutflow(const std::array<FaceType, kNumFaces>& t, int dim) {
    for (int f = 0; f < 2 * dim; ++f) {
        if (t[static_cast<std::size_t>(f)] == FaceType::Outflow) {
            return true;
        }
    }
    return false;
}

void removeMean(const PoissonLevel& level, Field& f) {
    const double mean =
        level.globalSum(level.sums(f)) / static_cast<double>(level.grid().numCells());
    for (int lc = 0; lc < f.numCubes(); ++lc) {
        for (int k = 0; k < f.layout().nz(); ++k) {
            for (int j = 0; j < f.layout().n; ++j) {
                for (int i = 0; i < f.layout().n; ++i) {
                    f.view(lc)(i, j, k) -= mean;
                }
            }
        }
    }
}

using W = FaceType;
const std::array<FaceType, kNumFaces> kAllWalls{W::Wall, W::Wall, W::Wall,
                                                W::Wall, W::Wall, W::Wall};
const std::array<FaceType, kNumFaces> kMixed{W::Periodic, W::Periodic, W::Wall,
                                             W::Outflow,  W::Slip,     W::Inflow};
const std::array<FaceType, kNumFaces> kPeriodicOutflow{W::Periodic, W::Periodic, W::Periodic,
                                                       W::Periodic, W::Outflow,  W::Wall};

} // namespace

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
        const ConstFieldView f = static_cast<const Field&>(fine).view(0);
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
            const ConstFieldView rho = static_cast<const Field&>(fineSet.rho).view(lc);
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

TEST_CASE("Poisson: the coarsest-level direct solve inverts the operator exactly (1, 2, 4 cells per cube)",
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
        PoissonCoarseSolver coarse(set.grid, set.part, comm, set.fill, ScalarBoundary::Pressure, singular);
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
        INFO(c.dim << "D, " << n << " cells per cube, lattice " << c.cubes[0] << "x" << c.cubes[1] << "x" << c.cubes[2]
                   << ": relative residual " << rel);
        CHECK(rel < 1e-12);
        if (singular) {
            CHECK(std::abs(level.globalSum(level.sums(x))) < 1e-12 * set.grid.numCells());
        }
    }
    }
}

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

// ===========================================================================
// Larger sweeps, not run by default: `test_poisson "[.large]"` prints the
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
            auto solver = makePoissonSolver(config(kind, 1e-8, 50), pr.grid, pr.part, comm,
                                                pr.halo, pr.fill);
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
