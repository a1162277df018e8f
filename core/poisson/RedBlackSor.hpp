// RedBlackSor: the `rbsor` pressure solver, red-black successive
// over-relaxation (Yavneh 1996). Cells are coloured by the parity of their
// global index (i + j + k); one iteration updates every red cell of every
// cube, exchanges the first ghost layer, updates the black cells and
// exchanges again, so the result does not depend on the partition. The
// residual is checked every kCheckEvery sweeps (and at the last one) to save
// reductions, so reported iteration counts are multiples of it.
//
// omega: PoissonConfig::sorOmega, or when that is 0 the optimum of the
// constant-coefficient model problem, 2 / (1 + sin(pi h / L)) with L the
// largest domain extent (the lowest mode fits the longest side).
//
// Contract: as PoissonSolver; setDensity() is local here (no coarse levels)
// but must still be called on every rank.
#pragma once

#include "core/poisson/PoissonSolverBase.hpp"

namespace cubefsi {

class RedBlackSor final : public PoissonSolverBase {
public:
    static constexpr int kCheckEvery = 10;

    RedBlackSor(const PoissonConfig& config, const CubeGrid& grid, const Partition& partition,
                const Comm& comm, HaloExchanger& halo, const BoundaryFill& fill);

    void setDensity(const Field& density) override;
    const char* name() const override { return "rbsor"; }
    Real omega() const { return m_omega; }

protected:
    PoissonStats iterate(Field& p) override;

private:
    Real m_omega;
};

} // namespace cubefsi
