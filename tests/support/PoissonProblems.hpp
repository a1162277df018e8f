// The Poisson tests' problems on the unit square / cube: a grid with walls,
// periodic axes or an outflow face, its partition, halo and boundary fill,
// densities (smooth with a ratio of 1000, or a sharp-interface ball),
// manufactured solutions, solves through the factory and their observed
// orders. Every reduction is global, so a value compared in a test is the
// same on all ranks.
#pragma once

#include "core/base/Comm.hpp"
#include "core/poisson/PoissonFactory.hpp"
#include "cube/BoundaryFill.hpp"
#include "cube/HaloExchanger.hpp"
#include "cube/Partition.hpp"
#include "tests/support/Hash.hpp"

#include <catch2/catch.hpp>
#include <mpi.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

namespace cubefsi::test {

inline constexpr Real kPi = std::numbers::pi;
inline constexpr Real kRatio = 1000.0;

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

inline ProblemSpec spec(int dim, int cells, int n, AxisKind x = AxisKind::Walls,
                        AxisKind y = AxisKind::Walls, AxisKind z = AxisKind::Walls) {
    return ProblemSpec{dim, cells, n, {x, y, z}};
}

inline CubeGrid makeGrid(const ProblemSpec& s) {
    const int c = s.cells / s.n;
    std::array<bool, 3> periodic{};
    for (std::size_t a = 0; a < 3; ++a) {
        periodic[a] = s.axes[a] == AxisKind::Periodic;
    }
    return CubeGrid(s.dim, Int3{c, c, s.dim == 3 ? c : 1}, s.n, Vec3::Zero(), 1.0 / s.cells,
                    periodic);
}

inline std::array<FaceBoundary, kNumFaces> makeFaces(const ProblemSpec& s) {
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

inline PoissonConfig config(PoissonSolverKind kind, double tolerance, int maxIterations) {
    PoissonConfig c;
    c.solver = kind;
    c.tolerance = tolerance;
    c.maxIterations = maxIterations;
    return c;
}

inline std::string kindName(PoissonSolverKind k) {
    return k == PoissonSolverKind::RbSor       ? "rbsor"
           : k == PoissonSolverKind::Multigrid ? "multigrid"
                                               : "mgcg";
}

// ---------------------------------------------------------------------------
// Densities and right-hand sides.

inline Real cosProduct(const Vec3& x, int dim) {
    Real c = 1.0;
    for (int a = 0; a < dim; ++a) {
        c *= std::cos(2.0 * kPi * x[a]);
    }
    return c;
}

inline Vec3 cosProductGrad(const Vec3& x, int dim) {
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
inline Real smoothDensity(const Vec3& x, int dim, Real ratio) {
    return std::exp(std::log(ratio) * 0.5 * (1.0 - cosProduct(x, dim)));
}

// A heavy disc / ball of radius 1/4 in the middle with an interface of
// `deltaCells` cells: the sharp-interface case of FSI runs.
inline Function blobDensity(const ProblemSpec& s, Real ratio, Real deltaCells) {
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

inline Manufactured manufactured(const ProblemSpec& s) {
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
inline Real noise(std::uint64_t v) {
    return static_cast<Real>(mix(v) >> 11) * (2.0 / 9007199254740992.0) - 1.0;
}

// A smooth field plus 10% cell noise: every frequency present.
inline void setNoisyRhs(Problem& pr) {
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

inline Run solveOn(Problem& pr, PoissonSolverKind kind, double tolerance, int maxIterations) {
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
inline ErrorNorms manufacturedError(const ProblemSpec& s, PoissonSolverKind kind) {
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
    const double shift = solver->singular()
                             ? pr.sumReproducible(sums) / static_cast<double>(pr.grid.numCells())
                             : 0.0;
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
inline void requireSecondOrder(const ProblemSpec& base, const std::vector<int>& cells,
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

} // namespace cubefsi::test
