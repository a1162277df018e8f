#include "core/state/MeshSetup.hpp"

#include "core/base/Comm.hpp"
#include "core/state/SolidSeeding.hpp"

#include <numeric>

namespace cubefsi {

CubeGrid makeGrid(const CaseConfig& config) {
    const auto& d = config.domain;
    std::array<bool, 3> periodic{};
    for (int a = 0; a < 3; ++a) {
        periodic[static_cast<std::size_t>(a)] = a < d.dimension && config.boundary.periodic(a);
    }
    return CubeGrid(d.dimension, config.mesh.cubes, config.mesh.cellsPerCube,
                    Vec3(d.lo[0], d.lo[1], d.dimension == 3 ? d.lo[2] : 0.0), config.dx(),
                    periodic);
}

std::array<FaceBoundary, kNumFaces> makeFaceBoundaries(const CaseConfig& config) {
    std::array<FaceBoundary, kNumFaces> faces{};
    for (std::size_t f = 0; f < faces.size(); ++f) {
        const FaceConfig& fc = config.boundary.faces[f];
        faces[f].type = fc.type;
        faces[f].velocity = Vec3(fc.velocity[0], fc.velocity[1], fc.velocity[2]);
    }
    return faces;
}

std::vector<int> partitionOwners(const CaseConfig& config, const CubeGrid& grid, int ranks,
                                 std::vector<long long>* particlesPerCube) {
    std::vector<long long> particles;
    if (!config.solids.empty()) {
        std::vector<int> all(static_cast<std::size_t>(grid.numCubes()));
        std::iota(all.begin(), all.end(), 0);
        particles = seededParticlesPerCube(config, grid, all);
    }
    std::vector<int> owners =
        Partition::computeOwners(grid, ranks, {}, ranks > 1 ? particles : std::vector<long long>{});
    if (particlesPerCube != nullptr) {
        *particlesPerCube = std::move(particles);
    }
    return owners;
}

Partition buildPartition(const CaseConfig& config, const CubeGrid& grid, const Comm& comm,
                         std::vector<long long>* particlesPerCube) {
    if (config.solids.empty()) {
        if (particlesPerCube != nullptr) {
            particlesPerCube->clear();
        }
        return Partition::build(grid, comm);
    }
    // Count in parallel over a cells-only partition, then partition both.
    const Partition cellsOnly = Partition::build(grid, comm);
    std::vector<long long> particles =
        comm.sumEach(seededParticlesPerCube(config, grid, cellsOnly.myCubes()));
    Partition partition =
        comm.size() == 1 ? cellsOnly : Partition::build(grid, comm, {}, particles);
    if (particlesPerCube != nullptr) {
        *particlesPerCube = std::move(particles);
    }
    return partition;
}

} // namespace cubefsi
