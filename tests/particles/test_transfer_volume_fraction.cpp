// Particle <-> mesh transfer: the volume fraction phi deposited by the
// particles, on any rank count and on the lattices of the transfer tests.
// - A full box gives phi = 1 in every cell and on every interior face and 1/2
//   on wall faces; a block aligned with cell faces gives the exact two-cell
//   step (0.125, 0.875 per axis) and a one-face step on faces.
// - The quadratic B-spline cell deposit conserves volume, fills a box to 1
//   and matches the 1D profile of a block; on a stretched particle lattice it
//   ripples far less than the tent.
#include "core/base/Comm.hpp"
#include "cube/HaloExchanger.hpp"
#include "cube/Partition.hpp"
#include "particles/Migration.hpp"
#include "particles/Seeding.hpp"
#include "particles/Shape.hpp"
#include "particles/Transfer.hpp"
#include "tests/support/TransferTestUtil.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

using namespace cubefsi;
using namespace cubefsi::test;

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
                        err = std::max(
                            err, std::abs(phi[globalIndex(cells, Int3{i, j, k})] / vCell - expect));
                    }
                }
            }
            CHECK(err <= 1e-14);
        }
    }
}

TEST_CASE(
    "A stretched particle lattice: the B-spline volume fraction ripples far less than the tent") {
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
    INFO("ripple tent " << ripple[0] << ", B-spline " << ripple[1] << "; clipped loss tent "
                        << clipLoss[0] << ", B-spline " << clipLoss[1]);
    CHECK(ripple[0] > 0.04);
    CHECK(ripple[1] < 0.025);
    CHECK(clipLoss[1] < clipLoss[0] / 3.0);
}
