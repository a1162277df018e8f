#include "app/Decomposition.hpp"

#include "app/MemoryEstimate.hpp"
#include "cube/Partition.hpp"

#include <algorithm>
#include <iomanip>

namespace cubefsi {

void printDecomposition(std::ostream& out, const CaseConfig& config, const CubeGrid& grid,
                        const Partition& partition,
                        const std::vector<long long>& particlesPerCube) {
    const PartitionStats s = partition.stats(grid);
    const Int3 cells = grid.globalCells();
    const Int3& cubes = grid.cubes();
    const bool three = grid.dimension() == 3;
    out << "case '" << config.name << "': " << grid.dimension() << "D, " << cells[0] << " x "
        << cells[1];
    if (three) {
        out << " x " << cells[2];
    }
    out << " cells (" << grid.numCells() << "), dx = " << grid.dx() << "\n";
    out << "cubes: " << cubes[0] << " x " << cubes[1];
    if (three) {
        out << " x " << cubes[2];
    }
    out << " = " << grid.numCubes() << " of " << grid.cellsPerCube() << (three ? "^3" : "^2")
        << " cells; periodic:";
    bool any = false;
    for (int a = 0; a < grid.dimension(); ++a) {
        if (grid.periodic(a)) {
            out << ' ' << "xyz"[a];
            any = true;
        }
    }
    out << (any ? "" : " none") << "\n";
    // The particles the solids seed per rank (the partition's second weight).
    std::vector<long long> particles;
    if (!particlesPerCube.empty()) {
        particles.assign(static_cast<std::size_t>(partition.numParts()), 0);
        for (int c = 0; c < grid.numCubes(); ++c) {
            particles[static_cast<std::size_t>(partition.owner(c))] +=
                particlesPerCube[static_cast<std::size_t>(c)];
        }
    }
    out << "partition over " << partition.numParts() << " rank(s)"
        << (partition.numParts() == 1 ? " (METIS skipped)"
            : particles.empty()       ? " (METIS by cells)"
                                      : " (METIS by cells and solid particles)")
        << "\n";
    out << "  rank   cubes        cells  halo face cells  neighbour ranks"
        << (particles.empty() ? "" : "  particles") << "\n";
    for (int r = 0; r < partition.numParts(); ++r) {
        const auto ur = static_cast<std::size_t>(r);
        out << "  " << std::setw(4) << r << "  " << std::setw(6) << s.cubesPerRank[ur] << "  "
            << std::setw(11) << s.cellsPerRank[ur] << "  " << std::setw(15)
            << s.haloFaceCellsPerRank[ur] << "  ";
        if (s.neighbourRanks[ur].empty()) {
            out << "-";
        }
        for (std::size_t n = 0; n < s.neighbourRanks[ur].size(); ++n) {
            out << (n ? "," : "") << s.neighbourRanks[ur][n];
        }
        if (!particles.empty()) {
            out << "  " << particles[ur];
        }
        out << "\n";
    }
    const long long totalFaces = [&] {
        long long t = 0;
        for (int a = 0; a < grid.dimension(); ++a) {
            // interior cube faces normal to a, times cells per face
            const long long faces = grid.periodic(a) ? cubes[static_cast<std::size_t>(a)]
                                                     : cubes[static_cast<std::size_t>(a)] - 1;
            long long across = 1;
            for (int b = 0; b < grid.dimension(); ++b) {
                if (b != a) {
                    across *= cubes[static_cast<std::size_t>(b)];
                }
            }
            t += faces * across;
        }
        return t;
    }();
    const long long faceCells =
        three ? static_cast<long long>(grid.cellsPerCube()) * grid.cellsPerCube()
              : grid.cellsPerCube();
    out << std::fixed << std::setprecision(2) << "imbalance: " << 100.0 * s.imbalance
        << " %   edge cut: " << s.edgeCut << " face cells (" << s.edgeCut / std::max(1LL, faceCells)
        << " of " << totalFaces << " cube faces)\n";
    if (!particles.empty()) {
        const long long lo = *std::min_element(particles.begin(), particles.end());
        const long long hi = *std::max_element(particles.begin(), particles.end());
        long long total = 0;
        for (long long p : particles) {
            total += p;
        }
        const double mean = static_cast<double>(total) / static_cast<double>(particles.size());
        out << "particles per rank: min / mean / max = " << lo << " / " << mean << " / " << hi
            << "   imbalance: "
            << (mean > 0.0 ? 100.0 * (static_cast<double>(hi) / mean - 1.0) : 0.0) << " %\n";
    }
    out.unsetf(std::ios::floatfield);
    const std::vector<double> memory =
        estimatedPeakBytesPerRank(config, grid, partition, particlesPerCube);
    const auto largest = std::max_element(memory.begin(), memory.end());
    double totalMemory = 0.0;
    for (double b : memory) {
        totalMemory += b;
    }
    out << "memory estimate (peak resident, docs/running.md): max " << formatBytes(*largest)
        << " per rank (rank " << largest - memory.begin() << "), total " << formatBytes(totalMemory)
        << "; available on this node: " << formatBytes(availableMemoryBytes()) << "\n";
}

} // namespace cubefsi
