// Case parameters for fluid tests, built in code (no YAML), and helpers to
// gather cell fields into global arrays for comparisons.
#pragma once

#include "core/state/CaseParameters.hpp"
#include "core/Simulation.hpp"
#include "core/base/Comm.hpp"

#include <cmath>
#include <vector>

namespace cubefsi::test {

// 2D doubly periodic [0, 2pi]^2, cubes x cubes of n cells, Taylor-Green start.
inline CaseConfig taylorGreenCase(int cubes, int n, double nu, double dt, double end) {
    CaseConfig c;
    c.name = "taylor_green_test";
    c.domain.dimension = 2;
    c.domain.lo = {0.0, 0.0, 0.0};
    c.domain.hi = {2.0 * M_PI, 2.0 * M_PI, 1.0};
    c.mesh.cubes = {cubes, cubes, 1};
    c.mesh.cellsPerCube = n;
    c.fluid.density = 1.0;
    c.fluid.viscosity = nu;
    for (int f = 0; f < 4; ++f) {
        c.boundary.faces[static_cast<std::size_t>(f)].type = FaceType::Periodic;
    }
    c.initial.velocity = InitialVelocity::TaylorGreen;
    c.time.end = end;
    c.time.mode = TimeStepMode::Fixed;
    c.time.dt = dt;
    c.poisson.tolerance = 1e-10;
    return c;
}

// Global array of one component of a cell field, cube order then cell order,
// identical on every rank.
inline std::vector<double> gatherCells(const Simulation& sim, const Field& f, int comp, const Comm& comm) {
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
    MPI_Allreduce(local.data(), global.data(), static_cast<int>(local.size()), MPI_DOUBLE, MPI_SUM, comm.raw());
    return global;
}

// Linear interpolation of a cell-centred profile (cells at (m + 0.5)/n on
// [0, 1]) with the wall values at 0 and 1.
inline double interpolateCellProfile(const std::vector<double>& cells, double wallLo, double wallHi, double x) {
    const int n = static_cast<int>(cells.size());
    const double s = x * n - 0.5;
    if (s <= 0.0) {
        return wallLo + (cells[0] - wallLo) * (x * n) / 0.5;
    }
    if (s >= n - 1) {
        return cells[static_cast<std::size_t>(n - 1)] + (wallHi - cells[static_cast<std::size_t>(n - 1)]) * (s - (n - 1)) / 0.5;
    }
    const int m = static_cast<int>(s);
    const double w = s - m;
    return (1 - w) * cells[static_cast<std::size_t>(m)] + w * cells[static_cast<std::size_t>(m + 1)];
}

} // namespace cubefsi::test
