// PoissonCoarseSolver: the direct solve of the coarsest multigrid level, n
// cells per cube. Every rank gathers the level whole and solves it with the
// same sparse Cholesky (LDL^T) factorisation: the solution is bit-identical
// on every rank and for every partition.
//
// The pressure solvers reach it through ReplicatedCoarseSolver: the coarse
// levels run on a one-rank copy whose own Multigrid (Coarsest::Direct) ends
// here, at MultigridOptions::maxDirectCells cells or one cell per cube of
// the copy. (It works on any communicator; tests also use it distributed.)
//
// The matrix is assembled from the finalised coefficients of that level
// (PoissonLevel), so it is exactly the operator the finer levels see: periodic
// faces wrap (a cube may be its own neighbour), an outflow face contributes
// 2 b / h^2 to the diagonal, a Neumann face nothing. In the singular case (no
// outflow face) the first cell of cube 0 is pinned symmetrically, the
// right-hand side is projected to zero mean and the solution shifted to zero
// mean.
//
// Cost: the factorisation is redone on every setDensity(); cheap for the
// sizes it is chosen for (<= 256 cells: 0.05 ms in 2D), it grows as N^2.5
// and would dominate beyond a few thousand unknowns, which only a copy that
// cannot be coarsened (a lattice with few factors of two) reaches.
//
// Contract. factorise() and solve() are collective (MPI_Allgatherv in global
// cube order); factorise() once per setDensity(). On return from solve() the
// first ghost layer of x is valid (neighbour values from the global solution,
// boundary ghosts by BoundaryFill).
#pragma once

#include "core/base/Comm.hpp"
#include "core/base/Types.hpp"
#include "cube/BoundaryFill.hpp"
#include "cube/CubeGather.hpp"

#include <memory>
#include <vector>

namespace cubefsi {

class CubeGrid;
class Field;
class Partition;
class PoissonLevel;

class PoissonCoarseSolver {
public:
    // kind: the boundary rule of the unknown (the levels' PoissonLevel::kind()).
    PoissonCoarseSolver(const CubeGrid& grid, const Partition& partition, const Comm& comm,
                        const BoundaryFill& fill, ScalarBoundary kind, bool singular);
    ~PoissonCoarseSolver();
    PoissonCoarseSolver(const PoissonCoarseSolver&) = delete;
    PoissonCoarseSolver& operator=(const PoissonCoarseSolver&) = delete;

    // Collective. `level` has finalised coefficients; its n is the one
    // solve() expects. Throws NumericalError when the matrix cannot be
    // factorised.
    void factorise(const PoissonLevel& level);
    // Collective. x = A^{-1} b on the level factorised last (b: interior cells).
    void solve(const Field& b, Field& x) const;

private:
    struct Factor;
    const CubeGrid& m_grid;
    const Partition& m_partition;
    const BoundaryFill& m_fill;
    ScalarBoundary m_kind;
    bool m_singular;
    int m_n = 0;     // cells per cube side of the factorised level
    int m_cells = 0; // cells per cube (n^d)
    Real m_h2 = 1.0;
    CubeGather m_gather;
    std::unique_ptr<Factor> m_factor;
};

} // namespace cubefsi
