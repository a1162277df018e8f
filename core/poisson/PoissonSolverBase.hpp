// PoissonSolverBase: what the three pressure solvers share. It owns the finest
// PoissonLevel and the working copy of the right-hand side, and runs the common
// frame of solve(): mean projection in the singular case, the zero-rhs shortcut,
// the stopping test on the relative residual ||b - A p||_2 / ||b||_2, NaN and
// non-convergence errors, the zero-mean shift and the final two-layer ghost
// update of p. A derived solver only supplies setDensity() and iterate().
//
// Contract: as PoissonSolver (solve() collective, ghosts of p valid on return).
// iterate() is entered with p's first ghost layer valid and m_b loaded; it
// returns the stats of its last residual check, converged or not, and must
// leave p's interior as the solution (ghosts are refreshed afterwards).
#pragma once

#include "core/base/Comm.hpp"
#include "core/poisson/PoissonLevel.hpp"
#include "core/poisson/PoissonSolver.hpp"
#include "cube/Field.hpp"

namespace cubefsi {

class PoissonSolverBase : public PoissonSolver {
public:
    PoissonStats solve(Field& p, const Field& rhs) final;
    void residual(const Field& p, const Field& rhs, Field& r) const override;
    double relativeResidual(const Field& p, const Field& rhs) const override;
    bool singular() const override { return m_singular; }

protected:
    PoissonSolverBase(const PoissonConfig& config, const CubeGrid& grid, const Partition& partition,
                      const Comm& comm, HaloExchanger& halo, const BoundaryFill& fill);

    virtual PoissonStats iterate(Field& p) = 0;

    // Collective. ||m_b - A p||_2 / ||m_b||_2; p's first ghost layer valid.
    // Throws NumericalError on NaN or infinity, naming the first non-finite
    // cell of p.
    double currentResidual(const Field& p, int iterations) const;
    // Collective. ||r||_2 / ||m_b||_2 for a residual field r; same checks
    // (the cell named is r's).
    double residualRatio(const Field& r, int iterations) const;
    // Collective. Throws NumericalError: NaN/Inf in f (called `fieldName`)
    // after `iterations`, `detail` appended, and its first non-finite cell.
    [[noreturn]] void throwNonFinite(const Field& f, const char* fieldName, int iterations,
                                     const std::string& detail = "") const;
    bool reached(double relative) const { return relative <= m_config.tolerance; }
    // Call at the end of setDensity().
    void markDensitySet() { m_hasDensity = true; }

    PoissonConfig m_config;
    const CubeGrid& m_grid;
    const Partition& m_partition;
    const BoundaryFill& m_fill;
    bool m_singular;
    PoissonLevel m_fine; // fields of the state layout; own width-1 exchanger
    Field m_b;           // rhs, projected to zero mean when singular

private:
    void checkFinite(double relative, int iterations, const Field& f, const char* fieldName) const;
    double loadRhs(const Field& rhs); // returns ||m_b||_2

    Comm m_comm;
    HaloExchanger& m_halo; // width 2, for the final ghost update of p
    double m_bNorm = 0.0;
    bool m_hasDensity = false;
};

} // namespace cubefsi
