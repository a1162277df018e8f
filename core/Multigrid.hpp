// Multigrid: the geometric V-cycle shared by the `multigrid` and `mgcg`
// pressure solvers. Levels live inside each cube: n = N, N/2, ... cells per
// cube side (N a power of two), h_l = h 2^l, one ghost layer below the finest
// level. Coarse coefficients average the fine faces they cover (see
// PoissonLevel::setRawFromFiner). The coarsest level, the first below the
// finest with at most maxDirectCells cells in all or else one cell per cube
// (the cube lattice), is solved directly on every rank (PoissonCoarseSolver).
// Each level
// has its own width-1 HaloExchanger; the case's pressure BoundaryFill serves
// every level (it takes the layout from the field).
//
// One V-cycle for A x = b on the finest level: nu1 red-black sweeps (red,
// black), residual, restriction (average of the children, or the transpose of
// the prolongation), recursion with a zero coarse guess, bilinear/trilinear
// prolongation of the correction, nu2 sweeps in reversed colour order (black,
// red), so that pre- and post-smoothing are adjoint.
//
// Contract. setDensity() and vcycle() are collective. vcycle() takes x with a
// valid first ghost layer (exchanged + boundary-filled) and returns it updated
// with the first ghost layer valid again; b's interior is read. Both have the
// finest level's layout. The finest PoissonLevel is owned by the caller and
// must outlive the Multigrid.
#pragma once

#include "core/CaseParameters.hpp"
#include "core/PoissonCoarseSolver.hpp"
#include "core/PoissonLevel.hpp"
#include "core/base/Types.hpp"
#include "cube/Field.hpp"

#include <memory>
#include <vector>

namespace cubefsi {

class BoundaryFill;
class Comm;

struct MultigridOptions {
    // Average: mean of the 2^d children (the better stand-alone V-cycle).
    // Transposed: (1/2^d) P^T of the bilinear/trilinear prolongation, which
    // makes the V-cycle a symmetric operator (needed as a CG preconditioner;
    // with Average, CG loses conjugacy and needs 2-4 times the iterations).
    enum class Restriction { Average, Transposed };

    // Defaults: the case keys poisson.multigrid_sweeps and multigrid_omega
    // (CaseParameters.hpp says why these values).
    int preSmoothing = PoissonConfig{}.multigridSweeps;  // nu1: red-black sweeps before the coarse correction
    int postSmoothing = PoissonConfig{}.multigridSweeps; // nu2: sweeps after it
    Real omega = PoissonConfig{}.multigridOmega;         // relaxation factor of the smoother
    Restriction restriction = Restriction::Average;
    // The coarsening stops at the first level with at most this many cells
    // in the whole domain. The replicated LDL^T is refactorised on every
    // setDensity(): measured 0.05 ms for 256 cells (2D), 0.66 ms for 1024,
    // against ~4 ms for a whole B1 step at 2 ranks.
    int maxDirectCells = 256;

    static MultigridOptions fromConfig(const PoissonConfig& config) {
        MultigridOptions o;
        o.preSmoothing = o.postSmoothing = config.multigridSweeps;
        o.omega = config.multigridOmega;
        return o;
    }
};

class Multigrid {
public:
    // Throws InputError unless the cells per cube are a power of two.
    Multigrid(PoissonLevel& fine, const Comm& comm, const BoundaryFill& fill, bool singular,
              const MultigridOptions& options);

    // Collective. Face coefficients of every level from the density (first
    // ghost layer valid), then the factorisation of the coarsest level.
    void setDensity(const Field& density);
    // Collective. One V-cycle (see above).
    void vcycle(Field& x, const Field& b);

    int numLevels() const { return static_cast<int>(m_coarse.size()) + 1; }
    const MultigridOptions& options() const { return m_options; }

private:
    PoissonLevel& level(int l) {
        return l == 0 ? m_fine : *m_coarse[static_cast<std::size_t>(l - 1)];
    }
    void cycle(int l, Field& x, const Field& b);
    void smooth(PoissonLevel& lev, Field& x, const Field& b, int sweeps, int firstColour);

    PoissonLevel& m_fine;
    MultigridOptions m_options;
    std::vector<std::unique_ptr<PoissonLevel>> m_coarse; // levels 1..L
    std::vector<Field> m_x;                              // levels 1..L: corrections
    std::vector<Field> m_b;                              // levels 1..L: restricted residuals
    std::vector<Field> m_r;                              // levels 0..L-1: residuals
    PoissonCoarseSolver m_coarsest;
};

} // namespace cubefsi
