// PoissonCoarseSolver: the direct solve of the coarsest multigrid level, n
// cells per cube (n = 1: the cube lattice itself). It is too small to be
// worth distributing and too coupled to be relaxed, so every rank gathers it
// whole and solves it with the same sparse Cholesky (LDL^T) factorisation:
// the solution is bit-identical on every rank and for every partition.
//
// Multigrid stops coarsening at the first level whose whole problem has at
// most MultigridOptions::maxDirectCells cells, or at one cell per cube. On a
// small lattice this removes the levels below it, whose smoothing sweeps are
// all latency (13 halo exchanges per level and V-cycle with 3 sweeps).
//
// The matrix is assembled from the finalised coefficients of that level
// (PoissonLevel), so it is exactly the operator the finer levels see: periodic
// faces wrap (a cube may be its own neighbour), an outflow face contributes
// 2 b / h^2 to the diagonal, a Neumann face nothing. In the singular case (no
// outflow face) the first cell of cube 0 is pinned symmetrically, the
// right-hand side is projected to zero mean and the solution shifted to zero
// mean.
//
// Cost: the factorisation is replicated on every rank and redone on every
// setDensity(); cheap for the problems it is chosen for (up to a few thousand
// unknowns), it would dominate for 3D lattices of 10^4-10^5 cubes, where a
// distributed coarse solve (or further coarsening of the lattice) is needed.
//
// Contract. factorise() and solve() are collective (MPI_Allgatherv in global
// cube order); factorise() once per setDensity(). On return from solve() the
// first ghost layer of x is valid (neighbour values from the global solution,
// boundary ghosts by BoundaryFill).
#pragma once

#include "core/base/Comm.hpp"
#include "core/base/Types.hpp"

#include <memory>
#include <vector>

namespace cubefsi {

class BoundaryFill;
class CubeGrid;
class Field;
class Partition;
class PoissonLevel;

class PoissonCoarseSolver {
public:
    PoissonCoarseSolver(const CubeGrid& grid, const Partition& partition, const Comm& comm,
                        const BoundaryFill& fill, bool singular);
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
    // All ranks' per-cube values (valuesPerCube each, local cube order) in
    // global cube order.
    std::vector<double> gather(const std::vector<double>& mine, int valuesPerCube) const;

    struct Factor;
    const CubeGrid& m_grid;
    const Partition& m_partition;
    Comm m_comm;
    const BoundaryFill& m_fill;
    bool m_singular;
    int m_n = 0;     // cells per cube side of the factorised level
    int m_cells = 0; // cells per cube (n^d)
    Real m_h2 = 1.0;
    std::vector<int> m_cubeOfSlot;  // gathered slot (rank-major) -> cube id
    std::vector<int> m_cubesOfRank; // per rank
    std::unique_ptr<Factor> m_factor;
};

} // namespace cubefsi
