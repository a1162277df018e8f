#include "core/PoissonSolver.hpp"

#include "core/MgCg.hpp"
#include "core/PoissonMultigrid.hpp"
#include "core/RedBlackSor.hpp"
#include "core/base/Error.hpp"

namespace cubefsi {

std::unique_ptr<PoissonSolver>
PoissonSolver::create(const PoissonConfig& config, const CubeGrid& grid, const Partition& partition,
                      const Comm& comm, HaloExchanger& halo, const BoundaryFill& pressureFill) {
    switch (config.solver) {
    case PoissonSolverKind::RbSor:
        return std::make_unique<RedBlackSor>(config, grid, partition, comm, halo, pressureFill);
    case PoissonSolverKind::Multigrid:
        return std::make_unique<PoissonMultigrid>(config, grid, partition, comm, halo,
                                                  pressureFill);
    case PoissonSolverKind::MgCg:
        return std::make_unique<MgCg>(config, grid, partition, comm, halo, pressureFill);
    }
    throw InternalError("PoissonSolver::create: unknown solver kind");
}

} // namespace cubefsi
