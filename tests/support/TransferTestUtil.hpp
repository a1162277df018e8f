// The particle <-> mesh transfer tests' set-up: 2D and 3D lattices with
// walls, periodic directions and a one-cube-wide periodic direction, probe
// particles on and next to cube faces, edges and corners, a mixed seeding
// with an affine reference map, field fills whose ghosts come from the
// geometry (layer 1 only, layer 2 NaN) or from a halo exchange, the owned
// entries of a field as one global array, and every deposit of one run.
#pragma once

#include "core/base/Comm.hpp"
#include "cube/CellLoops.hpp"
#include "cube/HaloExchanger.hpp"
#include "cube/Partition.hpp"
#include "particles/Seeding.hpp"
#include "particles/Shape.hpp"
#include "particles/Transfer.hpp"
#include "tests/support/ParticleTestUtil.hpp"

#include <catch2/catch.hpp>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace cubefsi::test {

inline constexpr Real kNaN = std::numeric_limits<Real>::quiet_NaN();

struct TransferCase {
    std::string name;
    CubeGrid grid;
};

// Binary-exact origins and cell sizes, so probe positions at cell centres and
// faces are exact in both the cube-local and the global coordinates.
inline std::vector<TransferCase> transferCases() {
    return {
        {"2D 3x2 N=8 walls",
         CubeGrid(2, Int3{3, 2, 1}, 8, Vec3(-0.5, 0.25, 0.0), 0.125, {false, false, false})},
        {"2D 2x3 N=4 periodic x",
         CubeGrid(2, Int3{2, 3, 1}, 4, Vec3(1.0, -0.5, 0.0), 0.25, {true, false, false})},
        {"2D 2x2 N=4 periodic xy",
         CubeGrid(2, Int3{2, 2, 1}, 4, Vec3(0.0, 0.0, 0.0), 0.5, {true, true, false})},
        {"3D 2x2x2 N=4 walls",
         CubeGrid(3, Int3{2, 2, 2}, 4, Vec3(-0.5, 0.25, 1.0), 0.125, {false, false, false})},
        {"3D 2x2x2 N=4 periodic y",
         CubeGrid(3, Int3{2, 2, 2}, 4, Vec3(0.5, -1.0, 0.0), 0.25, {false, true, false})},
        {"3D 1x2x2 N=4 periodic x",
         CubeGrid(3, Int3{1, 2, 2}, 4, Vec3(0.0, 0.0, -0.5), 0.25, {true, false, false})},
    };
}

inline CubeLayout layoutOf(const CubeGrid& grid) {
    return CubeLayout{grid.dimension(), grid.cellsPerCube(), 2};
}

inline Real cellVolume(const CubeGrid& grid) {
    return std::pow(grid.dx(), grid.dimension());
}

// Cube-local probe coordinates in cell units, per axis: on the cube's faces,
// a hair inside them, at cell centres and cell faces next to them, mid-cube.
inline std::vector<Real> probeOffsets(int n) {
    const Real rn = static_cast<Real>(n);
    return {0.0, 1e-13, 0.3, 0.5, 1.0, 0.5 * rn + 0.123, rn - 0.5, rn - 0.3, rn - 1e-13, rn};
}

// Adds the probe particles (body 3) to every owned cube; ids and volumes are
// functions of (cube, probe), so every partition builds the same particles.
inline void addProbes(ParticleContainer& particles, const CubeGrid& grid) {
    const int dim = grid.dimension();
    const std::vector<Real> s = probeOffsets(grid.cellsPerCube());
    const int m = static_cast<int>(s.size());
    const int mz = dim == 3 ? m : 1;
    for (int l = 0; l < particles.numSets(); ++l) {
        const int cube = particles.cube(l);
        const Vec3 lo = grid.cubeLo(cube);
        ParticleSet& set = particles.set(l);
        for (int k = 0; k < mz; ++k) {
            for (int j = 0; j < m; ++j) {
                for (int i = 0; i < m; ++i) {
                    Particle p;
                    p.body = 3;
                    p.id =
                        seedingId(3, static_cast<GlobalId>(cube) * 1000000 + i + m * (j + m * k));
                    p.x = Vec3(lo[0] + s[static_cast<std::size_t>(i)] * grid.dx(),
                               lo[1] + s[static_cast<std::size_t>(j)] * grid.dx(),
                               dim == 3 ? lo[2] + s[static_cast<std::size_t>(k)] * grid.dx() : 0.0);
                    p.X = p.x;
                    p.volume = test::payloadVolume(p.id) * cellVolume(grid) / 8.0;
                    set.push(p);
                }
            }
        }
        set.sortById();
    }
}

// Particles near walls and corners (a slab on the low x wall, a ball around
// the low corner region), the probes, random volumes.
inline void seedMixed(ParticleContainer& particles, const CubeGrid& grid, const Partition& part) {
    test::seedBallAndSlab(particles, grid, part, 0.35);
    for (int l = 0; l < particles.numSets(); ++l) {
        ParticleSet& s = particles.set(l);
        for (std::size_t p = 0; p < s.size(); ++p) {
            s.volume()[p] *= test::payloadVolume(s.ids()[p]);
        }
    }
    addProbes(particles, grid);
}

// The affine reference map the tests write: X = A x + b (X_z = 0 in 2D).
inline Mat3 affineA() {
    Mat3 a;
    a << 1.1, 0.2, -0.3, 0.05, 0.9, 0.1, -0.2, 0.15, 1.05;
    return a;
}
inline Vec3 affineB() {
    return Vec3(0.3, -0.7, 0.25);
}

inline void writeAffineMap(ParticleContainer& particles, int dim) {
    const Mat3 a = affineA();
    const Vec3 b = affineB();
    for (int l = 0; l < particles.numSets(); ++l) {
        ParticleSet& s = particles.set(l);
        for (std::size_t p = 0; p < s.size(); ++p) {
            const Vec3 X = a * s.position(p) + b;
            for (int c = 0; c < 3; ++c) {
                s.refMap(c)[p] = c < dim ? X[c] : 0.0;
            }
        }
    }
}

// ----------------------------------------------------------------- field fill

// Position of node (i, j, k) of a cube: the cell centre, or for faceAxis >= 0
// the cell's low face normal to faceAxis. Unwrapped (ghosts lie outside).
inline Vec3 nodePosition(const CubeGrid& grid, int cube, int faceAxis, int i, int j, int k) {
    const Vec3 lo = grid.cubeLo(cube);
    const int idx[3] = {i, j, k};
    Vec3 x = Vec3::Zero();
    for (int a = 0; a < grid.dimension(); ++a) {
        x[a] = lo[a] + grid.dx() * (idx[a] + (a == faceAxis ? 0.0 : 0.5));
    }
    return x;
}

using NodeFn = std::function<Real(const Vec3& x, int comp)>;

// Calls fn(l, i, j, k) for every node within `layers` ghost layers.
template <class Fn> void forNodes(const CubeLayout& layout, int numCubes, int layers, Fn&& fn) {
    const int gz = layout.dim == 3 ? layers : 0;
    const int nz = layout.nz();
    for (int l = 0; l < numCubes; ++l) {
        for (int k = -gz; k < nz + gz; ++k) {
            for (int j = -layers; j < layout.n + layers; ++j) {
                for (int i = -layers; i < layout.n + layers; ++i) {
                    fn(l, i, j, k);
                }
            }
        }
    }
}

// Component c of `field` lives at nodes of kind kinds[c] (kCellCentred or a
// face axis). Geometric fill: interior and ghost layer 1 from fn, layer 2 NaN.
inline void fillGeometric(Field& field, const CubeGrid& grid, const Partition& part,
                          const std::vector<int>& kinds, const NodeFn& fn) {
    field.fill(kNaN);
    forNodes(field.layout(), field.numCubes(), 1, [&](int l, int i, int j, int k) {
        const int cube = part.myCubes()[static_cast<std::size_t>(l)];
        for (int c = 0; c < field.numComponents(); ++c) {
            const int kind = kinds[static_cast<std::size_t>(c)];
            field.view(l, c)(i, j, k) = fn(nodePosition(grid, cube, kind, i, j, k), c);
        }
    });
}

// Exchange fill: interior from fn, ghost layer 1 by a width-1 exchange, the
// ghosts it leaves (beyond walls) from fn at their position, layer 2 NaN.
inline void fillByExchange(Field& field, const CubeGrid& grid, const Partition& part,
                           const Comm& comm, const std::vector<int>& kinds, const NodeFn& fn) {
    field.fill(kNaN);
    forNodes(field.layout(), field.numCubes(), 0, [&](int l, int i, int j, int k) {
        const int cube = part.myCubes()[static_cast<std::size_t>(l)];
        for (int c = 0; c < field.numComponents(); ++c) {
            const int kind = kinds[static_cast<std::size_t>(c)];
            field.view(l, c)(i, j, k) = fn(nodePosition(grid, cube, kind, i, j, k), c);
        }
    });
    HaloExchanger halo(grid, part, comm, field.layout(), 1);
    halo.exchange(field);
    forNodes(field.layout(), field.numCubes(), 1, [&](int l, int i, int j, int k) {
        const int cube = part.myCubes()[static_cast<std::size_t>(l)];
        for (int c = 0; c < field.numComponents(); ++c) {
            Real& v = field.view(l, c)(i, j, k);
            if (std::isnan(v)) {
                v = fn(nodePosition(grid, cube, kinds[static_cast<std::size_t>(c)], i, j, k), c);
            }
        }
    });
}

// ------------------------------------------------------- global arrays, reference

// Extent of the global array of one node kind: cells, or faces of family
// faceAxis (one more along a walled normal: both wall faces are faces).
inline Int3 globalExtent(const CubeGrid& grid, int faceAxis) {
    Int3 e = grid.globalCells();
    if (faceAxis >= 0 && !grid.periodic(faceAxis)) {
        e[static_cast<std::size_t>(faceAxis)] += 1;
    }
    return e;
}

inline std::size_t globalIndex(const Int3& e, const Int3& g) {
    return static_cast<std::size_t>(g[0]) +
           static_cast<std::size_t>(e[0]) *
               (static_cast<std::size_t>(g[1]) +
                static_cast<std::size_t>(e[1]) * static_cast<std::size_t>(g[2]));
}

// The owned entries of a field as one global array (ncomp values per node,
// node-major), identical on every rank; each node must be owned exactly once.
// Owned: interior, plus index N along a face family's walled normal in the
// cubes on the high wall. Collective.
inline std::vector<Real> gatherOwned(const Field& field, const CubeGrid& grid,
                                     const Partition& part, int faceAxis, const Comm& comm) {
    const CubeLayout& layout = field.layout();
    const int n = layout.n;
    const int ncomp = field.numComponents();
    const Int3 e = globalExtent(grid, faceAxis);
    std::vector<long long> idx;
    std::vector<Real> val;
    forEachOwnedCube(grid, part, [&](const OwnedCube& cube) {
        const Int3 origin = grid.cellOrigin(cube.id);
        int hi[3] = {n, n, layout.nz()};
        if (faceAxis >= 0 && cube.isBoundaryFace(2 * faceAxis + 1)) {
            hi[faceAxis] = n + 1;
        }
        for (int k = 0; k < hi[2]; ++k) {
            for (int j = 0; j < hi[1]; ++j) {
                for (int i = 0; i < hi[0]; ++i) {
                    idx.push_back(static_cast<long long>(
                        globalIndex(e, Int3{origin[0] + i, origin[1] + j, origin[2] + k})));
                    for (int c = 0; c < ncomp; ++c) {
                        val.push_back(field.view(cube.local, c)(i, j, k));
                    }
                }
            }
        }
    });
    const std::vector<long long> allIdx = test::allGatherv(idx, MPI_LONG_LONG, comm);
    const std::vector<Real> allVal = test::allGatherv(val, MPI_DOUBLE, comm);
    const std::size_t nodes = static_cast<std::size_t>(e[0]) * e[1] * e[2];
    std::vector<Real> global(nodes * static_cast<std::size_t>(ncomp), kNaN);
    std::vector<int> hits(nodes, 0);
    const auto outside = std::count_if(allIdx.begin(), allIdx.end(), [&](long long g) {
        return g < 0 || static_cast<std::size_t>(g) >= nodes;
    });
    REQUIRE(outside == 0);
    for (std::size_t q = 0; q < allIdx.size(); ++q) {
        const auto g = static_cast<std::size_t>(allIdx[q]);
        ++hits[g];
        for (int c = 0; c < ncomp; ++c) {
            global[g * static_cast<std::size_t>(ncomp) + static_cast<std::size_t>(c)] =
                allVal[q * static_cast<std::size_t>(ncomp) + static_cast<std::size_t>(c)];
        }
    }
    REQUIRE(std::count(hits.begin(), hits.end(), 1) == static_cast<std::ptrdiff_t>(nodes));
    return global;
}

// Every deposit of one run: cells and each face family, weight and (X, x).
struct Deposits {
    std::vector<Field> weight; // [0] cells, [1 + a] faces of family a
    std::vector<Field> values;
};

inline Deposits depositAll(ParticleTransfer& transfer, const ParticleContainer& particles,
                           const CubeGrid& grid, const Partition& part, HaloExchanger& halo,
                           bool checkLayer2) {
    const int dim = grid.dimension();
    const CubeLayout layout = layoutOf(grid);
    ParticleColumns q(particles);
    q.addReferenceMap(dim);
    q.addPositions(dim);
    Deposits d;
    for (int kind = 0; kind <= dim; ++kind) {
        d.weight.emplace_back("w", layout, part.numMyCubes(), 1);
        d.values.emplace_back("q", layout, part.numMyCubes(), 2 * dim);
    }
    std::vector<DepositFields> targets;
    for (int kind = 0; kind <= dim; ++kind) {
        const int faceAxis = kind - 1;
        Field& w = d.weight[static_cast<std::size_t>(kind)];
        Field& v = d.values[static_cast<std::size_t>(kind)];
        // Stale data must not survive: the deposit zeroes its targets.
        w.fill(kNaN);
        v.fill(kNaN);
        if (faceAxis == kCellCentred) {
            transfer.depositToCells(particles, q, w, v);
        } else {
            transfer.depositToFaces(faceAxis, particles, q, w, v);
        }
        if (checkLayer2) {
            // Support one cell each side: nothing reaches ghost layer 2.
            long long bad = 0;
            for (const Field* f : {&w, &v}) {
                forNodes(layout, part.numMyCubes(), 2, [&](int l, int i, int j, int k) {
                    const int n = layout.n;
                    auto outer = [&](int x) { return x < -1 || x > n; };
                    if (outer(i) || outer(j) || (dim == 3 && outer(k))) {
                        for (int c = 0; c < f->numComponents(); ++c) {
                            bad += f->view(l, c)(i, j, k) != 0.0 ? 1 : 0;
                        }
                    }
                });
            }
            CHECK(bad == 0);
        }
        targets.push_back(DepositFields{&w, &v, faceAxis});
    }
    transfer.completeDeposits(halo, targets);
    return d;
}

} // namespace cubefsi::test
