// Particle <-> mesh transfer: the solid-weighted face interpolation, on any
// rank count and on the lattices of the transfer tests. It is the plain one
// without solid, gives a constant bitwise whatever the solid fraction, and
// moves a particle just inside a solid surface with the solid (within the
// floor weight) where the plain one blends in the fluid.
#include "core/base/Comm.hpp"
#include "cube/Partition.hpp"
#include "particles/Seeding.hpp"
#include "particles/Shape.hpp"
#include "particles/Transfer.hpp"
#include "tests/support/TransferTestUtil.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace cubefsi;
using namespace cubefsi::test;

TEST_CASE(
    "The solid-weighted face interpolation: plain without solid, the solid side at a surface") {
    const Comm comm;
    for (const TransferCase& tc : transferCases()) {
        INFO(tc.name << " on " << comm.size() << " ranks");
        const CubeGrid& grid = tc.grid;
        const int dim = grid.dimension();
        const Real h = grid.dx();
        const Partition part = Partition::build(grid, comm);
        ParticleContainer particles(part);
        seedBody(particles, grid, part,
                 Shape::box(grid.lo() - Vec3::Ones(), grid.hi() + Vec3::Ones()), 0, {3, 3, 3},
                 Vec3::Zero());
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
        fillGeometric(v, grid, part, faces,
                      [](const Vec3& x, int c) { return 0.3 + (c + 1) * x[0] - 0.7 * x[1]; });
        fillGeometric(phi, grid, part, {kCellCentred}, [](const Vec3&, int) { return 0.0; });
        transfer.interpolateFaceVelocity(v, particles, plain);
        transfer.interpolateFaceVelocitySolidWeighted(v, phi, particles, weighted);
        CHECK(worst([&](int l, int c, std::size_t p) {
                  return std::abs(weighted.values(l, c)[p] - plain.values(l, c)[p]);
              }) <= 1e-13);

        // A constant whatever phi is: bitwise.
        fillGeometric(v, grid, part, faces, [](const Vec3&, int c) { return 1.25 - c; });
        fillGeometric(phi, grid, part, {kCellCentred}, [](const Vec3& x, int) {
            return 0.5 + 0.5 * std::sin(17.0 * x[0] + 5.0 * x[1]);
        });
        transfer.interpolateFaceVelocitySolidWeighted(v, phi, particles, weighted);
        CHECK(worst([&](int l, int c, std::size_t p) {
                  return std::abs(weighted.values(l, c)[p] - (1.25 - c));
              }) == 0.0);

        // Solid (phi = 1, velocity 1) below the cell face x = xs, fluid
        // (phi = 0, velocity 0) above. The tangential component of a particle
        // within half a cell below xs blends a solid and a fluid cell row:
        // plainly (down to 1/2 at xs - h / 2); weighted, within the floor of 1.
        const Real xs = grid.lo()[0] + h * std::floor(0.5 * (grid.hi()[0] - grid.lo()[0]) / h);
        fillGeometric(v, grid, part, faces,
                      [&](const Vec3& x, int) { return x[0] < xs ? 1.0 : 0.0; });
        fillGeometric(phi, grid, part, {kCellCentred},
                      [&](const Vec3& x, int) { return x[0] < xs ? 1.0 : 0.0; });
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
        INFO("tangential velocity of the surface particles: plain >= "
             << -comm.max(-plainLowest) << ", weighted >= " << -comm.max(-weightedLowest));
        CHECK(-comm.max(-plainLowest) < 0.7); // 2/3 at a particle a sixth of a cell below xs
        CHECK(-comm.max(-weightedLowest) >= 1.0 - 1.01 * ParticleTransfer::kSolidFaceFloor);
    }
}
