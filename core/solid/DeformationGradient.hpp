// DeformationGradient: the deformation gradient F at cell centres from the
// marker particles' reference map (docs/method.md, steps "X to cells"
// and "F^-1 = dX/dx"), and a mask of the cells where it is known.
//
// The particles' mean displacement D = x - X and mean offset from the cell
// centre d_c are deposited with tent weights (W = sum w V_p). A cell is valid
// when W >= V_cell / 2 (fewer particles give ill-conditioned F), and there
// F^-1 = I - M_D M_x^-1, where the columns of M_x and M_D are the central
// (one-sided at the edge of the valid set, or there left to the extension
// with solid_model.edge_differences: extend) differences of x_c + d_c and D_c.
// Differencing the mean position with the same stencil makes this exact for
// any affine map however partly a cell is covered: a body at rest is
// stress-free to round-off. F is extended two cells beyond the valid set
// (mean of the known neighbours in the 3^d block) and the particles take it
// from the valid and extended cells only (ParticleTransfer::
// interpolateCellsMasked). The mask is 1 at valid cells, 2 at extended ones.
//
// A valid cell whose reconstructed det F is not within (1/k, k), k =
// kMaxCellVolumeChange = 1.5, is treated as unknown and refilled by the
// extension: the mixture is incompressible, so such a volume change is a
// reconstruction failure, not a strain. It happens at the thin edge of a
// stretched body, where a cell holding few particles is differenced
// one-sidedly with neighbours whose mean reference maps are nearly collinear
// (docs/method.md, deformation gradient). Unlike rescaling F by det F^(-1/d),
// no value is altered; the cell's F is discarded.
//
// X + wrapShift is used throughout, so periodic seams do not show. With
// several bodies a cell holds the moments of the body with the largest W
// there, and differences are taken only between cells of one body, so bodies
// in contact do not mix reference maps. The bodies are deposited a group at a
// time (BodyGroups: bodies whose deposits cannot share a cell), which gives
// the per-body deposits at the cost of one per group.
#pragma once

#include "core/solid/BodyGroups.hpp"
#include "core/state/CaseParameters.hpp"
#include "core/state/SimulationState.hpp"
#include "cube/BoundaryFill.hpp"
#include "cube/HaloExchanger.hpp"
#include "particles/Transfer.hpp"

namespace cubefsi {

class DeformationGradient {
public:
    // A cell's F is kept only where 1 / k < det F < k (see above).
    static constexpr double kMaxCellVolumeChange = 1.5;

    // layout: the solid model's one-ghost work layout; halo exchanges it.
    // bodies: the case's number of bodies.
    DeformationGradient(int bodies, EdgeDifferences edgeDifferences, SimulationState& state,
                        const CubeLayout& layout, HaloExchanger& halo, BoundaryFill& boundary,
                        const ParticleTransfer& transfer);

    // Rebuilding F and its mask from the particles takes two calls, the two
    // stages of the method (both collective):
    // the particles' mean displacement and offset per cell (X at cells) ...
    // groups: current for the particles' positions (several bodies only).
    void referenceMapToCells(const BodyGroups& groups);
    // ... then F^-1 from their differences, F, and the extension. scratch: a
    // one-component field of the work layout whose contents may be destroyed.
    void differentiate(Field& scratch);

    // F at cells, row-major dim x dim, zero where unknown; ghosts valid.
    const Field& values() const { return m_defGrad; }
    // 1 at valid cells, 2 at extended ones, 0 where F is unknown; ghosts valid.
    const Field& mask() const { return m_mask; }
    // X at cell centres where the cell has particles, 0 elsewhere (local):
    // X at the particles' mean position, x_c + d_c - D_c. out: dim
    // components, the state's layout.
    void referenceMapAtCells(Field& out) const;

private:
    void depositBodies(BodySelection select, Field& weight, Field& moments);
    void keepHeaviestBody(const BodyGroups& groups, int group, const Field& groupWeight,
                          const Field& groupMoments);
    void differenceCells(Field& nextMask);
    void extend(Field& scratch);

    SimulationState& m_state;
    HaloExchanger& m_halo;
    BoundaryFill& m_boundary;
    const ParticleTransfer& m_transfer;
    int m_dim;
    int m_bodies;
    bool m_centralOnly; // edge_differences: extend

    Field m_weight;                    // sum w V
    Field m_moments;                   // D_c (dim components), then d_c (dim)
    Field m_owner;                     // body whose map a cell holds (several bodies only)
    Field m_bodyWeight, m_bodyMoments; // one group's deposits (several bodies only)
    Field m_mask;
    Field m_defGrad;
    ParticleValues m_displacement; // per particle: D, then x - cubeLo
};

} // namespace cubefsi
