// DeformationGradient: the deformation gradient F at cell centres from the
// marker particles' reference map (DESIGN.md section 5, steps "X to cells"
// and "F^-1 = dX/dx"), with the support that says how far each cell's F can
// be trusted. Two reconstructions (key solid_model.deformation_gradient):
//
// difference (default): the particles' mean displacement D = x - X and mean
//   offset from the centre d_c are deposited with tent weights; with
//   W = sum w V_p the cell is valid when W >= V_cell / 2, and
//   F^-1 = I - M_D M_x^-1, where the columns of M_x and M_D are the central
//   (one-sided at the edge of the valid set) differences of x_c + d_c and D_c.
//   Exact for any affine map however partly a cell is covered; the support is
//   0 or 1, and it switches (central / one-sided / invalid) as particles move.
//
// fit: a local weighted least-squares fit D ~ D_c + grad D (x - x_c) over the
//   particles within 3/2 cells (quadratic B-spline weights,
//   ParticleTransfer::depositFitMoments), F^-1 = I - grad D. Also exact for
//   affine maps, and continuous in the particle positions: the support is a
//   smooth function of the cell's weight (full from half a cell of particles,
//   none below a quarter) and of its particles' spread, so F does not jump
//   as particles cross cells. Measured in S4 (README): one-step jumps of the
//   energy sum 1.07 % -> 0.05 %, but it needs artificial viscosity >= 0.2 to
//   stay stable (a grid mode grows at 0.15).
//
// Both then extend F two passes beyond the supported cells: a cell with
// support s < 1 becomes s F + (1 - s) (support-weighted mean of its 3^d
// block), its support min(1, s + the neighbours' support). For 0/1 supports
// this is the mean of the known neighbours. Particles take F from the cells
// with tent weights times the support (ParticleTransfer::interpolateCellsMasked).
//
// X + wrapShift is used throughout, so periodic seams do not show. With
// several bodies a cell holds the moments of the body with the largest W
// there, and only that body's map, so bodies in contact are not mixed; the
// difference scheme also differences only between cells of one body.
#pragma once

#include "core/CaseParameters.hpp"
#include "core/SimulationState.hpp"
#include "cube/BoundaryFill.hpp"
#include "cube/HaloExchanger.hpp"
#include "particles/Transfer.hpp"

#include <vector>

namespace cubefsi {

class DeformationGradient {
public:
    // layout: the solid model's one-ghost work layout; halo exchanges it.
    DeformationGradient(const CaseConfig& config, SimulationState& state, const CubeLayout& layout,
                        HaloExchanger& halo, BoundaryFill& boundary,
                        const ParticleTransfer& transfer);

    // Rebuilds F and its support from the particles (collective). scratch: a
    // one-component field of the work layout whose contents may be destroyed.
    void rebuild(Field& scratch);

    // F at cells, row-major dim x dim, zero where unknown; ghosts valid.
    const Field& values() const { return m_defGrad; }
    // Support in [0, 1] after the extension (0: unknown); ghosts valid.
    const Field& support() const { return m_support; }
    // X at cell centres where the cell has particles, 0 elsewhere (local):
    // the fit's x_c - D_c where it has support, else X at the particles' mean
    // position x_c + d_c - D_c. out: dim components, the state's layout.
    void referenceMapAtCells(Field& out) const;

private:
    int momentComponents() const;
    void depositDisplacements();
    void depositBody(int body, Field& weight, Field& moments);
    void keepHeaviestBody(int body, const Field& bodyWeight, const Field& bodyMoments);
    void differenceCells(Field& nextSupport);
    void fitCells();
    void extend(Field& scratch);

    DeformationGradientMethod m_method;
    SimulationState& m_state;
    HaloExchanger& m_halo;
    BoundaryFill& m_boundary;
    const ParticleTransfer& m_transfer;
    int m_dim;
    int m_bodies;

    // difference: weight sum w V, then D_c (dim) and d_c (dim) per cell.
    // fit: the moments (FitMomentLayout{dim, dim}) in m_moments, no weight.
    Field m_weight;
    Field m_moments;
    Field m_owner;                     // body whose map a cell holds (several bodies only)
    Field m_bodyWeight, m_bodyMoments; // one body's deposits (several bodies only)
    Field m_support;
    Field m_defGrad;
    ParticleValues m_displacement; // per particle: D, then (difference) x - cubeLo
    std::vector<Real> m_extension; // one extension pass's new cells: offset, then F
};

} // namespace cubefsi
