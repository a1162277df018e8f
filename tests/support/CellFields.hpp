// Cell fields of a Simulation gathered into global arrays for comparisons,
// and the distances the tests measure between them.
#pragma once

#include "core/Simulation.hpp"
#include "core/base/Comm.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace cubefsi::test {

// Global array of one component of a cell field, cube order then cell order,
// identical on every rank. Collective.
inline std::vector<double> gatherCells(const Simulation& sim, const Field& f, int comp,
                                       const Comm& comm) {
    const SimulationState& s = sim.state();
    const CubeLayout& L = s.layout();
    const std::size_t perCube = static_cast<std::size_t>(L.n) * L.n * L.nz();
    std::vector<double> local(perCube * static_cast<std::size_t>(s.grid().numCubes()), 0.0);
    for (int c = 0; c < s.partition().numMyCubes(); ++c) {
        const int id = s.partition().myCubes()[static_cast<std::size_t>(c)];
        const ConstFieldView v = f.view(c, comp);
        std::size_t at = perCube * static_cast<std::size_t>(id);
        for (int k = 0; k < L.nz(); ++k) {
            for (int j = 0; j < L.n; ++j) {
                for (int i = 0; i < L.n; ++i) {
                    local[at++] = v(i, j, k);
                }
            }
        }
    }
    std::vector<double> global(local.size());
    MPI_Allreduce(local.data(), global.data(), static_cast<int>(local.size()), MPI_DOUBLE, MPI_SUM,
                  comm.raw());
    return global;
}

// Largest |a_n|.
inline double maxAbs(const std::vector<double>& a) {
    double worst = 0.0;
    for (double v : a) {
        worst = std::max(worst, std::abs(v));
    }
    return worst;
}

// Largest |a_n - b_n| (a and b of equal size).
inline double maxAbsDifference(const std::vector<double>& a, const std::vector<double>& b) {
    double worst = 0.0;
    for (std::size_t n = 0; n < a.size(); ++n) {
        worst = std::max(worst, std::abs(a[n] - b[n]));
    }
    return worst;
}

// Largest |a_n - b_n| relative to the largest |a_n| (absolute when a is 0).
inline double maxRelativeDifference(const std::vector<double>& a, const std::vector<double>& b) {
    const double scale = maxAbs(a);
    const double diff = maxAbsDifference(a, b);
    return scale > 0.0 ? diff / scale : diff;
}

// Linear interpolation of a cell-centred profile (cells at (m + 0.5)/n on
// [0, 1]) with the wall values at 0 and 1.
inline double interpolateCellProfile(const std::vector<double>& cells, double wallLo, double wallHi,
                                     double x) {
    const int n = static_cast<int>(cells.size());
    const double s = x * n - 0.5;
    if (s <= 0.0) {
        return wallLo + (cells[0] - wallLo) * (x * n) / 0.5;
    }
    if (s >= n - 1) {
        return cells[static_cast<std::size_t>(n - 1)] +
               (wallHi - cells[static_cast<std::size_t>(n - 1)]) * (s - (n - 1)) / 0.5;
    }
    const int m = static_cast<int>(s);
    const double w = s - m;
    return (1 - w) * cells[static_cast<std::size_t>(m)] +
           w * cells[static_cast<std::size_t>(m + 1)];
}

} // namespace cubefsi::test
