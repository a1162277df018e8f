// Particle <-> mesh transfer: the deposited fields and an interpolation of
// them are bitwise identical on the METIS, round-robin and all-on-rank-0
// partitions, on any rank count.
#include "core/base/Comm.hpp"
#include "cube/HaloExchanger.hpp"
#include "cube/Partition.hpp"
#include "particles/Transfer.hpp"
#include "tests/support/ParticleTestUtil.hpp"
#include "tests/support/TransferTestUtil.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstring>
#include <numeric>
#include <vector>

using namespace cubefsi;
using namespace cubefsi::test;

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
