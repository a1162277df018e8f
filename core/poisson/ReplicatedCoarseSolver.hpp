// ReplicatedCoarseSolver: the coarse levels of the pressure multigrid, run on
// a copy of the mesh that every rank holds whole.
//
// Why. Distributed, a coarse level is all latency: each red-black sweep is
// two halo exchanges for a handful of cells per rank. And at one cell per
// cube (the cube lattice) a large mesh still has 10^4-10^5 unknowns, too many
// for the direct solve the coarsest level used to get (its replicated LDL^T
// factorisation, redone on every density change, grew as N^2.5 in the cubes).
// So Multigrid stops distributing at the first level below the finest with at
// most max(256, min(4096, finest / 64)) cells in all (MultigridOptions; or at
// one cell per cube), and this class takes over from there:
//   - it gathers that level on every rank (CubeGather, global cube order)
//     into a copy on MPI_COMM_SELF whose cubes are as large as the level
//     allows: m cells per side, m the largest power of two dividing the
//     level's global cell count along every axis (one cube for a 2^k mesh);
//   - the copy is a Multigrid of its own, with the same smoother, sweeps and
//     restriction, coarsened to MultigridOptions::maxDirectCells cells (or
//     one cell per cube of the copy) and solved there by LDL^T
//     (PoissonCoarseSolver);
//   - a coarse solve is options.coarseCycles V-cycles of the copy from zero
//     (one when the copy is solved directly or is larger than
//     replicateBelowCells, as the lattice of a large mesh is).
// The copy is the operator of the distributed levels: its finest level takes
// the gathered level's raw face coefficients (before finalise()), so it
// coarsens and folds boundary faces by the same rules, and its cells are
// coloured by the same global parity. The copy and its result are
// bit-identical on every rank and for every partition.
//
// Cost per coarse solve: one MPI_Allgatherv of the level's right-hand side,
// the copy's V-cycles (every rank the same work), no halo message.
//
// Contract. setOperator() and solve() are collective. setOperator(level):
// `level` holds raw coefficients (setRawFromDensity / setRawFromFiner done,
// finalise() not yet). solve(b, x): reads b's interior; on return x's
// interior and first ghost layer are valid (neighbour values from the copy,
// ghosts beyond domain faces boundary-filled).
#pragma once

#include "core/base/Comm.hpp"
#include "core/base/Types.hpp"
#include "core/poisson/Multigrid.hpp"
#include "core/poisson/PoissonLevel.hpp"
#include "cube/BoundaryFill.hpp"
#include "cube/CubeGather.hpp"
#include "cube/CubeGrid.hpp"
#include "cube/Field.hpp"
#include "cube/Partition.hpp"

#include <cstddef>
#include <memory>
#include <vector>

namespace cubefsi {

class ReplicatedCoarseSolver {
public:
    // `layout` and `h`: the gathered level's field layout and cell size.
    ReplicatedCoarseSolver(const CubeGrid& grid, const Partition& partition, const Comm& comm,
                           const BoundaryFill& fill, ScalarBoundary kind, bool singular,
                           const CubeLayout& layout, Real h, const MultigridOptions& options);
    ~ReplicatedCoarseSolver();
    ReplicatedCoarseSolver(const ReplicatedCoarseSolver&) = delete;
    ReplicatedCoarseSolver& operator=(const ReplicatedCoarseSolver&) = delete;

    void setOperator(const PoissonLevel& level);
    void solve(const Field& b, Field& x);

    // Levels of the copy, its finest (the gathered level) included.
    int numLevels() const;
    // The copy's mesh (one rank) and V-cycles per coarse solve.
    const CubeGrid& copyGrid() const { return m_copyGrid; }
    int coarseCycles() const { return m_coarseCycles; }

private:
    void buildIndexMaps();
    // The interior of a level field (one component) into the same cells of a
    // copy field; m_cellToCopy's indices hold for any copy field of the copy's
    // finest layout (b, x and the cell term share it).
    void gatherCells(const Field& f, Field& copy);

    const CubeGrid& m_grid;
    const Partition& m_partition;
    const BoundaryFill& m_fill;
    ScalarBoundary m_kind;
    CubeLayout m_layout; // of the gathered level
    int m_coarseCycles;
    CubeGather m_gather;

    Comm m_self;
    CubeGrid m_copyGrid;
    Partition m_copyPartition;
    BoundaryFill m_copyFill;
    PoissonLevel m_copyFine;
    std::unique_ptr<Multigrid> m_copy;
    Field m_copyB;
    Field m_copyX;

    // Gathered b (global cube order, cells k, j, i) -> index into m_copyB.data().
    std::vector<std::size_t> m_cellToCopy;
    // Gathered raw coefficients -> the copy's finest coupling, one entry per
    // copy face: (index into the coupling's data, index into the gathered values).
    std::vector<std::size_t> m_faceDst;
    std::vector<std::size_t> m_faceSrc;
    // x on this rank (interior and first ghost layer, inside the domain) <- copy.
    std::vector<std::size_t> m_scatterDst;
    std::vector<std::size_t> m_scatterSrc;
    std::vector<double> m_mine;
    std::vector<double> m_all;
};

} // namespace cubefsi
