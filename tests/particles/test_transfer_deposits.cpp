// Particle <-> mesh transfer: tent deposits, on any rank count and on the
// lattices of the transfer tests.
// - Deposits to cells and to every face family, completed in one call, equal a
//   global mirror-image reference (tent weights on the global lattice, wrapped
//   in periodic directions, mirrored at walls) entry by entry; weight and
//   value sums equal the particle sums (relative 1e-14); every ghost is zero
//   afterwards (except the owned high-wall faces); the local deposit never
//   writes ghost layer 2; X / W = A x_bar + b for an affine reference map.
// - Explicit numbers for particles beyond a wall and across a cube face (edge
//   and corner ghosts), also for a wall face reached across a cube edge.
#include "core/base/Comm.hpp"
#include "cube/HaloExchanger.hpp"
#include "cube/Partition.hpp"
#include "particles/Transfer.hpp"
#include "tests/support/TransferTestUtil.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

using namespace cubefsi;
using namespace cubefsi::test;

namespace {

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
