#include "core/poisson/PoissonFactory.hpp"

#include "core/base/Error.hpp"
#include "core/poisson/MgCg.hpp"
#include "core/poisson/PoissonMultigrid.hpp"
#include "core/poisson/RedBlackSor.hpp"

namespace cubefsi {

std::unique_ptr<PoissonSolver> makePoissonSolver(const PoissonConfig& config, const CubeGrid& grid,
                                                 const Partition& partition, const Comm& comm,
                                                 HaloExchanger& halo,
                                                 const BoundaryFill& pressureFill) {
    switch (config.solver) {
    case PoissonSolverKind::RbSor:
        return std::make_unique<RedBlackSor>(config, grid, partition, comm, halo, pressureFill);
    case PoissonSolverKind::Multigrid:
        return std::make_unique<PoissonMultigrid>(config, grid, partition, comm, halo,
                                                  pressureFill);
    case PoissonSolverKind::MgCg:
        return std::make_unique<MgCg>(config, grid, partition, comm, halo, pressureFill);
    }
    throw InternalError("makePoissonSolver: unknown solver kind");
}

} // namespace cubefsi
