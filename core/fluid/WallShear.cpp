#include "core/fluid/WallShear.hpp"

#include "core/base/ExactSum.hpp"
#include "cube/CellLoops.hpp"

#include <cmath>

namespace cubefsi {

std::vector<WallShearComponent> wallShearComponents(const BoundaryConfig& boundary, int dimension) {
    std::vector<WallShearComponent> components;
    for (int face = 0; face < 2 * dimension; ++face) {
        if (boundary.faces[static_cast<std::size_t>(face)].type != FaceType::Wall) {
            continue;
        }
        for (int m = 0; m < dimension; ++m) {
            if (m != faceAxis(face)) {
                components.push_back({face, m});
            }
        }
    }
    return components;
}

std::vector<double> wallShear(const SimulationState& state, const BoundaryConfig& boundary,
                              const Comm& comm) {
    const std::vector<WallShearComponent> components =
        wallShearComponents(boundary, state.dimension());
    const CubeLayout& L = state.layout();
    const CubeGrid& grid = state.grid();
    const Real h = grid.dx();
    // One exact sum per component over the wall cubes' partial sums, all in
    // one collective.
    std::vector<ExactSum> sums(components.size());
    std::vector<double> areas;
    areas.reserve(components.size());
    for (std::size_t n = 0; n < components.size(); ++n) {
        const WallShearComponent& c = components[n];
        const int a = faceAxis(c.face);
        const Axis e(a);
        const int inside = faceSide(c.face) == 0 ? 0 : L.n - 1;
        const int ghost = faceSide(c.face) == 0 ? -1 : L.n;
        // The face's area and each wall cell's share of it.
        double area = 1.0;
        for (int t = 0; t < L.dim; ++t) {
            if (t != a) {
                area *= grid.hi()[t] - grid.lo()[t];
            }
        }
        areas.push_back(area);
        const double cellArea = std::pow(h, L.dim - 1);
        forEachOwnedCube(grid, state.partition(), [&](const OwnedCube& cube) {
            if (!cube.isBoundaryFace(c.face)) {
                return;
            }
            const ConstFieldView u = state.velocity.view(cube.local, c.axis);
            const ConstFieldView mu = state.viscosity.view(cube.local);
            int lo[3] = {0, 0, 0};
            int hi[3] = {L.n, L.n, L.nz()};
            lo[a] = inside;
            hi[a] = inside + 1;
            const int gi = (ghost - inside) * e.di, gj = (ghost - inside) * e.dj,
                      gk = (ghost - inside) * e.dk;
            double sum = 0.0;
            forEachCellInBox(lo, hi, [&](int i, int j, int k) {
                const Real muF = 0.5 * (mu(i, j, k) + mu(i + gi, j + gj, k + gk));
                sum += muF * (u(i, j, k) - u(i + gi, j + gj, k + gk)) / h;
            });
            sums[n].add(sum * cellArea);
        });
    }
    std::vector<double> means = comm.sumExactly(sums);
    for (std::size_t n = 0; n < means.size(); ++n) {
        means[n] /= areas[n];
    }
    return means;
}

} // namespace cubefsi
