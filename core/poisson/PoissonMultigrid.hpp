// PoissonMultigrid: the `multigrid` pressure solver, geometric V-cycles
// (Multigrid) used as a stationary iteration on p: one iteration = one
// V-cycle followed by a residual check.
//
// Contract: as PoissonSolver. Needs N a power of two (InputError otherwise).
#pragma once

#include "core/poisson/Multigrid.hpp"
#include "core/poisson/PoissonSolverBase.hpp"

namespace cubefsi {

class PoissonMultigrid final : public PoissonSolverBase {
public:
    PoissonMultigrid(const PoissonConfig& config, const CubeGrid& grid, const Partition& partition,
                     const Comm& comm, HaloExchanger& halo, const BoundaryFill& fill);

    void setDensity(const Field& density) override;
    const char* name() const override { return "multigrid"; }
    const Multigrid& multigrid() const { return m_mg; }

protected:
    PoissonStats iterate(Field& p) override;

private:
    Multigrid m_mg;
};

} // namespace cubefsi
