// PoissonFactory: the one place that knows the Poisson solver implementations
// (red-black SOR, multigrid, MG-preconditioned CG); everything else sees only
// the PoissonSolver interface.
#pragma once

#include "core/poisson/PoissonSolver.hpp"
#include "core/state/CaseParameters.hpp"

#include <memory>

namespace cubefsi {

// `halo` is the ghost-width-2 exchanger of the state layout, `pressureFill`
// the BoundaryFill of the case; the grid, partition, communicator handle,
// halo and fill must outlive the solver. Throws InputError when the
// configuration cannot be used on this grid (multigrid and mgcg need N a
// power of two).
std::unique_ptr<PoissonSolver> makePoissonSolver(const PoissonConfig& config, const CubeGrid& grid,
                                                 const Partition& partition, const Comm& comm,
                                                 HaloExchanger& halo,
                                                 const BoundaryFill& pressureFill);

} // namespace cubefsi
