// MgCg: the `mgcg` pressure solver, conjugate gradients preconditioned by one
// V-cycle (Multigrid) from a zero initial guess. CG needs a symmetric
// preconditioner, so this V-cycle differs from the `multigrid` solver's in
// one point: the residual is restricted with the transpose of the
// prolongation, (1/2^d) P^T, instead of the plain average of the children
// (which with bilinear P makes the V-cycle non-symmetric and costs CG 2-4
// times the iterations); the post-smoothing already runs the colours in the
// reverse order of the pre-smoothing. CG stays robust where the plain V-cycle
// iteration slows down, e.g. for density ratios of 1000.
//
// The loop stops on the recursively updated residual; the true residual
// ||b - A p|| is then recomputed and, should rounding have let the two drift
// apart, CG restarts from it. One iteration = one CG step = one V-cycle.
// Three reductions per iteration: (d, A d), ||r||, (r, z).
//
// Contract: as PoissonSolver. Needs N a power of two (InputError otherwise).
#pragma once

#include "core/poisson/Multigrid.hpp"
#include "core/poisson/PoissonSolverBase.hpp"

namespace cubefsi {

class MgCg final : public PoissonSolverBase {
public:
    MgCg(const PoissonConfig& config, const CubeGrid& grid, const Partition& partition,
         const Comm& comm, HaloExchanger& halo, const BoundaryFill& fill);

    void setDensity(const Field& density) override;
    const char* name() const override { return "mgcg"; }

protected:
    PoissonStats iterate(Field& p) override;

private:
    // Collective. z = V-cycle(r) from z = 0; returns the inner product (r, z).
    double precondition(int iterations);

    Multigrid m_mg;
    Field m_r; // residual
    Field m_z; // preconditioned residual
    Field m_d; // search direction (ghosts exchanged before A d)
    Field m_q; // A d
};

} // namespace cubefsi
