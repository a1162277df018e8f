// Single Poisson levels for the building-block tests: a lattice of cubes with
// one cell per cube or more, a rough density (1 to 1000 from cell to cell),
// noisy fields, and the boundary sets the tests cycle through.
#pragma once

#include "core/base/Comm.hpp"
#include "core/poisson/PoissonLevel.hpp"
#include "cube/BoundaryFill.hpp"
#include "cube/HaloExchanger.hpp"
#include "cube/Partition.hpp"
#include "tests/support/PoissonProblems.hpp"

#include <array>
#include <cmath>
#include <cstdint>

namespace cubefsi::test {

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

inline bool hasOutflow(const std::array<FaceType, kNumFaces>& t, int dim) {
    for (int f = 0; f < 2 * dim; ++f) {
        if (t[static_cast<std::size_t>(f)] == FaceType::Outflow) {
            return true;
        }
    }
    return false;
}

inline void removeMean(const PoissonLevel& level, Field& f) {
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
inline const std::array<FaceType, kNumFaces> kAllWalls{W::Wall, W::Wall, W::Wall,
                                                       W::Wall, W::Wall, W::Wall};
inline const std::array<FaceType, kNumFaces> kMixed{W::Periodic, W::Periodic, W::Wall,
                                                    W::Outflow,  W::Slip,     W::Inflow};
inline const std::array<FaceType, kNumFaces> kPeriodicOutflow{W::Periodic, W::Periodic, W::Periodic,
                                                              W::Periodic, W::Outflow,  W::Wall};

} // namespace cubefsi::test
