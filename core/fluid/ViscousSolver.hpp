// ViscousSolver: the implicit half of the semi-implicit viscous step
// (fluid.viscous_time_integration: crank_nicolson). For each velocity
// component m it solves the variable-coefficient Helmholtz problem
//
//   (rho_c / dt) u_m - theta (D_m u_m)_c = rhs_m,
//   (D_m u)_c = sum over the faces f of c a_f mu_f (u_nb(f) - u_c) / h^2,
//
// with mu_f the mean of the two cells' mixture viscosity, c a_f = 2 on the
// faces normal to m and 1 on the others: the compact, face-normal part of
// div(mu (grad u + grad u^T)) that FluidSolver's explicit flux computes. The
// transposed gradient's tangential derivatives (zero where mu is constant and
// div u = 0) stay explicit there; docs/method.md says why and what time-step
// bound they keep.
//
// Boundary conditions: the caller's guess carries the case's conditions at
// the new time in its ghosts (BoundaryFill::fillVector), the defect
// rhs - H(guess) is computed with them, and the correction solves the
// homogeneous problem with the component's rule (velocityComponentBoundary:
// wall and inflow Dirichlet, outflow zero gradient, slip Dirichlet for the
// normal component only, periodic faces wrap). So moving walls, profiles and
// inflow enter exactly as in the explicit step.
//
// Each component has its own Multigrid (PoissonLevel with a cell term): the
// same smoother, restriction, and replicated coarse levels as the pressure
// solve. The operator is diagonally dominant by rho / dt, so a V-cycle
// reduces the defect by far more than the pressure's. When it is strongly
// so -- the Jacobi iteration's contraction max_c sum_f coupling_f / diagonal_c
// at most kSmootherOnlyContraction, i.e. mu dt / (rho h^2) small, as in a
// fluid of low viscosity -- red-black sweeps alone converge faster than
// V-cycles per unit of work, and the solve uses them instead.
//
// Stopping: ||rhs - H u||_2 <= tolerance ||rhs||_2 over all cells, with
// reproducible sums: iteration counts and results do not depend on the
// partition.
//
// Contract. setCoefficients() and solve() are collective. The grid,
// partition, comm and boundary fill must outlive the solver.
#pragma once

#include "core/base/Comm.hpp"
#include "core/base/Types.hpp"
#include "core/poisson/Multigrid.hpp"
#include "core/poisson/PoissonLevel.hpp"
#include "core/state/CaseParameters.hpp"
#include "cube/Field.hpp"

#include <memory>
#include <vector>

namespace cubefsi {

class BoundaryFill;
class CubeGrid;
class Partition;

struct ViscousStats {
    int iterations = 0; // V-cycles (or pairs of red-black sweeps), summed over the components
    double relativeResidual = 0.0; // the largest over the components
};

class ViscousSolver {
public:
    // theta in (0, 1]: 1/2 for Crank-Nicolson. The multigrid takes the
    // sweeps and relaxation factor of `poisson`; maxIterations is per
    // component.
    ViscousSolver(const CubeGrid& grid, const Partition& partition, const Comm& comm,
                  const BoundaryFill& fill, const PoissonConfig& poisson, double tolerance,
                  double theta);
    ~ViscousSolver();
    ViscousSolver(const ViscousSolver&) = delete;
    ViscousSolver& operator=(const ViscousSolver&) = delete;

    double theta() const { return m_theta; }

    // Collective. The operator for the step dt from the mixture density and
    // viscosity (state layout, first ghost layer valid). Skipped when dt is
    // the last call's and mixtureChanged is false (the same operator).
    void setCoefficients(const Field& density, const Field& viscosity, double dt,
                         bool mixtureChanged = true);

    // True when some component's Jacobi contraction exceeds
    // kSmootherOnlyContraction (the solve runs V-cycles there).
    bool stiff() const;
    // Above this Jacobi contraction the solve runs V-cycles, below it sweeps.
    static constexpr double kSmootherOnlyContraction = 0.5;

    // Collective. u: the guess in (state layout; ghosts valid and carrying the
    // boundary conditions of the new time), the solution out (interior only:
    // the caller exchanges and fills the ghosts). rhs: interior read.
    // Throws NumericalError when a component does not converge or turns NaN.
    ViscousStats solve(Field& u, const Field& rhs);

private:
    struct Component;
    // The defect rhs - H u of component m into m_defect (negated: the
    // multigrid's operator is -H); returns per-cube squares of rhs.
    std::vector<double> defect(int m, const Field& u, const Field& rhs);

    const CubeGrid& m_grid;
    const Partition& m_partition;
    Comm m_comm;
    double m_tolerance;
    int m_maxIterations;
    double m_theta;
    double m_dt = 0.0;
    std::vector<double> m_contraction; // per component: max_c sum coupling / diagonal
    const Field* m_density = nullptr;
    const Field* m_viscosity = nullptr;
    std::vector<std::unique_ptr<Component>> m_components;
    Field m_delta;  // the correction, level layout (one ghost layer)
    Field m_defect; // -(rhs - H u), level layout
};

} // namespace cubefsi
