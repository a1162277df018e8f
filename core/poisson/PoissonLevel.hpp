// PoissonLevel: the discrete variable-coefficient Poisson operator on one level
// of the cube mesh (n cells per cube side, cell size h), with the kernels every
// pressure solver is built from: red-black relaxation, residual, operator
// application and per-cube partial sums.
//
// Storage. Face coefficients b_f live in `coupling` (one component per axis,
// layout {dim, n, 1}): component a at cell (i, j, k) is the face between the
// cell and its low neighbour along a, so the high face of cell n-1 is index n.
// The operator of cell c is
//     (A x)_c = ( sum_f coupling_f x_nb(f) - diagonal_c x_c ) / h^2.
// Faces on a non-periodic domain boundary are folded in exactly: their
// coupling is zero, a Neumann face adds nothing to the diagonal, a Dirichlet
// face adds 2 b_f (the odd mirror x_ghost = -x_c). Which faces are Dirichlet
// is the level's ScalarBoundary kind (scalarFaceIsDirichlet): for the
// pressure the outflow faces, for a velocity component its walls. Hence kernels
// never read ghosts beyond the domain, and relaxation is exact Gauss-Seidel at
// the boundary too; ghosts there are still boundary-filled (interpolation and
// the caller's output need them).
//
// An optional cell term alpha_c >= 0 makes the operator a Helmholtz one,
//     (A x)_c = ( sum_f coupling_f x_nb(f) - (diagonal_c + alpha_c h^2) x_c ) / h^2,
// (the implicit viscous step); a coarse cell's alpha is the mean of its
// children's, so every level discretises the same alpha x.
//
// Setting coefficients takes two passes so coarse levels can average the raw
// fine boundary coefficients: setRawFromDensity / setRawFromFiner on every
// level first, then finalise() on every level.
//
// Contract. Everything is local except exchange() and globalSum(), which are
// collective. x, b and r fields must have layout() (fieldGhost ghost layers);
// kernels read only the first ghost layer of x, which must be valid (exchanged)
// across cube faces.
#pragma once

#include "core/base/Types.hpp"
#include "cube/BoundaryFill.hpp"
#include "cube/Field.hpp"
#include "cube/HaloExchanger.hpp"

#include <vector>

namespace cubefsi {

class CubeGrid;
class Partition;

class PoissonLevel {
public:
    // n: cells per cube side on this level; fieldGhost: ghost layers of the
    // fields solved on this level (kGhostWidth on the finest, 1 below);
    // h: the cell size of this level; kind: the boundary rule of the
    // unknown (the pressure's unless told).
    PoissonLevel(const CubeGrid& grid, const Partition& partition, const Comm& comm,
                 const BoundaryFill& fill, int n, int fieldGhost, Real h,
                 ScalarBoundary kind = ScalarBoundary::Pressure);
    PoissonLevel(const PoissonLevel&) = delete;
    PoissonLevel& operator=(const PoissonLevel&) = delete;

    const CubeLayout& layout() const { return m_layout; }
    int dim() const { return m_layout.dim; }
    int n() const { return m_layout.n; }
    Real h() const { return m_h; }
    int numCubes() const { return m_numCubes; }
    const CubeGrid& grid() const { return m_grid; }
    const Partition& partition() const { return m_partition; }
    ScalarBoundary kind() const { return m_kind; }

    // Raw face coefficients 2 / (rho_L + rho_R) on every face, boundary faces
    // included (density: any layout with n cells, first ghost layer valid).
    void setRawFromDensity(const Field& density);
    // Raw coefficient of a coarse face = mean of the 2^(d-1) raw fine faces it
    // covers, and the cell term (if the finer level has one) the mean of the
    // 2^d children. `finer` must still hold raw coefficients (not finalised).
    void setRawFromFiner(const PoissonLevel& finer);
    // Folds the boundary faces into the diagonal (see above).
    void finalise();

    // One colour (0: global (i+j+k) even, 1: odd) of SOR with factor omega
    // (1 = Gauss-Seidel). Only cells of that colour change; ghosts are stale
    // afterwards.
    void relax(Field& x, const Field& b, int colour, Real omega) const;
    // r = b - A x on the interior.
    void residual(const Field& x, const Field& b, Field& r) const;
    // q = A x on the interior.
    void apply(const Field& x, Field& q) const;

    // Per-cube partial sums in local cube order (to be fed to globalSum).
    // sum over cells of (b - shift - A x)^2
    std::vector<double> residualSquares(const Field& x, const Field& b, Real shift) const;
    // sum of (f - shift)^2, sum of f, sum of a*b
    std::vector<double> squares(const Field& f, Real shift) const;
    std::vector<double> sums(const Field& f) const;
    std::vector<double> dots(const Field& a, const Field& b) const;

    // Collective. Partition-independent sum of per-cube partials.
    double globalSum(const std::vector<double>& perCube) const;
    // Collective. Exchanges the first ghost layer of x and boundary-fills it
    // (pressure kind). Fills only one layer, also on the finest level.
    void exchange(Field& x);
    // Local. Boundary-fills the first ghost layer of x (pressure kind): the
    // ghosts beyond domain faces, not those of neighbour cubes.
    void fillBoundary(Field& x) const;

    const Field& coupling() const { return m_coupling; }
    // The face coefficients for a caller that sets the raw ones itself (a
    // replicated copy's finest level); finalise() must follow.
    Field& rawCoupling() { return m_coupling; }
    // The cell term alpha (layout {dim, n, 1}); the first call allocates it
    // (a level without one is a Poisson operator). finalise() must follow a
    // change.
    Field& rawCellTerm();
    bool hasCellTerm() const { return m_cellTerm.numCubes() > 0; }
    const Field& cellTerm() const { return m_cellTerm; }
    // Includes alpha h^2 after finalise().
    const Field& diagonal() const { return m_diagonal; }
    // Local. max over this rank's cells of sum_f coupling_f / diagonal_c, the
    // contraction of the Jacobi iteration (finalised coefficients).
    double maxJacobiContraction() const;

private:
    void checkLayout(const Field& f, const char* what) const;

    const CubeGrid& m_grid;
    const Partition& m_partition;
    Comm m_comm;
    const BoundaryFill& m_fill;
    ScalarBoundary m_kind;
    CubeLayout m_layout;
    Real m_h;
    int m_numCubes;
    Field m_coupling; // dim components, layout {dim, n, 1}
    Field m_diagonal; // layout {dim, n, 1}
    Field m_invDiagonal;
    Field m_cellTerm; // no cubes: no cell term
    std::vector<int> m_parity;
    HaloExchanger m_halo; // width 1 on layout()
};

} // namespace cubefsi
