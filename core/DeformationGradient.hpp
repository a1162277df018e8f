// DeformationGradient: the deformation gradient F at cell centres from the
// marker particles' reference map (DESIGN.md section 5, steps "X to cells"
// and "F^-1 = dX/dx"), with a support in [0, 1] that says how far each
// cell's F is to be trusted.
//
// The particles' mean displacement D = x - X and mean offset from the cell
// centre d_c are deposited with tent weights (W = sum w V_p), so
// F^-1 = I - M_D M_x^-1, where column b of M_x and M_D is the difference
// s+ (q+ - q0) + s- (q0 - q-) of x_c + d_c and of D_c along axis b, with the
// neighbours' supports s+- as weights: central between fully supported
// cells, one-sided where one neighbour has none. Exact for any affine map
// however partly a cell is covered (a body at rest is stress-free to
// round-off). A cell's own support is 0 below W = V_cell / 2 (fewer particles
// give ill-conditioned F), 1 from 0.7 V_cell, smooth in between, times
// min(1, s+ + s-) per axis. Because every weight is continuous in W, F at the
// particles does not jump when a cell gains or loses particles or a
// difference changes from central to one-sided (S4: the largest one-step
// change of the energy sum 1.07 % -> 0.30 %).
//
// Two extension passes then reach beyond the supported cells: a cell with
// support s < 1 becomes s F + (1 - s) (support-weighted mean of its 3^d
// block), its support min(1, s + the neighbours' supports). Particles take F
// from the cells with tent weights times the support
// (ParticleTransfer::interpolateCellsMasked).
//
// X + wrapShift is used throughout, so periodic seams do not show. With
// several bodies a cell holds the moments of the body with the largest W
// there, and differences are taken only between cells of one body, so bodies
// in contact do not mix reference maps.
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
    // X at the particles' mean position, x_c + d_c - D_c. out: dim
    // components, the state's layout.
    void referenceMapAtCells(Field& out) const;

private:
    void depositDisplacements();
    void depositBody(int body, Field& weight, Field& moments);
    void keepHeaviestBody(int body, const Field& bodyWeight, const Field& bodyMoments);
    void differenceCells(Field& nextSupport);
    void extend(Field& scratch);

    SimulationState& m_state;
    HaloExchanger& m_halo;
    BoundaryFill& m_boundary;
    const ParticleTransfer& m_transfer;
    int m_dim;
    int m_bodies;

    Field m_weight;                    // sum w V
    Field m_moments;                   // D_c (dim components), then d_c (dim)
    Field m_owner;                     // body whose map a cell holds (several bodies only)
    Field m_bodyWeight, m_bodyMoments; // one body's deposits (several bodies only)
    Field m_support;
    Field m_defGrad;
    ParticleValues m_displacement; // per particle: D, then (difference) x - cubeLo
    std::vector<Real> m_extension; // one extension pass's new cells: offset, then F
};

} // namespace cubefsi
