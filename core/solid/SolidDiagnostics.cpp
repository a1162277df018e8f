#include "core/solid/SolidDiagnostics.hpp"

#include "core/base/ExactSum.hpp"
#include "cube/CellLoops.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>

namespace cubefsi {

SolidDiagnostics diagnoseSolid(const SimulationState& state, const Comm& comm,
                               const Contact& contact,
                               const std::vector<std::vector<double>>& bodyClippedVolume) {
    SolidDiagnostics out;
    const ParticleContainer& particles = state.particles;
    const std::size_t nb = contact.wallGaps().size();
    // Per body: volume, volume-weighted position and velocity (exact sums, so
    // the monitors do not depend on which rank holds which particle: they
    // stay bit for bit the same when the partition changes), and the count.
    constexpr std::size_t kSums = 7;
    std::vector<ExactSum> sums(nb * kSums);
    std::vector<long long> bodyCounts(nb, 0);
    std::vector<double> detF;
    double maxStress = 0.0;
    // Per body: min det F, -max det F, max |sigma| (one maximum reduction).
    std::vector<double> bodyExtremes(nb * 3, -std::numeric_limits<double>::infinity());
    for (int l = 0; l < particles.numSets(); ++l) {
        const ParticleSet& set = particles.set(l);
        for (std::size_t p = 0; p < set.size(); ++p) {
            const std::size_t b = static_cast<std::size_t>(set.bodies()[p]);
            const double V = set.volume()[p];
            sums[b * kSums + 0].add(V);
            for (int a = 0; a < 3; ++a) {
                sums[b * kSums + 1 + static_cast<std::size_t>(a)].add(
                    V * (set.x(a)[p] - set.wrapShift(a)[p]));
                sums[b * kSums + 4 + static_cast<std::size_t>(a)].add(V * set.vPrev(a)[p]);
            }
            ++bodyCounts[b];
            Eigen::Matrix3d F;
            for (int r = 0; r < 3; ++r) {
                for (int c = 0; c < 3; ++c) {
                    F(r, c) = set.defGrad(ParticleSet::defGradIndex(r, c))[p];
                }
            }
            const double det = F.determinant();
            detF.push_back(det);
            double s2 = 0.0;
            for (int c = 0; c < ParticleSet::kStressComponents; ++c) {
                const double s = set.sigma(c)[p];
                s2 += (c < 3 ? 1.0 : 2.0) * s * s;
            }
            maxStress = std::max(maxStress, std::sqrt(s2));
            bodyExtremes[b * 3 + 0] = std::max(bodyExtremes[b * 3 + 0], -det);
            bodyExtremes[b * 3 + 1] = std::max(bodyExtremes[b * 3 + 1], det);
            bodyExtremes[b * 3 + 2] = std::max(bodyExtremes[b * 3 + 2], std::sqrt(s2));
        }
    }
    bodyExtremes = comm.maxEach(bodyExtremes);
    bodyCounts = comm.sumEach(bodyCounts);
    const std::vector<double> global = comm.sumExactly(sums);
    for (std::size_t b = 0; b < nb; ++b) {
        SolidBodyDiagnostics d;
        d.wallGap = contact.wallGaps()[b];
        d.bodyGap = contact.bodyGaps()[b];
        d.contactForce = contact.forces()[b];
        d.particleVolume = global[b * kSums];
        d.particles = bodyCounts[b];
        if (d.particleVolume > 0.0) {
            d.centroid = Vec3(global[b * kSums + 1], global[b * kSums + 2], global[b * kSums + 3]) /
                         d.particleVolume;
            d.meanVelocity =
                Vec3(global[b * kSums + 4], global[b * kSums + 5], global[b * kSums + 6]) /
                d.particleVolume;
        }
        if (d.particles > 0) {
            d.detFMin = -bodyExtremes[b * 3 + 0];
            d.detFMax = bodyExtremes[b * 3 + 1];
            d.maxStress = bodyExtremes[b * 3 + 2];
        }
        d.clippedMeshVolume =
            b < bodyClippedVolume.size() ? comm.sumReproducible(bodyClippedVolume[b]) : 0.0;
        out.bodies.push_back(d);
    }
    // Mesh volumes.
    const CubeLayout& L = state.layout();
    const Real cell = std::pow(state.grid().dx(), state.dimension());
    // Per-cube partial sums added exactly: independent of the partition.
    const auto numCubes = static_cast<std::size_t>(state.partition().numMyCubes());
    std::vector<double> meshPerCube(numCubes, 0.0), clippedPerCube(numCubes, 0.0);
    double solid = 0.0, overfull = 0.0; // whole numbers: exact in any order
    forEachOwnedCube(state.grid(), state.partition(), [&](const OwnedCube& cube) {
        const ConstFieldView phi = state.volumeFraction.view(cube.local);
        double mesh = 0.0, clipped = 0.0;
        forEachCell(L, [&](int i, int j, int k) {
            const double f = phi(i, j, k);
            mesh += f * cell;
            clipped += std::min(f, 1.0) * cell;
            if (f > 0.5) {
                solid += 1.0;
                overfull += f > 1.05 ? 1.0 : 0.0;
            }
        });
        meshPerCube[static_cast<std::size_t>(cube.local)] = mesh;
        clippedPerCube[static_cast<std::size_t>(cube.local)] = clipped;
    });
    out.meshVolume = comm.sumReproducible(meshPerCube);
    out.clippedMeshVolume = comm.sumReproducible(clippedPerCube);
    const double solidCells = comm.sum(solid);
    out.overfullFraction = solidCells > 0.0 ? comm.sum(overfull) / solidCells : 0.0;
    out.maxStress = comm.max(maxStress);
    // det F percentiles over all particles (gathered: diagnostics are occasional).
    std::vector<double> all = comm.allGatherv(detF);
    if (!all.empty()) {
        std::sort(all.begin(), all.end());
        out.detFMin = all.front();
        out.detFMax = all.back();
        out.detFP01 = all[static_cast<std::size_t>(0.01 * static_cast<double>(all.size() - 1))];
        out.detFP99 = all[static_cast<std::size_t>(0.99 * static_cast<double>(all.size() - 1))];
        out.detFOutside =
            std::count_if(all.begin(), all.end(), [](double v) { return v < 0.5 || v > 2.0; });
        // (det F)^2 - 1 increases with det F >= 0: its percentiles are those of det F.
        const auto detBMinus1 = [&](double q) {
            const double detF =
                all[static_cast<std::size_t>(q * static_cast<double>(all.size() - 1))];
            return detF * detF - 1.0;
        };
        out.detBMinus1P01 = detBMinus1(0.01);
        out.detBMinus1P50 = detBMinus1(0.5);
        out.detBMinus1P99 = detBMinus1(0.99);
    }
    return out;
}

} // namespace cubefsi
