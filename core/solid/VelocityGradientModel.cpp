#include "core/solid/VelocityGradientModel.hpp"

#include "cube/CellLoops.hpp"

#include <Eigen/Dense>

namespace cubefsi {

VelocityGradientModel::VelocityGradientModel(SimulationState& state, const CubeLayout& layout,
                                             HaloExchanger& halo, BoundaryFill& boundary,
                                             const ParticleTransfer& transfer)
    : m_state(state), m_halo(halo), m_boundary(boundary), m_transfer(transfer),
      m_dim(state.dimension()),
      m_cellGradient("velocity_gradient", layout, state.partition().numMyCubes(),
                     state.dimension() * state.dimension()) {}

void VelocityGradientModel::sampleGradient() {
    const CubeLayout& L = m_cellGradient.layout();
    const int d = m_dim;
    const Real invH = 1.0 / m_state.grid().dx();
    forEachOwnedCube(m_state.grid(), m_state.partition(), [&](const OwnedCube& cube) {
        for (int a = 0; a < d; ++a) {
            const ConstFieldView u = m_state.velocity.cview(cube.local, a);
            const ConstFieldView uf = m_state.faceVelocity.cview(cube.local, a);
            for (int b = 0; b < d; ++b) {
                const Axis e(b);
                const FieldView out = m_cellGradient.view(cube.local, a * d + b);
                if (a == b) {
                    // Faces i and i + 1 along a bound cell i: its own faces 0..n.
                    forEachCell(L, [&](int i, int j, int k) {
                        out(i, j, k) = invH * (uf(i + e.di, j + e.dj, k + e.dk) - uf(i, j, k));
                    });
                } else {
                    forEachCell(L, [&](int i, int j, int k) {
                        out(i, j, k) =
                            0.5 * invH *
                            (u(i + e.di, j + e.dj, k + e.dk) - u(i - e.di, j - e.dj, k - e.dk));
                    });
                }
            }
        }
    });
    m_halo.exchange(m_cellGradient);
    m_boundary.fillScalar(m_cellGradient, ScalarBoundary::ZeroGradient, 1);
    m_transfer.interpolateCells(m_cellGradient, m_state.particles, m_particleGradient);
}

void VelocityGradientModel::advance(double dt, const Ab2Weights& ab2) {
    ParticleContainer& particles = m_state.particles;
    const int d = m_dim;
    const Real b0 = ab2.current;
    const Real b1 = ab2.previous;
    for (int l = 0; l < particles.numSets(); ++l) {
        ParticleSet& set = particles.set(l);
        for (std::size_t p = 0; p < set.size(); ++p) {
            Eigen::Matrix3d grad = Eigen::Matrix3d::Zero();
            for (int a = 0; a < d; ++a) {
                for (int b = 0; b < d; ++b) {
                    grad(a, b) = m_particleGradient.values(l, a * d + b)[p];
                }
            }
            Eigen::Matrix3d B;
            for (int a = 0; a < 3; ++a) {
                for (int b = a; b < 3; ++b) {
                    B(a, b) = B(b, a) = set.leftCauchyGreen(stressIndex(a, b))[p];
                }
            }
            const Eigen::Matrix3d rate = grad * B + B * grad.transpose();
            for (int a = 0; a < 3; ++a) {
                for (int b = a; b < 3; ++b) {
                    const int c = stressIndex(a, b);
                    Real& previous = set.cauchyGreenRatePrev(c)[p];
                    set.leftCauchyGreen(c)[p] = B(a, b) + dt * (b0 * rate(a, b) - b1 * previous);
                    previous = rate(a, b);
                }
            }
        }
    }
}

} // namespace cubefsi
