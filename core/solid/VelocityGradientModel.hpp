// VelocityGradientModel: the kinematics of the earlier marker-particle model
// (solid_model.deformation: velocity_gradient), kept beside the reference map
// to show what the reference map improves (docs/method.md, "The
// velocity-gradient model"). Each particle carries the left Cauchy-Green
// tensor B (ParticleSet::leftCauchyGreen, B = I at seeding) and advances the
// upper-convected rate
//
//   dB/dt = R(B, L) = L B + B L^T,   L = grad u at the particle,
//
// by AB2 with the particle position's weights: B^{n+1} = B^n + dt (b0 R^n -
// b1 R^{n-1}), Euler on the first step; R^{n-1} is the particle's
// cauchyGreenRatePrev (state: migrated and checkpointed).
//
// L is built at the cells and interpolated to the particles with the tent
// weights of the cell velocity. At a cell, the normal derivatives d u_a/d x_a
// are the differences of the face velocities across the cell, the discrete
// divergence the projection makes zero, so tr L = 0 at every cell to the
// Poisson tolerance and stays so under interpolation (a convex combination):
// the exact rate then keeps det B (d ln det B / dt = 2 tr L). The cross
// derivatives d u_a / d x_b are central differences of the cell velocity,
// the stencil F^-1 = dX/dx uses, so the two models differ in what they
// difference (u or X), not in how. Beyond a wall L continues with zero
// gradient (one ghost layer).
//
// The reference map X is still carried (output, restart) but is not used.
// All calls are collective unless noted.
#pragma once

#include "core/base/Ab2.hpp"
#include "core/state/SimulationState.hpp"
#include "cube/BoundaryFill.hpp"
#include "cube/HaloExchanger.hpp"
#include "particles/Transfer.hpp"

namespace cubefsi {

class VelocityGradientModel {
public:
    // layout and halo: the solid model's one-ghost work layout and its halo.
    VelocityGradientModel(SimulationState& state, const CubeLayout& layout, HaloExchanger& halo,
                          BoundaryFill& boundary, const ParticleTransfer& transfer);

    // L^n at the cells from u^n and U_f^n (ghosts of u valid), then at x^n.
    void sampleGradient();
    // B^{n+1} from B^n, L^n and the stored rate (local); the rate becomes R^n.
    // The particles must be those of the last sampleGradient().
    void advance(double dt, const Ab2Weights& ab2);

private:
    SimulationState& m_state;
    HaloExchanger& m_halo;
    BoundaryFill& m_boundary;
    const ParticleTransfer& m_transfer;
    int m_dim;
    Field m_cellGradient; // L at the cells of the last sample, row-major dim x dim (L_ab = d u_a /
                          // d x_b)
    ParticleValues m_particleGradient; // dim x dim per particle, row-major
};

} // namespace cubefsi
