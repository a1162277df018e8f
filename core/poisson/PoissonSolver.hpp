// PoissonSolver: the pressure Poisson equation of the collocated fractional-step
// solver, cell-centred on the cube mesh with cell size h in every direction:
//
//   sum over axes [ b+ (p+ - pc) - b- (pc - p-) ] / h^2 = rhs_c,
//   b_f = 1 / rho_f,  rho_f = (rho_L + rho_R) / 2   (the two cells of face f).
//
// Boundary conditions are those of BoundaryFill's pressure kind: zero normal
// gradient (Neumann) at wall, slip and inflow faces, p = 0 on outflow faces
// (Dirichlet, the odd ghost mirror), periodic faces wrap. With no outflow face
// the problem is singular: the solver projects rhs to zero mean before solving
// and returns the zero-mean solution. The operator is applied exactly at
// boundary faces (the flux through a Neumann face is zero, a Dirichlet face
// adds 2 b / h^2 to the diagonal), so the iterations never depend on stale
// ghost values.
//
// Contract. Fields use the state layout CubeLayout{dim, N, kGhostWidth} in the
// Partition's local cube order. setDensity() and solve() are collective; every
// global sum goes through Comm::sumReproducible with per-cube partials, so results
// and iteration counts are bit-identical for any rank count and partition.
// Solvers are made by makePoissonSolver (core/poisson/PoissonFactory.hpp),
// which is the one place that knows the implementations.
#pragma once

#include "core/state/CaseParameters.hpp"

#include <memory>

namespace cubefsi {

class BoundaryFill;
class Comm;
class CubeGrid;
class Field;
class HaloExchanger;
class Partition;

struct PoissonStats {
    int iterations = 0;            // sweeps (rbsor), V-cycles (multigrid), CG steps (mgcg)
    double relativeResidual = 0.0; // ||rhs - A p||_2 / ||rhs||_2 (rhs after mean projection)
    bool converged = false;
};

class PoissonSolver {
public:
    virtual ~PoissonSolver() = default;

    // Collective. The density's ghosts (one layer at least) must be valid:
    // exchanged and boundary-filled. Recomputes the face coefficients of every
    // level (and refactorises the coarsest multigrid level). Must be called
    // before the first solve().
    virtual void setDensity(const Field& density) = 0;

    // Collective. p: initial guess in, solution out; on return both ghost
    // layers of p are valid (exchanged + boundary-filled). rhs: interior
    // values are used. A right-hand side of zero norm returns p = 0 after 0
    // iterations. Throws NumericalError (exit 3) on NaN or when the relative
    // residual is still above the tolerance after maxIterations; the message
    // names the solver, the iterations and the residual.
    virtual PoissonStats solve(Field& p, const Field& rhs) = 0;

    // Local. r = rhs - A p on the interior, with rhs exactly as given (no mean
    // projection). p's first ghost layer must be valid. r may be any field of
    // the state layout; its ghosts are not touched.
    virtual void residual(const Field& p, const Field& rhs, Field& r) const = 0;

    // Collective. ||rhs - A p||_2 / ||rhs||_2 with rhs projected to zero mean
    // when the problem is singular (the quantity solve() stops on); 0 when
    // rhs has zero norm. p's first ghost layer must be valid.
    virtual double relativeResidual(const Field& p, const Field& rhs) const = 0;

    // "rbsor", "multigrid" or "mgcg".
    virtual const char* name() const = 0;
    // True when no face is a Dirichlet (outflow) face.
    virtual bool singular() const = 0;
};

} // namespace cubefsi
