// Particle <-> mesh transfer on any rank count, on 2D and 3D lattices with
// walls, periodic directions and a one-cube-wide periodic direction.
// - Interpolation (cell kernel, face-velocity kernel, masked kernel with an
//   all-valid mask) reproduces constants exactly and linear fields to
//   round-off at probe particles on and next to cube faces, edges and corners
//   and at seeded particles; ghosts come either from the geometry (layer 1
//   only, layer 2 NaN, so a read beyond layer 1 shows) or from a halo
//   exchange plus the geometry beyond walls.
// - The solid-weighted face interpolation is the plain one without solid,
//   gives a constant bitwise whatever the solid fraction, and moves a
//   particle just inside a solid surface with the solid (within the floor
//   weight) where the plain one blends in the fluid.
// - Masked interpolation: a constant field comes out as the constant wherever
//   a valid cell of positive weight is in the stencil, 0 elsewhere, and the
//   flagged count equals a brute-force count.
// - Deposits to cells and to every face family, completed in one call, equal a
//   global mirror-image reference (tent weights on the global lattice, wrapped
//   in periodic directions, mirrored at walls) entry by entry; weight and
//   value sums equal the particle sums (relative 1e-14); every ghost is zero
//   afterwards (except the owned high-wall faces); the local deposit never
//   writes ghost layer 2; X / W = A x_bar + b for an affine reference map.
// - Explicit numbers for particles beyond a wall and across a cube face (edge
//   and corner ghosts), also for a wall face reached across a cube edge.
// - A full box gives phi = 1 in every cell and on every interior face and 1/2
//   on wall faces; a block aligned with cell faces gives the exact two-cell
//   step (0.125, 0.875 per axis) and a one-face step on faces.
// - The deposited fields and an interpolation of them are bitwise identical
//   on the METIS, round-robin and all-on-rank-0 partitions.
#include "core/base/Comm.hpp"
#include "cube/HaloExchanger.hpp"
#include "cube/Partition.hpp"
#include "particles/Migration.hpp"
#include "particles/Seeding.hpp"
#include "particles/Shape.hpp"
#include "particles/Transfer.hpp"
#include "particles/TransferWeights.hpp"
#include "tests/support/ParticleTestUtil.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

using namespace cubefsi;

namespace {

constexpr Real kNaN = std::numeric_limits<Real>::quiet_NaN();

struct TransferCase {
    std::string name;
    CubeGrid grid;
};

// Binary-exact origins and cell sizes, so probe positions at cell centres and
// faces are exact in both the cube-local and the global coordinates.
std::vector<TransferCase> transferCases() {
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

CubeLayout layoutOf(const CubeGrid& grid) {
    return CubeLayout{grid.dimension(), grid.cellsPerCube(), 2};
}

Real cellVolume(const CubeGrid& grid) {
    return std::pow(grid.dx(), grid.dimension());
}

// Cube-local probe coordinates in cell units, per axis: on the cube's faces,
// a hair inside them, at cell centres and cell faces next to them, mid-cube.
std::vector<Real> probeOffsets(int n) {
    const Real rn = static_cast<Real>(n);
    return {0.0, 1e-13, 0.3, 0.5, 1.0, 0.5 * rn + 0.123, rn - 0.5, rn - 0.3, rn - 1e-13, rn};
}

// Adds the probe particles (body 3) to every owned cube; ids and volumes are
// functions of (cube, probe), so every partition builds the same particles.
void addProbes(ParticleContainer& particles, const CubeGrid& grid) {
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
void seedMixed(ParticleContainer& particles, const CubeGrid& grid, const Partition& part) {
    const int dim = grid.dimension();
    const Vec3 lo = grid.lo();
    const Vec3 hi = grid.hi();
    Vec3 center = lo + 0.35 * (hi - lo);
    Real radius = std::numeric_limits<Real>::infinity();
    for (int a = 0; a < dim; ++a) {
        radius = std::min(radius, 0.3 * (hi[a] - lo[a]));
    }
    if (dim == 2) {
        center[2] = 0.0;
    }
    seedBody(particles, grid, part, Shape::sphere(center, radius), 0, {2, 2, 2}, Vec3::Zero());
    seedBody(particles, grid, part, Shape::slab(0, lo[0], lo[0] + 0.15 * (hi[0] - lo[0])), 1,
             {2, 2, 2}, Vec3::Zero());
    for (int l = 0; l < particles.numSets(); ++l) {
        ParticleSet& s = particles.set(l);
        for (std::size_t p = 0; p < s.size(); ++p) {
            s.volume()[p] *= test::payloadVolume(s.ids()[p]);
        }
    }
    addProbes(particles, grid);
}

// The affine reference map the tests write: X = A x + b (X_z = 0 in 2D).
Mat3 affineA() {
    Mat3 a;
    a << 1.1, 0.2, -0.3, 0.05, 0.9, 0.1, -0.2, 0.15, 1.05;
    return a;
}
Vec3 affineB() {
    return Vec3(0.3, -0.7, 0.25);
}

void writeAffineMap(ParticleContainer& particles, int dim) {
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
Vec3 nodePosition(const CubeGrid& grid, int cube, int faceAxis, int i, int j, int k) {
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
void fillGeometric(Field& field, const CubeGrid& grid, const Partition& part,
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
void fillByExchange(Field& field, const CubeGrid& grid, const Partition& part, const Comm& comm,
                    const std::vector<int>& kinds, const NodeFn& fn) {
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
Int3 globalExtent(const CubeGrid& grid, int faceAxis) {
    Int3 e = grid.globalCells();
    if (faceAxis >= 0 && !grid.periodic(faceAxis)) {
        e[static_cast<std::size_t>(faceAxis)] += 1;
    }
    return e;
}

std::size_t globalIndex(const Int3& e, const Int3& g) {
    return static_cast<std::size_t>(g[0]) +
           static_cast<std::size_t>(e[0]) *
               (static_cast<std::size_t>(g[1]) +
                static_cast<std::size_t>(e[1]) * static_cast<std::size_t>(g[2]));
}

// The owned entries of a field as one global array (ncomp values per node,
// node-major), identical on every rank; each node must be owned exactly once.
// Owned: interior, plus index N along a face family's walled normal in the
// cubes on the high wall. Collective.
std::vector<Real> gatherOwned(const Field& field, const CubeGrid& grid, const Partition& part,
                              int faceAxis, const Comm& comm) {
    const CubeLayout& layout = field.layout();
    const int n = layout.n;
    const int ncomp = field.numComponents();
    const Int3 e = globalExtent(grid, faceAxis);
    std::vector<long long> idx;
    std::vector<Real> val;
    for (int l = 0; l < part.numMyCubes(); ++l) {
        const int cube = part.myCubes()[static_cast<std::size_t>(l)];
        const Int3 origin = grid.cellOrigin(cube);
        int hi[3] = {n, n, layout.nz()};
        if (faceAxis >= 0 && grid.isBoundaryFace(cube, 2 * faceAxis + 1)) {
            hi[faceAxis] = n + 1;
        }
        for (int k = 0; k < hi[2]; ++k) {
            for (int j = 0; j < hi[1]; ++j) {
                for (int i = 0; i < hi[0]; ++i) {
                    idx.push_back(static_cast<long long>(
                        globalIndex(e, Int3{origin[0] + i, origin[1] + j, origin[2] + k})));
                    for (int c = 0; c < ncomp; ++c) {
                        val.push_back(field.view(l, c)(i, j, k));
                    }
                }
            }
        }
    }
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

// The global nodes (index, weight) a particle coordinate reaches along one
// axis, from max(0, 1 - |t - m|) on the global lattice, wrapped periodically
// or mirrored at walls (cells) / kept on [0, G] (faces along their normal).
std::vector<std::pair<int, Real>> globalAxisWeights(const CubeGrid& grid, int axis, int faceAxis,
                                                    Real x) {
    const int G = grid.globalCells()[static_cast<std::size_t>(axis)];
    const bool face = axis == faceAxis;
    const Real t = (x - grid.lo()[axis]) / grid.dx() - (face ? 0.0 : 0.5);
    std::vector<std::pair<int, Real>> out;
    const int first = static_cast<int>(std::floor(t)) - 1;
    for (int m = first; m <= first + 3; ++m) {
        const Real w = 1.0 - std::abs(t - m);
        if (w <= 0.0) {
            continue;
        }
        int g = m;
        if (grid.periodic(axis)) {
            g = ((m % G) + G) % G;
        } else if (face) {
            if (m < 0 || m > G) {
                throw std::logic_error("reference: a face node outside [0, G] has weight");
            }
        } else if (m < 0) {
            g = -1 - m;
        } else if (m >= G) {
            g = 2 * G - 1 - m;
        }
        out.emplace_back(g, w);
    }
    return out;
}

// Reference deposit: per node (1 + nq) values: sum V w and sum V w q_c, with
// q = (X, x) over the first dim axes. Every rank gets the whole array. Collective.
std::vector<Real> referenceDeposit(const ParticleContainer& particles, const CubeGrid& grid,
                                   int faceAxis, const Comm& comm) {
    const int dim = grid.dimension();
    const int per = 1 + 2 * dim;
    const Int3 e = globalExtent(grid, faceAxis);
    std::vector<Real> ref(
        static_cast<std::size_t>(e[0]) * e[1] * e[2] * static_cast<std::size_t>(per), 0.0);
    for (int l = 0; l < particles.numSets(); ++l) {
        const ParticleSet& s = particles.set(l);
        for (std::size_t p = 0; p < s.size(); ++p) {
            std::vector<std::pair<int, Real>> w[3];
            for (int a = 0; a < 3; ++a) {
                w[a] = a < dim ? globalAxisWeights(grid, a, faceAxis, s.x(a)[p])
                               : std::vector<std::pair<int, Real>>{{0, 1.0}};
            }
            for (const auto& [gz, wz] : w[2]) {
                for (const auto& [gy, wy] : w[1]) {
                    for (const auto& [gx, wx] : w[0]) {
                        const Real vw = s.volume()[p] * wx * wy * wz;
                        Real* r = ref.data() +
                                  globalIndex(e, Int3{gx, gy, gz}) * static_cast<std::size_t>(per);
                        r[0] += vw;
                        for (int a = 0; a < dim; ++a) {
                            r[1 + a] += vw * s.refMap(a)[p];
                            r[1 + dim + a] += vw * s.x(a)[p];
                        }
                    }
                }
            }
        }
    }
    std::vector<Real> sum(ref.size(), 0.0);
    MPI_Allreduce(ref.data(), sum.data(), static_cast<int>(ref.size()), MPI_DOUBLE, MPI_SUM,
                  comm.raw());
    return sum;
}

// Compensated sum in long double: the test's own summation error stays far
// below the deposit's.
long double accurateSum(const std::vector<Real>& v, std::size_t stride, std::size_t offset) {
    long double sum = 0.0L;
    long double c = 0.0L;
    for (std::size_t q = offset; q < v.size(); q += stride) {
        const long double y = static_cast<long double>(v[q]) - c;
        const long double t = sum + y;
        c = (t - sum) - y;
        sum = t;
    }
    return sum;
}

// Particle sums: sum V, sum V |q| and sum V q per q = (X, x) component.
struct ParticleSums {
    long double volume = 0.0L;
    std::vector<long double> q;
    std::vector<long double> absQ;
};

ParticleSums particleSums(const ParticleContainer& particles, int dim, const Comm& comm) {
    std::vector<Real> local(static_cast<std::size_t>(1 + 4 * dim), 0.0);
    ParticleSums s;
    // Per-rank long double sums reduced as doubles: plenty for 1e-14.
    std::vector<long double> acc(local.size(), 0.0L);
    for (int l = 0; l < particles.numSets(); ++l) {
        const ParticleSet& set = particles.set(l);
        for (std::size_t p = 0; p < set.size(); ++p) {
            const long double vol = set.volume()[p];
            acc[0] += vol;
            for (int a = 0; a < dim; ++a) {
                const long double qs[2] = {set.refMap(a)[p], set.x(a)[p]};
                for (int h = 0; h < 2; ++h) {
                    const auto c = static_cast<std::size_t>(h * dim + a);
                    acc[1 + c] += vol * qs[h];
                    acc[1 + 2 * static_cast<std::size_t>(dim) + c] += vol * std::abs(qs[h]);
                }
            }
        }
    }
    for (std::size_t c = 0; c < acc.size(); ++c) {
        local[c] = static_cast<Real>(acc[c]);
    }
    std::vector<Real> global(local.size(), 0.0);
    MPI_Allreduce(local.data(), global.data(), static_cast<int>(local.size()), MPI_DOUBLE, MPI_SUM,
                  comm.raw());
    s.volume = global[0];
    for (int c = 0; c < 2 * dim; ++c) {
        s.q.push_back(global[static_cast<std::size_t>(1 + c)]);
        s.absQ.push_back(global[static_cast<std::size_t>(1 + 2 * dim + c)]);
    }
    return s;
}

// Every deposit of one run: cells and each face family, weight and (X, x).
struct Deposits {
    std::vector<Field> weight; // [0] cells, [1 + a] faces of family a
    std::vector<Field> values;
};

Deposits depositAll(ParticleTransfer& transfer, const ParticleContainer& particles,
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

// Ghost entries that are not zero after completion (the owned high-wall
// faces excepted).
long long nonZeroGhosts(const Field& f, const CubeGrid& grid, const Partition& part, int faceAxis) {
    const CubeLayout& layout = f.layout();
    const int n = layout.n;
    long long bad = 0;
    forNodes(layout, f.numCubes(), layout.ghost, [&](int l, int i, int j, int k) {
        const int cube = part.myCubes()[static_cast<std::size_t>(l)];
        const int idx[3] = {i, j, k};
        bool interior = true;
        for (int a = 0; a < layout.dim; ++a) {
            int hi = n;
            if (a == faceAxis && grid.isBoundaryFace(cube, 2 * a + 1)) {
                hi = n + 1;
            }
            interior = interior && idx[a] >= 0 && idx[a] < hi;
        }
        if (!interior) {
            for (int c = 0; c < f.numComponents(); ++c) {
                bad += f.view(l, c)(i, j, k) != 0.0 ? 1 : 0;
            }
        }
    });
    return bad;
}

} // namespace

TEST_CASE("floorToInt is std::floor on the stencils' range") {
    // The stencils see t in [-1/2, n]: negative fractions, integers (a
    // particle on a node), the next double below an integer.
    for (const double t : {-0.5, -0.25, -1e-300, -0.0, 0.0, 1e-300, 0.5, 1.0, std::nextafter(1.0, 0.0),
                           std::nextafter(1.0, 2.0), 15.999999999, 16.0, 63.5, 64.0}) {
        INFO("t = " << t);
        CHECK(floorToInt(t) == static_cast<int>(std::floor(t)));
    }
}

TEST_CASE("Interpolation reproduces constant and linear fields") {
    const Comm comm;
    for (const TransferCase& tc : transferCases()) {
        INFO(tc.name << " on " << comm.size() << " ranks");
        const CubeGrid& grid = tc.grid;
        const int dim = grid.dimension();
        const Partition part = Partition::build(grid, comm);
        ParticleContainer particles(part);
        // ppc 3: points at 1/6, 1/2, 5/6 of every cell, and the probes.
        seedBody(particles, grid, part,
                 Shape::box(grid.lo() - Vec3::Ones(), grid.hi() + Vec3::Ones()), 0, {3, 3, 3},
                 Vec3::Zero());
        addProbes(particles, grid);
        REQUIRE(particles.globalCount(comm) > 500);
        ParticleTransfer transfer(grid, part);
        const CubeLayout layout = layoutOf(grid);

        const Vec3 gradient[3] = {Vec3(0.7, -1.3, 0.45), Vec3(-0.25, 0.6, 1.7),
                                  Vec3(1.9, 0.35, -0.8)};
        const Real offset[3] = {0.3, -2.0, 5.5};
        const Real constant[3] = {2.75, -0.1, 7.0};
        for (int variant = 0; variant < 2; ++variant) {
            const bool exchanged = variant == 1;
            INFO((exchanged ? "ghosts by exchange" : "ghosts from geometry"));
            // Through an exchange, a periodic direction wraps: keep the
            // linear field constant along it.
            Vec3 mask = Vec3::Ones();
            for (int a = 0; a < 3; ++a) {
                if (exchanged && grid.periodic(a)) {
                    mask[a] = 0.0;
                }
            }
            const NodeFn linear = [&](const Vec3& x, int c) {
                return offset[c] + gradient[c].cwiseProduct(mask).dot(x);
            };
            const NodeFn constants = [&](const Vec3&, int c) { return constant[c]; };
            auto fill = [&](Field& f, const std::vector<int>& kinds, const NodeFn& fn) {
                if (exchanged) {
                    fillByExchange(f, grid, part, comm, kinds, fn);
                } else {
                    fillGeometric(f, grid, part, kinds, fn);
                }
            };

            Real constError = 0.0;
            Real linearError = 0.0;
            ParticleValues out;
            ParticleValues outMasked;
            for (int kernel = 0; kernel < 2; ++kernel) {
                const bool faces = kernel == 1;
                std::vector<int> kinds;
                for (int c = 0; c < dim; ++c) {
                    kinds.push_back(faces ? c : kCellCentred);
                }
                Field f("f", layout, part.numMyCubes(), dim);
                for (int fn = 0; fn < 2; ++fn) {
                    const NodeFn& value = fn == 0 ? constants : linear;
                    fill(f, kinds, value);
                    if (faces) {
                        transfer.interpolateFaceVelocity(f, particles, out);
                    } else {
                        transfer.interpolateCells(f, particles, out);
                        // An all-valid mask is the plain kernel again.
                        Field ones("mask", layout, part.numMyCubes(), 1);
                        fillGeometric(ones, grid, part, {kCellCentred},
                                      [](const Vec3&, int) { return 1.0; });
                        CHECK(transfer.interpolateCellsMasked(f, ones, particles, outMasked) == 0);
                    }
                    REQUIRE(out.numComponents() == dim);
                    for (int l = 0; l < particles.numSets(); ++l) {
                        const ParticleSet& s = particles.set(l);
                        for (int c = 0; c < dim; ++c) {
                            for (std::size_t p = 0; p < s.size(); ++p) {
                                const Real expect = value(s.position(p), c);
                                Real err = std::abs(out.values(l, c)[p] - expect) /
                                           (1.0 + std::abs(expect));
                                if (!faces) {
                                    err =
                                        std::max(err, std::abs(outMasked.values(l, c)[p] - expect) /
                                                          (1.0 + std::abs(expect)));
                                }
                                if (std::isnan(err)) {
                                    err = 1.0;
                                }
                                Real& worst = fn == 0 ? constError : linearError;
                                worst = std::max(worst, err);
                            }
                        }
                    }
                }
            }
            CHECK(comm.max(constError) <= 1e-15);
            CHECK(comm.max(linearError) <= 1e-13);
        }
    }
}

TEST_CASE("The solid-weighted face interpolation: plain without solid, the solid side at a surface") {
    const Comm comm;
    for (const TransferCase& tc : transferCases()) {
        INFO(tc.name << " on " << comm.size() << " ranks");
        const CubeGrid& grid = tc.grid;
        const int dim = grid.dimension();
        const Real h = grid.dx();
        const Partition part = Partition::build(grid, comm);
        ParticleContainer particles(part);
        seedBody(particles, grid, part, Shape::box(grid.lo() - Vec3::Ones(), grid.hi() + Vec3::Ones()), 0,
                 {3, 3, 3}, Vec3::Zero());
        addProbes(particles, grid);
        ParticleTransfer transfer(grid, part);
        const CubeLayout layout = layoutOf(grid);
        std::vector<int> faces;
        for (int c = 0; c < dim; ++c) {
            faces.push_back(c);
        }
        Field v("v", layout, part.numMyCubes(), dim);
        Field phi("phi", layout, part.numMyCubes(), 1);
        ParticleValues plain;
        ParticleValues weighted;
        const auto worst = [&](auto&& error) {
            Real e = 0.0;
            for (int l = 0; l < particles.numSets(); ++l) {
                for (int c = 0; c < dim; ++c) {
                    for (std::size_t p = 0; p < particles.set(l).size(); ++p) {
                        const Real x = error(l, c, p);
                        e = std::max(e, std::isnan(x) ? 1.0 : x);
                    }
                }
            }
            return comm.max(e);
        };

        // No solid anywhere: the plain interpolation, to round-off.
        fillGeometric(v, grid, part, faces, [](const Vec3& x, int c) { return 0.3 + (c + 1) * x[0] - 0.7 * x[1]; });
        fillGeometric(phi, grid, part, {kCellCentred}, [](const Vec3&, int) { return 0.0; });
        transfer.interpolateFaceVelocity(v, particles, plain);
        transfer.interpolateFaceVelocitySolidWeighted(v, phi, particles, weighted);
        CHECK(worst([&](int l, int c, std::size_t p) {
                  return std::abs(weighted.values(l, c)[p] - plain.values(l, c)[p]);
              }) <= 1e-13);

        // A constant whatever phi is: bitwise.
        fillGeometric(v, grid, part, faces, [](const Vec3&, int c) { return 1.25 - c; });
        fillGeometric(phi, grid, part, {kCellCentred},
                      [](const Vec3& x, int) { return 0.5 + 0.5 * std::sin(17.0 * x[0] + 5.0 * x[1]); });
        transfer.interpolateFaceVelocitySolidWeighted(v, phi, particles, weighted);
        CHECK(worst([&](int l, int c, std::size_t p) { return std::abs(weighted.values(l, c)[p] - (1.25 - c)); }) ==
              0.0);

        // Solid (phi = 1, velocity 1) below the cell face x = xs, fluid
        // (phi = 0, velocity 0) above. The tangential component of a particle
        // within half a cell below xs blends a solid and a fluid cell row:
        // plainly (down to 1/2 at xs - h / 2); weighted, within the floor of 1.
        const Real xs = grid.lo()[0] + h * std::floor(0.5 * (grid.hi()[0] - grid.lo()[0]) / h);
        fillGeometric(v, grid, part, faces, [&](const Vec3& x, int) { return x[0] < xs ? 1.0 : 0.0; });
        fillGeometric(phi, grid, part, {kCellCentred}, [&](const Vec3& x, int) { return x[0] < xs ? 1.0 : 0.0; });
        transfer.interpolateFaceVelocity(v, particles, plain);
        transfer.interpolateFaceVelocitySolidWeighted(v, phi, particles, weighted);
        long long surface = 0;
        Real plainLowest = 1.0;
        Real weightedLowest = 1.0;
        for (int l = 0; l < particles.numSets(); ++l) {
            const ParticleSet& set = particles.set(l);
            for (std::size_t p = 0; p < set.size(); ++p) {
                const Real x = set.x(0)[p];
                if (x >= xs - 0.5 * h && x < xs) {
                    ++surface;
                    plainLowest = std::min(plainLowest, plain.values(l, 1)[p]);
                    weightedLowest = std::min(weightedLowest, weighted.values(l, 1)[p]);
                }
            }
        }
        REQUIRE(comm.sum(surface) > 0);
        INFO("tangential velocity of the surface particles: plain >= " << -comm.max(-plainLowest)
                                                                          << ", weighted >= " << -comm.max(-weightedLowest));
        CHECK(-comm.max(-plainLowest) < 0.7); // 2/3 at a particle a sixth of a cell below xs
        CHECK(-comm.max(-weightedLowest) >= 1.0 - 1.01 * ParticleTransfer::kSolidFaceFloor);
    }
}

TEST_CASE("Masked interpolation uses the valid cells only") {
    const Comm comm;
    for (const TransferCase& tc : transferCases()) {
        INFO(tc.name << " on " << comm.size() << " ranks");
        const CubeGrid& grid = tc.grid;
        const int dim = grid.dimension();
        const Partition part = Partition::build(grid, comm);
        ParticleContainer particles(part);
        // ppc 2 and the probes: positions exact, so "weight > 0" is unambiguous.
        seedBody(particles, grid, part,
                 Shape::box(grid.lo() - Vec3::Ones(), grid.hi() + Vec3::Ones()), 0, {2, 2, 2},
                 Vec3::Zero());
        addProbes(particles, grid);
        ParticleTransfer transfer(grid, part);
        const CubeLayout layout = layoutOf(grid);
        const Int3 cells = grid.globalCells();

        // About 40 % of the cells valid, a function of the global cell index
        // (wrapped in periodic directions, raw beyond walls).
        auto globalCell = [&](const Vec3& x) {
            Int3 g{0, 0, 0};
            for (int a = 0; a < dim; ++a) {
                g[static_cast<std::size_t>(a)] =
                    static_cast<int>(std::floor((x[a] - grid.lo()[a]) / grid.dx()));
            }
            return g;
        };
        auto valid = [&](Int3 g) {
            for (int a = 0; a < dim; ++a) {
                const auto ua = static_cast<std::size_t>(a);
                if (grid.periodic(a)) {
                    g[ua] = ((g[ua] % cells[ua]) + cells[ua]) % cells[ua];
                }
            }
            const std::uint64_t h = test::mix(static_cast<std::uint64_t>(
                static_cast<std::int64_t>(g[0]) +
                1000 * (static_cast<std::int64_t>(g[1]) + 1000 * g[2]) + 7));
            return h % 5 < 2;
        };
        Field mask("mask", layout, part.numMyCubes(), 1);
        fillByExchange(mask, grid, part, comm, {kCellCentred},
                       [&](const Vec3& x, int) { return valid(globalCell(x)) ? 1.0 : 0.0; });
        Field f("f", layout, part.numMyCubes(), 2);
        const Real constant[2] = {1.5, -3.25};
        fillGeometric(f, grid, part, {kCellCentred, kCellCentred},
                      [&](const Vec3&, int c) { return constant[c]; });

        ParticleValues out;
        const long long flagged = transfer.interpolateCellsMasked(f, mask, particles, out);
        long long expectFlagged = 0;
        long long bad = 0;
        for (int l = 0; l < particles.numSets(); ++l) {
            const ParticleSet& s = particles.set(l);
            for (std::size_t p = 0; p < s.size(); ++p) {
                // Brute force: any valid global cell of positive weight.
                std::vector<std::pair<int, Real>> w[3];
                for (int a = 0; a < 3; ++a) {
                    w[a].clear();
                    if (a >= dim) {
                        w[a].emplace_back(0, 1.0);
                        continue;
                    }
                    const Real t = (s.x(a)[p] - grid.lo()[a]) / grid.dx() - 0.5;
                    const int first = static_cast<int>(std::floor(t)) - 1;
                    for (int m = first; m <= first + 3; ++m) {
                        if (1.0 - std::abs(t - m) > 0.0) {
                            w[a].emplace_back(m, 1.0);
                        }
                    }
                }
                bool any = false;
                for (const auto& z : w[2]) {
                    for (const auto& y : w[1]) {
                        for (const auto& x : w[0]) {
                            any = any || valid(Int3{x.first, y.first, z.first});
                        }
                    }
                }
                expectFlagged += any ? 0 : 1;
                for (int c = 0; c < 2; ++c) {
                    const Real expect = any ? constant[c] : 0.0;
                    bad += out.values(l, c)[p] == expect ? 0 : 1;
                }
            }
        }
        CHECK(comm.sum(bad) == 0);
        CHECK(comm.sum(flagged) == comm.sum(expectFlagged));
        CHECK(comm.sum(expectFlagged) > 0);
        CHECK(comm.sum(expectFlagged) < particles.globalCount(comm));
    }
}

TEST_CASE("Deposits to cells and faces match the mirror-image reference and conserve") {
    const Comm comm;
    for (const TransferCase& tc : transferCases()) {
        INFO(tc.name << " on " << comm.size() << " ranks");
        const CubeGrid& grid = tc.grid;
        const int dim = grid.dimension();
        const Partition part = Partition::build(grid, comm);
        ParticleContainer particles(part);
        seedMixed(particles, grid, part);
        writeAffineMap(particles, dim);
        ParticleTransfer transfer(grid, part);
        HaloExchanger halo(grid, part, comm, layoutOf(grid), 2);
        const ParticleSums sums = particleSums(particles, dim, comm);
        REQUIRE(sums.volume > 0.0L);

        // Twice: the second run reuses the transfer's scratch fields.
        for (int run = 0; run < 2; ++run) {
            const Deposits d = depositAll(transfer, particles, grid, part, halo, run == 0);
            for (int kind = 0; kind <= dim; ++kind) {
                const int faceAxis = kind - 1;
                INFO("node kind " << (faceAxis == kCellCentred
                                          ? std::string("cells")
                                          : "faces " + std::to_string(faceAxis)));
                const Field& wf = d.weight[static_cast<std::size_t>(kind)];
                const Field& vf = d.values[static_cast<std::size_t>(kind)];
                CHECK(comm.sum(nonZeroGhosts(wf, grid, part, faceAxis) +
                               nonZeroGhosts(vf, grid, part, faceAxis)) == 0);
                const std::vector<Real> w = gatherOwned(wf, grid, part, faceAxis, comm);
                const std::vector<Real> v = gatherOwned(vf, grid, part, faceAxis, comm);
                const std::vector<Real> ref = referenceDeposit(particles, grid, faceAxis, comm);
                const std::size_t per = static_cast<std::size_t>(1 + 2 * dim);
                const std::size_t nodes = w.size();
                REQUIRE(ref.size() == nodes * per);

                // Conservation: weights and weighted values over all owned nodes.
                const long double wSum = accurateSum(w, 1, 0);
                CHECK(std::abs(static_cast<double>((wSum - sums.volume) / sums.volume)) <= 1e-14);
                for (int c = 0; c < 2 * dim; ++c) {
                    const long double qSum = accurateSum(v, static_cast<std::size_t>(2 * dim),
                                                         static_cast<std::size_t>(c));
                    const long double scale = sums.absQ[static_cast<std::size_t>(c)];
                    CHECK(std::abs(static_cast<double>(
                              (qSum - sums.q[static_cast<std::size_t>(c)]) / scale)) <= 1e-14);
                }

                // Entry by entry against the reference.
                Real wMax = 0.0;
                Real vMax = 0.0;
                for (std::size_t g = 0; g < nodes; ++g) {
                    wMax = std::max(wMax, std::abs(ref[g * per]));
                    for (std::size_t c = 1; c < per; ++c) {
                        vMax = std::max(vMax, std::abs(ref[g * per + c]));
                    }
                }
                Real wErr = 0.0;
                Real vErr = 0.0;
                Real affineErr = 0.0;
                const Mat3 A = affineA();
                const Vec3 b = affineB();
                for (std::size_t g = 0; g < nodes; ++g) {
                    wErr = std::max(wErr, std::abs(w[g] - ref[g * per]) / wMax);
                    for (std::size_t c = 1; c < per; ++c) {
                        vErr = std::max(
                            vErr, std::abs(v[g * (per - 1) + c - 1] - ref[g * per + c]) / vMax);
                    }
                    if (w[g] > 0.0) {
                        Vec3 xBar = Vec3::Zero();
                        for (int a = 0; a < dim; ++a) {
                            xBar[a] = v[g * (per - 1) + static_cast<std::size_t>(dim + a)] / w[g];
                        }
                        const Vec3 X = A * xBar + b;
                        for (int a = 0; a < dim; ++a) {
                            const Real Xc = v[g * (per - 1) + static_cast<std::size_t>(a)] / w[g];
                            affineErr =
                                std::max(affineErr, std::abs(Xc - X[a]) / (1.0 + std::abs(X[a])));
                        }
                    }
                }
                CHECK(wErr <= 1e-13);
                CHECK(vErr <= 1e-13);
                CHECK(affineErr <= 1e-13);
            }
        }
    }
}

TEST_CASE("Deposits beyond a wall and across a cube face land in the right cells and faces") {
    const Comm comm;
    // 2D: 2x2 cubes of 4 cells, walls everywhere; unit cells at the origin.
    {
        const CubeGrid grid(2, Int3{2, 2, 1}, 4, Vec3::Zero(), 1.0, {false, false, false});
        const Partition part = Partition::build(grid, comm);
        ParticleContainer particles(part);
        // Cube 0 near its x_lo wall and its y_hi cube face; cube 1 (x_hi wall)
        // near its high x wall and its y_hi cube face.
        const Vec3 at[2] = {Vec3(0.2, 3.8, 0.0), Vec3(7.8, 3.8, 0.0)};
        for (int q = 0; q < 2; ++q) {
            if (part.isMine(q)) {
                Particle p;
                p.id = q;
                p.x = at[q];
                p.X = p.x;
                p.volume = 1.0;
                particles.set(part.localIndex(q)).push(p);
            }
        }
        ParticleTransfer transfer(grid, part);
        HaloExchanger halo(grid, part, comm, layoutOf(grid), 2);
        const CubeLayout layout = layoutOf(grid);
        Field cells("w", layout, part.numMyCubes(), 1);
        Field facesX("wx", layout, part.numMyCubes(), 1);
        transfer.depositToCells(particles, cells);
        transfer.depositToFaces(0, particles, facesX);
        transfer.completeDeposits(halo, {DepositFields{&cells, nullptr, kCellCentred},
                                         DepositFields{&facesX, nullptr, 0}});
        const std::vector<Real> w = gatherOwned(cells, grid, part, kCellCentred, comm);
        const Int3 ec = globalExtent(grid, kCellCentred);
        std::vector<Real> expect(w.size(), 0.0);
        // Particle 0: x folds (-1 -> 0): cell 0 takes all; y: 0.7 on cell 3, 0.3 on cell 4 (cube
        // 2).
        expect[globalIndex(ec, {0, 3, 0})] += 0.7;
        expect[globalIndex(ec, {0, 4, 0})] += 0.3;
        // Particle 1: x folds (8 -> 7).
        expect[globalIndex(ec, {7, 3, 0})] += 0.7;
        expect[globalIndex(ec, {7, 4, 0})] += 0.3;
        for (std::size_t g = 0; g < w.size(); ++g) {
            CHECK(w[g] == Approx(expect[g]).margin(1e-15));
        }
        // Faces x: particle 0 on faces 0 (0.8) and 1 (0.2); particle 1 on
        // face 7 (0.2) and the high wall face 8 (0.8), whose y = 4 part comes
        // from cube 1's edge ghost and must reach cube 3's wall face.
        const std::vector<Real> fx = gatherOwned(facesX, grid, part, 0, comm);
        const Int3 ef = globalExtent(grid, 0);
        std::vector<Real> expectF(fx.size(), 0.0);
        const Real wy[2][2] = {{3, 0.7}, {4, 0.3}};
        const Real wx[2][2][2] = {{{0, 0.8}, {1, 0.2}}, {{7, 0.2}, {8, 0.8}}};
        for (int q = 0; q < 2; ++q) {
            for (const auto& y : wy) {
                for (const auto& x : wx[q]) {
                    expectF[globalIndex(ef, {static_cast<int>(x[0]), static_cast<int>(y[0]), 0})] +=
                        x[1] * y[1];
                }
            }
        }
        for (std::size_t g = 0; g < fx.size(); ++g) {
            CHECK(fx[g] == Approx(expectF[g]).margin(1e-15));
        }
    }
    // 3D: 2x2x2 cubes of 4 cells, walls; a particle in the x_lo, y_lo edge of
    // cube 0 next to its z_hi cube face, one in the high corner of cube 7.
    {
        const CubeGrid grid(3, Int3{2, 2, 2}, 4, Vec3::Zero(), 1.0, {false, false, false});
        const Partition part = Partition::build(grid, comm);
        ParticleContainer particles(part);
        const int cubeOf[2] = {0, 7};
        const Vec3 at[2] = {Vec3(0.1, 0.2, 3.75), Vec3(7.9, 7.6, 7.95)};
        for (int q = 0; q < 2; ++q) {
            if (part.isMine(cubeOf[q])) {
                Particle p;
                p.id = q;
                p.x = at[q];
                p.X = p.x;
                p.volume = 2.0;
                particles.set(part.localIndex(cubeOf[q])).push(p);
            }
        }
        ParticleTransfer transfer(grid, part);
        HaloExchanger halo(grid, part, comm, layoutOf(grid), 1);
        Field cells("w", layoutOf(grid), part.numMyCubes(), 1);
        transfer.depositToCells(particles, cells);
        transfer.completeDeposit(halo, DepositFields{&cells, nullptr, kCellCentred});
        const std::vector<Real> w = gatherOwned(cells, grid, part, kCellCentred, comm);
        const Int3 e = globalExtent(grid, kCellCentred);
        std::vector<Real> expect(w.size(), 0.0);
        expect[globalIndex(e, {0, 0, 3})] += 2.0 * 0.75; // z: t = 3.25
        expect[globalIndex(e, {0, 0, 4})] += 2.0 * 0.25; // cube 4's first layer
        // Cube 7's corner: x and z fold entirely into cell 7; y: t = 7.1.
        expect[globalIndex(e, {7, 7, 7})] += 2.0 * 1.0;
        for (std::size_t g = 0; g < w.size(); ++g) {
            CHECK(w[g] == Approx(expect[g]).margin(1e-15));
        }
    }
}

// Particles (2 per cell and axis) filling the whole box, or the block of
// cells [G/4, G - G/4) per axis (aligned with cell faces, crossing cube faces).
struct SeededBlock {
    Int3 first{0, 0, 0};
    Int3 last{0, 0, 0};
    ParticleContainer particles;
};

SeededBlock seedBlock(const CubeGrid& grid, const Partition& part, bool block) {
    SeededBlock sb{Int3{0, 0, 0}, grid.globalCells(), ParticleContainer(part)};
    Vec3 lo = grid.lo() - Vec3::Ones();
    Vec3 hi = grid.hi() + Vec3::Ones();
    if (block) {
        for (int a = 0; a < grid.dimension(); ++a) {
            const auto ua = static_cast<std::size_t>(a);
            sb.first[ua] = sb.last[ua] / 4;
            sb.last[ua] -= sb.last[ua] / 4;
            lo[a] = grid.lo()[a] + sb.first[ua] * grid.dx();
            hi[a] = grid.lo()[a] + sb.last[ua] * grid.dx();
        }
    }
    seedBody(sb.particles, grid, part, Shape::box(lo, hi), 0, {2, 2, 2}, Vec3::Zero());
    return sb;
}

TEST_CASE("A full box gives phi = 1, a block gives a sharp step") {
    const Comm comm;
    for (const TransferCase& tc : transferCases()) {
        INFO(tc.name << " on " << comm.size() << " ranks");
        const CubeGrid& grid = tc.grid;
        const int dim = grid.dimension();
        const Int3 cells = grid.globalCells();
        const Partition part = Partition::build(grid, comm);
        ParticleTransfer transfer(grid, part);
        HaloExchanger halo(grid, part, comm, layoutOf(grid), 2);
        const Real vCell = cellVolume(grid);

        for (int block = 0; block < 2; ++block) {
            INFO((block == 1 ? "block" : "full box"));
            const SeededBlock sb = seedBlock(grid, part, block == 1);
            const Int3& first = sb.first;
            const Int3& last = sb.last;
            const ParticleContainer& particles = sb.particles;

            std::vector<Field> w;
            std::vector<DepositFields> targets;
            w.reserve(static_cast<std::size_t>(dim + 1));
            for (int kind = 0; kind <= dim; ++kind) {
                w.emplace_back("w", layoutOf(grid), part.numMyCubes(), 1);
                if (kind == 0) {
                    transfer.depositToCells(particles, w.back());
                } else {
                    transfer.depositToFaces(kind - 1, particles, w.back());
                }
                targets.push_back(DepositFields{&w.back(), nullptr, kind - 1});
            }
            transfer.completeDeposits(halo, targets);

            // Per-axis factor of phi at global node m. Cells of a block: 7/8
            // on the first cell inside, 1/8 on the first outside (ppc 2),
            // 1 deeper inside, 0 further out. Faces along their normal: 1/2 on
            // the block's faces, 1 inside; wall faces of the full box: 1/2.
            auto cellFactor = [&](int a, int m) {
                const auto ua = static_cast<std::size_t>(a);
                if (block == 0) {
                    return 1.0;
                }
                if (m == first[ua] || m == last[ua] - 1) {
                    return 0.875;
                }
                if (m == first[ua] - 1 || m == last[ua]) {
                    return 0.125;
                }
                return m > first[ua] && m < last[ua] - 1 ? 1.0 : 0.0;
            };
            auto faceFactor = [&](int a, int m) {
                const auto ua = static_cast<std::size_t>(a);
                if (block == 0) {
                    return !grid.periodic(a) && (m == 0 || m == cells[ua]) ? 0.5 : 1.0;
                }
                if (m == first[ua] || m == last[ua]) {
                    return 0.5;
                }
                return m > first[ua] && m < last[ua] ? 1.0 : 0.0;
            };
            for (int kind = 0; kind <= dim; ++kind) {
                const int faceAxis = kind - 1;
                const std::vector<Real> phi =
                    gatherOwned(w[static_cast<std::size_t>(kind)], grid, part, faceAxis, comm);
                const Int3 e = globalExtent(grid, faceAxis);
                Real err = 0.0;
                for (int k = 0; k < e[2]; ++k) {
                    for (int j = 0; j < e[1]; ++j) {
                        for (int i = 0; i < e[0]; ++i) {
                            const int m[3] = {i, j, k};
                            Real expect = 1.0;
                            for (int a = 0; a < dim; ++a) {
                                expect *= a == faceAxis ? faceFactor(a, m[a]) : cellFactor(a, m[a]);
                            }
                            const Real got = phi[globalIndex(e, Int3{i, j, k})] / vCell;
                            err = std::max(err, std::abs(got - expect));
                        }
                    }
                }
                INFO("node kind " << faceAxis);
                CHECK(err <= 1e-14);
            }
        }
    }
}

TEST_CASE("Deposits and interpolation are bitwise the same on every partition") {
    const Comm comm;
    const std::vector<TransferCase> all = transferCases();
    for (const TransferCase& tc : {all[1], all[4], all[5]}) {
        INFO(tc.name << " on " << comm.size() << " ranks");
        const CubeGrid& grid = tc.grid;
        const int dim = grid.dimension();
        std::vector<std::vector<Real>> results;
        std::vector<std::vector<Real>> interpolated;
        const Partition partitions[3] = {Partition::build(grid, comm), test::roundRobin(grid, comm),
                                         test::allOnRoot(grid, comm)};
        for (const Partition& part : partitions) {
            ParticleContainer particles(part);
            seedMixed(particles, grid, part);
            writeAffineMap(particles, dim);
            particles.sortById();
            ParticleTransfer transfer(grid, part);
            HaloExchanger halo(grid, part, comm, layoutOf(grid), 2);
            Deposits d = depositAll(transfer, particles, grid, part, halo, false);
            std::vector<Real> r;
            for (int kind = 0; kind <= dim; ++kind) {
                for (const Field* f : {&d.weight[static_cast<std::size_t>(kind)],
                                       &d.values[static_cast<std::size_t>(kind)]}) {
                    const std::vector<Real> g = gatherOwned(*f, grid, part, kind - 1, comm);
                    r.insert(r.end(), g.begin(), g.end());
                }
            }
            results.push_back(std::move(r));

            // Interpolate the deposited cell values back (ghosts by exchange;
            // beyond walls they are zero after the fold), gathered by id.
            Field& cellValues = d.values[0];
            halo.exchange(cellValues);
            ParticleValues out;
            transfer.interpolateCells(cellValues, particles, out);
            std::vector<GlobalId> ids;
            std::vector<Real> vals;
            for (int l = 0; l < particles.numSets(); ++l) {
                const ParticleSet& s = particles.set(l);
                for (std::size_t p = 0; p < s.size(); ++p) {
                    ids.push_back(s.ids()[p]);
                    for (int c = 0; c < out.numComponents(); ++c) {
                        vals.push_back(out.values(l, c)[p]);
                    }
                }
            }
            const std::vector<GlobalId> allIds = test::allGatherv(ids, MPI_INT64_T, comm);
            const std::vector<Real> allVals = test::allGatherv(vals, MPI_DOUBLE, comm);
            std::vector<std::size_t> order(allIds.size());
            std::iota(order.begin(), order.end(), std::size_t{0});
            std::sort(order.begin(), order.end(),
                      [&](std::size_t a, std::size_t b) { return allIds[a] < allIds[b]; });
            const std::size_t nc = static_cast<std::size_t>(out.numComponents());
            std::vector<Real> sorted;
            for (std::size_t q : order) {
                sorted.insert(sorted.end(), allVals.begin() + static_cast<std::ptrdiff_t>(q * nc),
                              allVals.begin() + static_cast<std::ptrdiff_t>((q + 1) * nc));
            }
            interpolated.push_back(std::move(sorted));
        }
        for (std::size_t q = 1; q < results.size(); ++q) {
            REQUIRE(results[q].size() == results[0].size());
            CHECK(std::memcmp(results[q].data(), results[0].data(),
                              results[0].size() * sizeof(Real)) == 0);
            REQUIRE(interpolated[q].size() == interpolated[0].size());
            CHECK(std::memcmp(interpolated[q].data(), interpolated[0].data(),
                              interpolated[0].size() * sizeof(Real)) == 0);
        }
    }
}

// --------------------------------------------- quadratic B-spline volume deposit

namespace {

// The 1D quadratic B-spline of the reference, written out independently of
// TransferWeights.hpp: r in cell units.
Real bspline2(Real r) {
    const Real a = std::abs(r);
    return a < 0.5 ? 0.75 - a * a : a < 1.5 ? 0.5 * (1.5 - a) * (1.5 - a) : 0.0;
}

} // namespace

TEST_CASE("The quadratic B-spline deposit conserves, fills a box to 1 and matches the 1D profile") {
    const Comm comm;
    for (const TransferCase& tc : transferCases()) {
        INFO(tc.name << " on " << comm.size() << " ranks");
        const CubeGrid& grid = tc.grid;
        const int dim = grid.dimension();
        const Int3 cells = grid.globalCells();
        const Partition part = Partition::build(grid, comm);
        ParticleTransfer transfer(grid, part);
        HaloExchanger halo(grid, part, comm, layoutOf(grid), 2);
        const Real vCell = cellVolume(grid);
        {
            // Probes on cube faces, next to walls and corners: sum w = sum V_p.
            ParticleContainer particles(part);
            addProbes(particles, grid);
            Field w("w", layoutOf(grid), part.numMyCubes(), 1);
            transfer.depositToCells(particles, w, kAllBodies, CellKernel::QuadraticBSpline);
            transfer.completeDeposit(halo, DepositFields{&w, nullptr, kCellCentred});
            const std::vector<Real> all = gatherOwned(w, grid, part, kCellCentred, comm);
            Real volume = 0.0;
            for (int l = 0; l < particles.numSets(); ++l) {
                for (const Real v : particles.set(l).volume()) {
                    volume += v;
                }
            }
            volume = comm.sum(volume);
            const Real deposited = std::accumulate(all.begin(), all.end(), 0.0);
            CHECK(deposited == Approx(volume).epsilon(1e-13));
        }
        for (int block = 0; block < 2; ++block) {
            INFO((block == 1 ? "block" : "full box"));
            const SeededBlock sb = seedBlock(grid, part, block == 1);
            const Int3& first = sb.first;
            const Int3& last = sb.last;
            const ParticleContainer& particles = sb.particles;
            Field w("w", layoutOf(grid), part.numMyCubes(), 1);
            transfer.depositToCells(particles, w, kAllBodies, CellKernel::QuadraticBSpline);
            transfer.completeDeposit(halo, DepositFields{&w, nullptr, kCellCentred});
            const std::vector<Real> phi = gatherOwned(w, grid, part, kCellCentred, comm);
            // Per axis: the full box is 1 everywhere (the mirror fold at a
            // wall completes the kernel); the block's factor at cell m is the
            // 1D sum over its particle rows (2 per cell, weight 1/2 each).
            auto factor = [&](int a, int m) {
                const auto ua = static_cast<std::size_t>(a);
                if (block == 0) {
                    return 1.0;
                }
                Real f = 0.0;
                for (int c = first[ua]; c < last[ua]; ++c) {
                    f += 0.5 * (bspline2(m + 0.5 - (c + 0.25)) + bspline2(m + 0.5 - (c + 0.75)));
                }
                return f;
            };
            Real err = 0.0;
            for (int k = 0; k < cells[2]; ++k) {
                for (int j = 0; j < cells[1]; ++j) {
                    for (int i = 0; i < cells[0]; ++i) {
                        const int m[3] = {i, j, k};
                        Real expect = 1.0;
                        for (int a = 0; a < dim; ++a) {
                            expect *= factor(a, m[a]);
                        }
                        err = std::max(err, std::abs(phi[globalIndex(cells, Int3{i, j, k})] / vCell - expect));
                    }
                }
            }
            CHECK(err <= 1e-14);
        }
    }
}

TEST_CASE("A stretched particle lattice: the B-spline volume fraction ripples far less than the tent") {
    // 2 particles per cell, stretched by 1.25 along x and 0.8 along y (area
    // kept), as an elongated soft body is. Measured on the cells at least 3
    // cells inside the stretched block: the tent gives phi from about 0.93
    // to 1.07 and loses ~2 % of sum min(phi, 1); the B-spline a fifth.
    const Comm comm;
    const CubeGrid grid(2, Int3{4, 4, 1}, 16, Vec3::Zero(), 1.0 / 64.0, {false, false, false});
    const Partition part = Partition::build(grid, comm);
    ParticleTransfer transfer(grid, part);
    HaloExchanger halo(grid, part, comm, layoutOf(grid), 2);
    const Real h = grid.dx();
    const Vec3 centre(0.5 + 0.37 * h, 0.5 + 0.21 * h, 0.0);
    const Real sx = 1.25;
    const Real sy = 0.8;
    ParticleContainer particles(part);
    ParticleSet loose;
    if (comm.isRoot()) {
        for (int j = 0; j < 64; ++j) {
            for (int i = 0; i < 64; ++i) {
                const Vec3 X(0.25 + (i + 0.5) * 0.5 * h, 0.25 + (j + 0.5) * 0.5 * h, 0.0);
                Particle p;
                p.id = seedingId(0, static_cast<GlobalId>(i + 64 * j));
                p.X = X;
                p.x = centre + Vec3(sx * (X[0] - 0.5), sy * (X[1] - 0.5), 0.0);
                p.volume = 0.25 * h * h;
                loose.push(p);
            }
        }
    }
    insertGlobal(particles, loose, grid, part, comm);
    // The block: x in centre +- 0.3125, y in centre +- 0.2.
    auto inside = [&](int i, int j) {
        const Real x = (i + 0.5) * h - centre[0];
        const Real y = (j + 0.5) * h - centre[1];
        return std::abs(x) < 0.3125 - 3 * h && std::abs(y) < 0.2 - 3 * h;
    };
    Real ripple[2] = {0.0, 0.0};
    Real clipLoss[2] = {0.0, 0.0};
    int k = 0;
    for (const CellKernel kernel : {CellKernel::Tent, CellKernel::QuadraticBSpline}) {
        Field w("w", layoutOf(grid), part.numMyCubes(), 1);
        transfer.depositToCells(particles, w, kAllBodies, kernel);
        transfer.completeDeposit(halo, DepositFields{&w, nullptr, kCellCentred});
        const std::vector<Real> phi = gatherOwned(w, grid, part, kCellCentred, comm);
        Real loss = 0.0;
        Real count = 0.0;
        for (int j = 0; j < 64; ++j) {
            for (int i = 0; i < 64; ++i) {
                if (inside(i, j)) {
                    const Real f = phi[globalIndex(grid.globalCells(), Int3{i, j, 0})] / (h * h);
                    ripple[k] = std::max(ripple[k], std::abs(f - 1.0));
                    loss += std::max(f - 1.0, 0.0);
                    count += 1.0;
                }
            }
        }
        clipLoss[k] = loss / count;
        ++k;
    }
    INFO("ripple tent " << ripple[0] << ", B-spline " << ripple[1] << "; clipped loss tent " << clipLoss[0]
                        << ", B-spline " << clipLoss[1]);
    CHECK(ripple[0] > 0.04);
    CHECK(ripple[1] < 0.025);
    CHECK(clipLoss[1] < clipLoss[0] / 3.0);
}
