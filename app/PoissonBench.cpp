// cubefsi-poisson-bench: benchmark B4 (docs/benchmarks.md), the pressure Poisson solve
// alone. Unit box with walls (Neumann, singular), a heavy ball of radius 1/4
// with density ratio `--ratio` and a 2-cell tanh interface (the face
// coefficients of an FSI run), a rough right-hand side (deterministic noise
// of every wavelength, zero mean), p = 0 as the first guess. Times
// setDensity() (paid every step when solids move) and solve() over
// `--repeat` solves after one warm-up solve, and prints one JSON object:
//   {"dim":3,"cells":128,"ranks":2,"solver":"multigrid","iterations":8,
//    "relative_residual":..., "solve_seconds":..., "set_density_seconds":...,
//    "seconds_per_iteration":..., "us_per_cell_iteration":...}
// Times are the maximum over ranks of the median over the repeats.
//
//   mpirun -n P cubefsi-poisson-bench [--dim 3] [--cells 128] [--cube 16]
//       [--ratio 1000] [--solver multigrid|mgcg|rbsor] [--tolerance 1e-8]
//       [--repeat 3]
#include "core/base/Comm.hpp"
#include "core/base/Error.hpp"
#include "core/poisson/PoissonFactory.hpp"
#include "cube/BoundaryFill.hpp"
#include "cube/CellLoops.hpp"
#include "cube/CubeGrid.hpp"
#include "cube/Field.hpp"
#include "cube/HaloExchanger.hpp"
#include "cube/Partition.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

using namespace cubefsi;

namespace {

struct Options {
    int dim = 3;
    int cells = 128;
    int cube = 16;
    double ratio = 1000.0;
    PoissonSolverKind solver = PoissonSolverKind::Multigrid;
    std::string solverName = "multigrid";
    double tolerance = 1e-8;
    int repeat = 3;
    int sweeps = PoissonConfig{}.multigridSweeps;
    double omega = PoissonConfig{}.multigridOmega;
};

[[noreturn]] void usage(const std::string& message) {
    throw InputError(message +
                     "\nusage: cubefsi-poisson-bench [--dim 2|3] [--cells N] [--cube n] "
                     "[--ratio R] [--solver multigrid|mgcg|rbsor] [--tolerance t] [--repeat k] "
                     "[--sweeps s] [--omega w]");
}

Options parse(int argc, char** argv) {
    Options o;
    for (int i = 1; i < argc; ++i) {
        const std::string key = argv[i];
        if (i + 1 >= argc) {
            usage("option " + key + " needs a value");
        }
        const std::string value = argv[++i];
        char* end = nullptr;
        const double number = std::strtod(value.c_str(), &end);
        const bool numeric = end != value.c_str() && *end == '\0';
        if (key == "--solver") {
            o.solverName = value;
            if (value == "multigrid") {
                o.solver = PoissonSolverKind::Multigrid;
            } else if (value == "mgcg") {
                o.solver = PoissonSolverKind::MgCg;
            } else if (value == "rbsor") {
                o.solver = PoissonSolverKind::RbSor;
            } else {
                usage("--solver: '" + value + "' is not one of multigrid, mgcg, rbsor");
            }
        } else if (!numeric) {
            usage(key + ": '" + value + "' is not a number");
        } else if (key == "--dim") {
            o.dim = static_cast<int>(number);
        } else if (key == "--cells") {
            o.cells = static_cast<int>(number);
        } else if (key == "--cube") {
            o.cube = static_cast<int>(number);
        } else if (key == "--ratio") {
            o.ratio = number;
        } else if (key == "--tolerance") {
            o.tolerance = number;
        } else if (key == "--repeat") {
            o.repeat = static_cast<int>(number);
        } else if (key == "--sweeps") {
            o.sweeps = static_cast<int>(number);
        } else if (key == "--omega") {
            o.omega = number;
        } else {
            usage("unknown option " + key);
        }
    }
    if ((o.dim != 2 && o.dim != 3) || o.cube < 1 || o.cells < o.cube || o.cells % o.cube != 0 ||
        o.ratio < 1.0 || o.tolerance <= 0.0 || o.tolerance >= 1.0 || o.repeat < 1 || o.sweeps < 1 ||
        o.omega <= 0.0 || o.omega >= 2.0) {
        usage("need dim 2 or 3, cells a multiple of cube, ratio >= 1, 0 < tolerance < 1, repeat >= "
              "1, sweeps >= 1, 0 < omega < 2");
    }
    return o;
}

// Deterministic noise in [-1, 1) of a global cell index (splitmix64).
double noise(std::uint64_t g) {
    g += 0x9E3779B97F4A7C15ull;
    g = (g ^ (g >> 30)) * 0xBF58476D1CE4E5B9ull;
    g = (g ^ (g >> 27)) * 0x94D049BB133111EBull;
    g ^= g >> 31;
    return 2.0 * static_cast<double>(g >> 11) * 0x1.0p-53 - 1.0;
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

int run(const Options& o, const Comm& comm) {
    const int c = o.cells / o.cube;
    const CubeGrid grid(o.dim, Int3{c, c, o.dim == 3 ? c : 1}, o.cube, Vec3::Zero(), 1.0 / o.cells,
                        {false, false, false});
    const Partition part = Partition::build(grid, comm);
    const CubeLayout layout{o.dim, o.cube, 2};
    HaloExchanger halo(grid, part, comm, layout, 2);
    const BoundaryFill fill(grid, part, std::array<FaceBoundary, kNumFaces>{});
    Field rho("rho", layout, part.numMyCubes());
    Field p("p", layout, part.numMyCubes());
    Field rhs("rhs", layout, part.numMyCubes());
    const double delta = 2.0 / o.cells;
    const Int3 total = grid.globalCells();
    forEachOwnedCube(grid, part, [&](const OwnedCube& cube) {
        const Int3 origin = grid.cellOrigin(cube.id);
        const FieldView r = rho.view(cube.local);
        const FieldView b = rhs.view(cube.local);
        for (int k = 0; k < layout.nz(); ++k) {
            for (int j = 0; j < layout.n; ++j) {
                for (int i = 0; i < layout.n; ++i) {
                    const Vec3 x =
                        cube.lo + grid.dx() * Vec3(i + 0.5, j + 0.5, o.dim == 3 ? k + 0.5 : 0.0);
                    const Vec3 centre(0.5, 0.5, o.dim == 3 ? 0.5 : 0.0);
                    const double d = (x - centre).norm() - 0.25;
                    r(i, j, k) = 1.0 + (o.ratio - 1.0) * 0.5 * (1.0 - std::tanh(d / delta));
                    const std::uint64_t g = static_cast<std::uint64_t>(origin[0] + i) +
                                            static_cast<std::uint64_t>(total[0]) *
                                                (static_cast<std::uint64_t>(origin[1] + j) +
                                                 static_cast<std::uint64_t>(total[1]) *
                                                     static_cast<std::uint64_t>(origin[2] + k));
                    b(i, j, k) = noise(g);
                }
            }
        }
    });
    halo.exchange(rho);
    fill.fillScalar(rho, ScalarBoundary::ZeroGradient);

    PoissonConfig config;
    config.solver = o.solver;
    config.tolerance = o.tolerance;
    config.multigridSweeps = o.sweeps;
    config.multigridOmega = o.omega;
    config.maxIterations = o.solver == PoissonSolverKind::RbSor ? 1000000 : 200;
    const auto solver = makePoissonSolver(config, grid, part, comm, halo, fill);
    std::vector<double> setTimes;
    std::vector<double> solveTimes;
    PoissonStats stats;
    for (int r = 0; r <= o.repeat; ++r) { // r = 0: warm-up
        MPI_Barrier(comm.raw());
        const double t0 = MPI_Wtime();
        solver->setDensity(rho);
        const double t1 = MPI_Wtime();
        p.fill(0.0);
        stats = solver->solve(p, rhs);
        const double t2 = MPI_Wtime();
        if (r > 0) {
            setTimes.push_back(t1 - t0);
            solveTimes.push_back(t2 - t1);
        }
    }
    const double setSeconds = comm.max(median(setTimes));
    const double solveSeconds = comm.max(median(solveTimes));
    const double cells = std::pow(static_cast<double>(o.cells), o.dim);
    if (comm.isRoot()) {
        std::printf("{\"dim\": %d, \"cells\": %d, \"cells_per_cube\": %d, \"ranks\": %d, "
                    "\"solver\": \"%s\", \"sweeps\": %d, \"omega\": %g, "
                    "\"density_ratio\": %g, \"tolerance\": %g, \"iterations\": %d, "
                    "\"relative_residual\": %.3e, "
                    "\"converged\": %s, \"solve_seconds\": %.6f, \"set_density_seconds\": %.6f, "
                    "\"seconds_per_iteration\": %.6f, \"us_per_cell_iteration\": %.6f}\n",
                    o.dim, o.cells, o.cube, comm.size(), o.solverName.c_str(), o.sweeps, o.omega,
                    o.ratio, o.tolerance, stats.iterations, stats.relativeResidual,
                    stats.converged ? "true" : "false", solveSeconds, setSeconds,
                    solveSeconds / std::max(stats.iterations, 1),
                    1e6 * solveSeconds / std::max(stats.iterations, 1) / cells);
    }
    return stats.converged ? 0 : 3;
}

} // namespace

int main(int argc, char** argv) {
    const MpiSession session(&argc, &argv);
    const Comm comm;
    try {
        return run(parse(argc, argv), comm);
    } catch (const InputError& e) {
        if (comm.isRoot()) {
            std::fprintf(stderr, "error: %s\n", e.what());
        }
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        MPI_Abort(comm.raw(), 3);
    }
    return 3;
}
