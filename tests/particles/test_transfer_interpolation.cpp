// Particle <-> mesh transfer: interpolation, on any rank count, on 2D and 3D
// lattices with walls, periodic directions and a one-cube-wide periodic
// direction.
// - The cell, face-velocity and masked kernels (the last with an all-valid
//   mask) reproduce constants exactly and linear fields to round-off at probe
//   particles on and next to cube faces, edges and corners and at seeded
//   particles; ghosts come either from the geometry (layer 1 only, layer 2
//   NaN, so a read beyond layer 1 shows) or from a halo exchange plus the
//   geometry beyond walls.
// - Masked interpolation: a constant field comes out as the constant wherever
//   a valid cell of positive weight is in the stencil, 0 elsewhere, and the
//   flagged count equals a brute-force count.
#include "core/base/Comm.hpp"
#include "cube/Partition.hpp"
#include "particles/Seeding.hpp"
#include "particles/Shape.hpp"
#include "particles/Transfer.hpp"
#include "particles/TransferWeights.hpp"
#include "tests/support/TransferTestUtil.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

using namespace cubefsi;
using namespace cubefsi::test;

TEST_CASE("floorToInt is std::floor on the stencils' range") {
    // The stencils see t in [-1/2, n]: negative fractions, integers (a
    // particle on a node), the next double below an integer.
    for (const double t :
         {-0.5, -0.25, -1e-300, -0.0, 0.0, 1e-300, 0.5, 1.0, std::nextafter(1.0, 0.0),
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
