// CellWallContact: the wall part of the contact evaluated on the mesh
// (contact.walls: cells; docs/method.md, "Contact").
//
// Every cell of the rows within the range r = contact.range h of a wall
// (Wall and Slip faces) pushes the bodies whose solid is in it away from
// that wall with
//     k_b A(phi) (1 - g / r)^2 phi_b / phi,   k_b = contact.stiffness G_b h^(d-1),
// g = row h the distance from the wall to the cell's near face, phi the
// solid fraction of all bodies, phi_b body b's share, and A a cubic smooth
// step from 0 at kNoPushFraction to 1 at kFullPushFraction.
//
// Why on the mesh: phi is the particles' quadratic B-spline deposit, which
// changes continuously (with a continuous slope) as they move, so the force
// on a body resting on a wall does too. Evaluated at the particles, it is
// carried by the few particles nearest to the wall and jumps as each one
// enters the range or drifts across the solid fraction that counts it as
// part of the body; such jumps set the disc of S5 bouncing on the floor.
// A lone particle deposits at most 0.14 of a cell at 2 particles per cell
// and direction in 2D (less in 3D), below kNoPushFraction, so a particle
// the flow strands at a wall does not push its body.
//
// The sums are exact (ExactSum), so the forces do not depend on the
// partition.
#pragma once

#include "core/base/ExactSum.hpp"
#include "core/solid/BodyGroups.hpp"
#include "core/state/CaseParameters.hpp"
#include "core/state/SimulationState.hpp"
#include "cube/Field.hpp"

#include <array>
#include <vector>

namespace cubefsi {

class CellWallContact {
public:
    static constexpr double kNoPushFraction = 0.2;
    static constexpr double kFullPushFraction = 0.6;
    // A(phi): 0 up to kNoPushFraction, 1 from kFullPushFraction, a cubic
    // smooth step between.
    static double pushFraction(double phi);

    CellWallContact(const std::vector<SolidConfig>& solids, const ContactConfig& contact,
                    const BoundaryConfig& boundary, const SimulationState& state);

    // Adds the wall pushes of the rows' cells to sums[3 b + a] (3 per body).
    // phi: the solid fraction of all bodies (cell-centred, fractions of a
    // cell). One body: groups = nullptr, and phiGroup is phi. Several:
    // phiGroup is the deposit of group `group` of `groups` alone, each
    // cell's share going to that group's body there
    // (BodyGroups::depositingBody); the caller runs every group that has a
    // body near a wall, so several bodies cost a deposit per such group.
    void add(const Field& phi, const Field& phiGroup, const BodyGroups* groups, int group,
             std::vector<ExactSum>& sums) const;
    // Whether particles in the box [lo, hi] can deposit into the rows of a
    // wall (within the rows, rounded up to cells, and the kernel's 1.5 h);
    // a group none of whose bodies' boxes can is left out.
    bool reachesRows(const Vec3& lo, const Vec3& hi) const;

private:
    const SimulationState& m_state;
    double m_range;                  // r, length
    std::vector<double> m_stiffness; // per body: k_b
    std::array<bool, kNumFaces> m_wall{};
};

} // namespace cubefsi
