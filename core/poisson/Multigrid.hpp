// Multigrid: the geometric V-cycle shared by the `multigrid` and `mgcg`
// pressure solvers. Levels live inside each cube: n = N, N/2, ... cells per
// cube side (N a power of two), h_l = h 2^l, one ghost layer below the finest
// level. Coarse coefficients average the fine faces they cover (see
// PoissonLevel::setRawFromFiner). Each level has its own width-1
// HaloExchanger; the case's pressure BoundaryFill serves every level (it
// takes the layout from the field).
//
// The coarsest level, the first below the finest small enough to replicate
// (MultigridOptions: max(256, min(4096, finest / 64)) cells in all) or else
// one cell per cube (the cube lattice), is solved on a copy every rank holds
// (ReplicatedCoarseSolver),
// which continues the same V-cycle on larger cubes down to maxDirectCells
// cells and an LDL^T solve (PoissonCoarseSolver). That copy is itself a
// Multigrid whose coarsest level is solved directly (Coarsest::Direct).
//
// One V-cycle for A x = b on the finest level: nu1 red-black sweeps (red,
// black), residual, restriction (average of the children, or the transpose of
// the prolongation), recursion with a zero coarse guess, bilinear/trilinear
// prolongation of the correction, nu2 sweeps in reversed colour order (black,
// red), so that pre- and post-smoothing are adjoint.
//
// Contract. setDensity(), setOperatorFromRawFinest() and vcycle() are
// collective. vcycle() takes x with a valid first ghost layer (exchanged +
// boundary-filled) and returns it updated with the first ghost layer valid
// again; b's interior is read. Both have the finest level's layout. The
// finest PoissonLevel is owned by the caller and must outlive the Multigrid.
#pragma once

#include "core/base/Types.hpp"
#include "core/poisson/PoissonCoarseSolver.hpp"
#include "core/poisson/PoissonLevel.hpp"
#include "core/state/CaseParameters.hpp"
#include "cube/Field.hpp"

#include <memory>
#include <vector>

namespace cubefsi {

class BoundaryFill;
class Comm;
class ReplicatedCoarseSolver;

struct MultigridOptions {
    // Average: mean of the 2^d children (the better stand-alone V-cycle).
    // Transposed: (1/2^d) P^T of the bilinear/trilinear prolongation, which
    // makes the V-cycle a symmetric operator (needed as a CG preconditioner;
    // with Average, CG loses conjugacy and needs 2-4 times the iterations).
    enum class Restriction { Average, Transposed };

    // Defaults: the case keys poisson.multigrid_sweeps and multigrid_omega
    // (CaseParameters.hpp says why these values).
    int preSmoothing =
        PoissonConfig{}.multigridSweeps; // nu1: red-black sweeps before the coarse correction
    int postSmoothing = PoissonConfig{}.multigridSweeps; // nu2: sweeps after it
    Real omega = PoissonConfig{}.multigridOmega;         // relaxation factor of the smoother
    Restriction restriction = Restriction::Average;
    // How the coarsest level is solved: on a replicated copy (the pressure
    // solvers), or directly (the copy itself, and tests of the direct solve).
    enum class Coarsest { Replicated, Direct };
    Coarsest coarsest = Coarsest::Replicated;
    // Replicated: the distributed levels stop at the first level below the
    // finest with at most max(maxDirectCells, min(replicateBelowCells,
    // finest / replicateBelowFraction)) cells in the whole domain (or at one
    // cell per cube). Both from global sizes, so the hierarchy does not
    // depend on the number of ranks. The measurements behind the defaults:
    // docs/method.md (multigrid coarse levels).
    int replicateBelowCells = 4096;
    int replicateBelowFraction = 64;
    // Replicated: V-cycles of the copy per coarse solve while the copy has
    // at most replicateBelowCells cells; one beyond (the cube lattice of a
    // large mesh, where the copy's work grows with the mesh).
    int coarseCycles = 2;
    // Direct: the coarsening stops at the first level (the finest included)
    // with at most this many cells. The LDL^T is refactorised on every
    // setDensity(), which is why the level is kept small (docs/method.md).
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
    ~Multigrid();
    Multigrid(const Multigrid&) = delete;
    Multigrid& operator=(const Multigrid&) = delete;

    // Collective. Face coefficients of every level from the density (first
    // ghost layer valid), then the coarsest level's solver.
    void setDensity(const Field& density);
    // Collective. The same from the finest level's raw coefficients, set by
    // the caller (PoissonLevel::rawCoupling()).
    void setOperatorFromRawFinest();
    // Collective. One V-cycle (see above).
    void vcycle(Field& x, const Field& b);

    // Levels of the whole hierarchy, the finest to the directly solved one
    // (those of a replicated copy included).
    int numLevels() const;
    // Levels solved distributed (the coarsest one, gathered for the copy or
    // solved directly, included).
    int numDistributedLevels() const { return static_cast<int>(m_coarse.size()) + 1; }
    const MultigridOptions& options() const { return m_options; }
    // The copy of the coarse levels (null for Coarsest::Direct).
    const ReplicatedCoarseSolver* replicated() const { return m_replicated.get(); }

private:
    PoissonLevel& level(int l) {
        return l == 0 ? m_fine : *m_coarse[static_cast<std::size_t>(l - 1)];
    }
    int coarsest() const { return numDistributedLevels() - 1; }
    void cycle(int l, Field& x, const Field& b);
    void smooth(PoissonLevel& lev, Field& x, const Field& b, int sweeps, int firstColour);

    PoissonLevel& m_fine;
    MultigridOptions m_options;
    std::vector<std::unique_ptr<PoissonLevel>> m_coarse;  // levels 1..L
    std::vector<Field> m_x;                               // levels 1..L: corrections
    std::vector<Field> m_b;                               // levels 1..L: restricted residuals
    std::vector<Field> m_r;                               // levels 0..L-1: residuals
    std::unique_ptr<ReplicatedCoarseSolver> m_replicated; // Coarsest::Replicated
    std::unique_ptr<PoissonCoarseSolver> m_direct;        // Coarsest::Direct
};

} // namespace cubefsi
