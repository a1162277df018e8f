// Helpers for the particle tests: a hash for deterministic per-particle random
// numbers (a function of id and step only, so every partition draws the same
// numbers), payloads that are functions of the id, gathers of the global
// particle state (collective), and a local invariant check.
#pragma once

#include "core/base/Comm.hpp"
#include "cube/CubeGrid.hpp"
#include "cube/Partition.hpp"
#include "particles/ParticleContainer.hpp"
#include "particles/Seeding.hpp"
#include "particles/Shape.hpp"
#include "tests/support/Hash.hpp"

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <vector>

namespace cubefsi::test {

// Uniform in [-1, 1), a function of (id, step, axis) only.
inline Real symmetricRandom(GlobalId id, int step, int axis) {
    const std::uint64_t h =
        mix(mix(static_cast<std::uint64_t>(id)) ^ static_cast<std::uint64_t>(3 * step + axis + 1));
    return 2.0 * static_cast<Real>(h >> 11) * 0x1.0p-53 - 1.0;
}

// Payload the tests write after seeding and check after every move.
inline Vec3 payloadX(GlobalId id) {
    return Vec3(symmetricRandom(id, -1, 0), symmetricRandom(id, -1, 1), symmetricRandom(id, -1, 2));
}
inline Vec3 payloadV(GlobalId id) {
    return Vec3(symmetricRandom(id, -2, 0), symmetricRandom(id, -2, 1), symmetricRandom(id, -2, 2));
}
inline Real payloadVolume(GlobalId id) {
    return 1.0 + 0.5 * symmetricRandom(id, -3, 0);
}
// B and its rate (component c of 6), the velocity-gradient model's state.
inline Real payloadCauchyGreen(GlobalId id, int c) {
    return symmetricRandom(id, -4, c);
}
inline Real payloadCauchyGreenRate(GlobalId id, int c) {
    return symmetricRandom(id, -5, c);
}

inline void writePayloadTo(ParticleSet& s) {
    for (std::size_t p = 0; p < s.size(); ++p) {
        const GlobalId id = s.ids()[p];
        for (int a = 0; a < 3; ++a) {
            s.refMap(a)[p] = payloadX(id)[a];
            s.vPrev(a)[p] = payloadV(id)[a];
        }
        s.volume()[p] = payloadVolume(id);
        for (int c = 0; c < ParticleSet::kCauchyGreenComponents; ++c) {
            s.leftCauchyGreen(c)[p] = payloadCauchyGreen(id, c);
            s.cauchyGreenRatePrev(c)[p] = payloadCauchyGreenRate(id, c);
        }
    }
}

inline void writePayload(ParticleContainer& particles) {
    for (int l = 0; l < particles.numSets(); ++l) {
        writePayloadTo(particles.set(l));
    }
}

// Local violations of the container invariants: a set not strictly sorted by
// id, a particle outside its cube (by cubeContaining and geometrically), a
// payload that is not the function of the id writePayload() stored.
inline long long countViolations(const ParticleContainer& particles, const CubeGrid& grid,
                                 bool checkPayload) {
    long long bad = 0;
    const Real width = grid.dx() * grid.cellsPerCube();
    const Real tol = 1e-9 * width;
    for (int l = 0; l < particles.numSets(); ++l) {
        const ParticleSet& s = particles.set(l);
        const int cube = particles.cube(l);
        const Vec3 cubeLo = grid.cubeLo(cube);
        if (!s.isSortedById()) {
            ++bad;
        }
        for (std::size_t p = 0; p < s.size(); ++p) {
            const Vec3 x = s.position(p);
            if (grid.cubeContaining(x) != cube) {
                ++bad;
            }
            for (int a = 0; a < grid.dimension(); ++a) {
                const Real length = width * grid.cubes()[static_cast<std::size_t>(a)];
                bool inside = false;
                for (int image = -1; image <= 1; ++image) {
                    if (image != 0 && !grid.periodic(a)) {
                        continue;
                    }
                    const Real y = x[a] + image * length;
                    inside = inside || (y >= cubeLo[a] - tol && y <= cubeLo[a] + width + tol);
                }
                if (!inside) {
                    ++bad;
                }
            }
            if (grid.dimension() == 2 && x[2] != 0.0) {
                ++bad;
            }
            const GlobalId id = s.ids()[p];
            if (s.bodies()[p] != bodyOfSeedingId(id)) {
                ++bad;
            }
            if (checkPayload) {
                if (s.particle(p).X != payloadX(id) || s.particle(p).vPrev != payloadV(id) ||
                    s.volume()[p] != payloadVolume(id)) {
                    ++bad;
                }
                for (int c = 0; c < ParticleSet::kCauchyGreenComponents; ++c) {
                    if (s.leftCauchyGreen(c)[p] != payloadCauchyGreen(id, c) ||
                        s.cauchyGreenRatePrev(c)[p] != payloadCauchyGreenRate(id, c)) {
                        ++bad;
                    }
                }
            }
        }
    }
    return bad;
}

// fn(set, p) for every particle p of every set of `particles` (a
// ParticleContainer, const or not), set by set in the container's order.
template <class Container, class Fn> void forEachParticle(Container& particles, Fn&& fn) {
    for (int l = 0; l < particles.numSets(); ++l) {
        auto& set = particles.set(l);
        for (std::size_t p = 0; p < set.size(); ++p) {
            fn(set, p);
        }
    }
}

// Every rank gets every value of `local`, in rank order. Collective.
template <class T>
std::vector<T> allGatherv(const std::vector<T>& local, MPI_Datatype type, const Comm& comm) {
    const int n = static_cast<int>(local.size());
    std::vector<int> counts(static_cast<std::size_t>(comm.size()));
    MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, comm.raw());
    std::vector<int> displs(counts.size(), 0);
    for (std::size_t r = 1; r < counts.size(); ++r) {
        displs[r] = displs[r - 1] + counts[r - 1];
    }
    std::vector<T> all(static_cast<std::size_t>(displs.back() + counts.back()));
    MPI_Allgatherv(local.data(), n, type, all.data(), counts.data(), displs.data(), type,
                   comm.raw());
    return all;
}

// All particles of all ranks: id and position, sorted by id. Collective.
struct GlobalState {
    std::vector<GlobalId> ids;
    std::vector<Real> x; // 3 per particle
};

inline GlobalState gatherState(const ParticleContainer& particles, const Comm& comm) {
    std::vector<GlobalId> ids;
    std::vector<Real> x;
    for (int l = 0; l < particles.numSets(); ++l) {
        const ParticleSet& s = particles.set(l);
        for (std::size_t p = 0; p < s.size(); ++p) {
            ids.push_back(s.ids()[p]);
            for (int a = 0; a < 3; ++a) {
                x.push_back(s.x(a)[p]);
            }
        }
    }
    const std::vector<GlobalId> allIds = allGatherv(ids, MPI_INT64_T, comm);
    const std::vector<Real> allX = allGatherv(x, MPI_DOUBLE, comm);
    std::vector<std::size_t> order(allIds.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return allIds[a] < allIds[b]; });
    GlobalState g;
    for (std::size_t n : order) {
        g.ids.push_back(allIds[n]);
        for (std::size_t a = 0; a < 3; ++a) {
            g.x.push_back(allX[3 * n + a]);
        }
    }
    return g;
}

// Round-robin owners: cube c on rank c % size.
inline Partition roundRobin(const CubeGrid& grid, const Comm& comm) {
    std::vector<int> owners(static_cast<std::size_t>(grid.numCubes()));
    for (int c = 0; c < grid.numCubes(); ++c) {
        owners[static_cast<std::size_t>(c)] = c % comm.size();
    }
    return Partition(grid, owners, comm.size(), comm.rank());
}

// Every cube on rank 0 (the others own nothing): the serial computation.
inline Partition allOnRoot(const CubeGrid& grid, const Comm& comm) {
    return Partition(grid, std::vector<int>(static_cast<std::size_t>(grid.numCubes()), 0),
                     comm.size(), comm.rank());
}

// Two bodies: body 0 a ball of radius 0.3 of the shortest side centred at
// lo + centre (hi - lo), body 1 a slab over the lowest 0.15 of x; so some
// cubes start full, some empty, some at walls.
inline void seedBallAndSlab(ParticleContainer& particles, const CubeGrid& grid,
                            const Partition& part, double centre) {
    const int dim = grid.dimension();
    const Vec3 lo = grid.lo();
    const Vec3 hi = grid.hi();
    Vec3 center = lo + centre * (hi - lo);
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
}

} // namespace cubefsi::test
