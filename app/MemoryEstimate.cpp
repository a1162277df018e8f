#include "app/MemoryEstimate.hpp"

#include "core/base/Error.hpp"
#include "core/state/SimulationState.hpp"
#include "cube/Partition.hpp"

#include <mpi.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace cubefsi {

namespace {

// The coefficients are the "peak resident memory per rank (MiB)" row of the
// timing summary of short runs (--set time.max_steps=2, snapshots on),
//   cubefsi cases/{cavity2d_re100,cavity3d_re1000,soft_disc_cavity,
//           soft_sphere_cube}.yaml --set mesh.cubes=[..] --set mesh.cells_per_cube=..
//           [--set solids.0.particles_per_cell=..] [--set solids=[two bodies]]
// at 1, 2 and 4 ranks, fitted per cell with ghost layers, per particle and per
// cube (and --dry-run's own peak for the grid of 1024^2 cubes), each raised
// with a margin so that the estimate errs high (poisson.solver mgcg included).
// The measured figures and the margin's reason are in docs/running.md.
constexpr double kMiB = 1024.0 * 1024.0;
constexpr double kBaseBytes = 40.0 * kMiB;     // MPI, libraries, the case
constexpr double kBytesPerGridCube = 400.0;    // the grid and partition every rank holds
constexpr double kBytesPerRankCube = 2400.0;   // halo plans, solver levels per cube
constexpr double kBytesPerCell2d = 535.0;      // fluid fields and solvers, per cell with ghosts
constexpr double kBytesPerCell2dSolid = 650.0; // with the solid model's fields
constexpr double kBytesPerCell3d = 700.0;
constexpr double kBytesPerCell3dSolid = 845.0;
constexpr double kBytesPerCell2dBodies = 50.0; // more than one body: per-body deposits
constexpr double kBytesPerCell3dBodies = 55.0;
constexpr double kBytesPerParticle = 600.0;

} // namespace

double estimatedPeakBytes(const CaseConfig& config, const CubeGrid& grid, long long cubes,
                          long long particles) {
    const bool three = grid.dimension() == 3;
    const bool solids = !config.solids.empty();
    double perCell = three ? (solids ? kBytesPerCell3dSolid : kBytesPerCell3d)
                           : (solids ? kBytesPerCell2dSolid : kBytesPerCell2d);
    if (config.solids.size() > 1) {
        perCell += three ? kBytesPerCell3dBodies : kBytesPerCell2dBodies;
    }
    const double side = grid.cellsPerCube() + 2.0 * kGhostWidth;
    const double paddedCellsPerCube = three ? side * side * side : side * side;
    return kBaseBytes + kBytesPerGridCube * grid.numCubes() +
           static_cast<double>(cubes) * (kBytesPerRankCube + perCell * paddedCellsPerCube) +
           kBytesPerParticle * static_cast<double>(particles);
}

std::vector<double> estimatedPeakBytesPerRank(const CaseConfig& config, const CubeGrid& grid,
                                              const Partition& partition,
                                              const std::vector<long long>& particlesPerCube) {
    const auto ranks = static_cast<std::size_t>(partition.numParts());
    std::vector<long long> cubes(ranks, 0);
    std::vector<long long> particles(ranks, 0);
    for (int c = 0; c < grid.numCubes(); ++c) {
        const auto owner = static_cast<std::size_t>(partition.owner(c));
        ++cubes[owner];
        if (!particlesPerCube.empty()) {
            particles[owner] += particlesPerCube[static_cast<std::size_t>(c)];
        }
    }
    std::vector<double> bytes(ranks);
    for (std::size_t r = 0; r < ranks; ++r) {
        bytes[r] = estimatedPeakBytes(config, grid, cubes[r], particles[r]);
    }
    return bytes;
}

double availableMemoryBytes() {
    std::ifstream in("/proc/meminfo");
    std::string line;
    while (std::getline(in, line)) {
        if (line.rfind("MemAvailable:", 0) == 0) {
            std::istringstream fields(line.substr(13));
            double kib = 0.0;
            fields >> kib;
            return kib * 1024.0;
        }
    }
    return 0.0;
}

std::string formatBytes(double bytes) {
    const char* const units[] = {"MiB", "GiB", "TiB", "PiB"};
    double value = bytes / kMiB;
    int u = 0;
    while (value >= 1024.0 && u < 3) {
        value /= 1024.0;
        ++u;
    }
    char text[48];
    std::snprintf(text, sizeof text, value >= 100.0 ? "%.0f %s" : "%.3g %s", value, units[u]);
    return text;
}

void checkMemoryFits(const Comm& comm, const CaseConfig& config, const CubeGrid& grid,
                     const Partition* partition, const std::vector<long long>& particlesPerCube) {
    double mine = 0.0;
    if (partition != nullptr) {
        mine = estimatedPeakBytesPerRank(config, grid, *partition,
                                         particlesPerCube)[static_cast<std::size_t>(comm.rank())];
    } else {
        const long long cubes = grid.numCubes() / comm.size();
        mine = estimatedPeakBytes(config, grid, cubes, 0);
    }
    // The ranks that share this node's memory.
    MPI_Comm nodeRaw = MPI_COMM_NULL;
    MPI_Comm_split_type(comm.raw(), MPI_COMM_TYPE_SHARED, comm.rank(), MPI_INFO_NULL, &nodeRaw);
    const Comm node(nodeRaw);
    const double needed = node.sum(mine);
    const double largest = node.max(mine);
    const int ranksHere = node.size();
    // Every rank reads it; the least any of them saw counts.
    const double available = node.min(availableMemoryBytes());
    MPI_Comm_free(&nodeRaw);

    const bool tooBig = available > 0.0 && needed > available;
    // The lowest world rank of a node that does not fit reports it.
    struct {
        int flag;
        int rank;
    } local{tooBig ? 0 : 1, comm.rank()}, first{};
    MPI_Allreduce(&local, &first, 1, MPI_2INT, MPI_MINLOC, comm.raw());
    if (first.flag == 1) {
        return;
    }
    std::string message;
    if (comm.rank() == first.rank) {
        message = "the run is expected to need " + formatBytes(needed) +
                  " of memory on the node of rank " + std::to_string(comm.rank()) + " (" +
                  std::to_string(ranksHere) + " rank(s) there, up to " + formatBytes(largest) +
                  " each, estimated peak resident memory" +
                  (partition != nullptr ? "" : " of an even share of the cells") +
                  "), but the node has only " + formatBytes(available) +
                  " available (MemAvailable); use more nodes or a coarser mesh (mesh.cubes, "
                  "mesh.cells_per_cube). "
                  "The model is in docs/running.md; --dry-run prints the estimate";
    }
    comm.broadcast(message, first.rank);
    throw InputError(message);
}

} // namespace cubefsi
