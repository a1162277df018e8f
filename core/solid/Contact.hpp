// Contact: the bodies' gaps (to the walls and to each other) and, with key
// contact, the short-range repulsion between them, as of the particles now
// (docs/method.md, "Contact"). One stage of the step when contact is on,
// after the stress and before the solid reaches the mesh; without contact
// the gaps are still measured for the monitors, when asked for.
//
// The solid fraction of all bodies at the particles comes from their own
// positions (not the last phi on the mesh, which a restart does not hold):
// BodyContact counts only the particles attached to a body's continuum.
// With contact.walls: cells the wall forces come from the mesh rows
// (CellWallContact), a deposit per group of bodies that reaches them.
#pragma once

#include "core/base/Comm.hpp"
#include "core/solid/BodyContact.hpp"
#include "core/solid/CellWallContact.hpp"
#include "core/solid/SolidWorkspace.hpp"
#include "core/state/CaseParameters.hpp"
#include "core/state/SimulationState.hpp"
#include "cube/BoundaryFill.hpp"

#include <vector>

namespace cubefsi {

class Contact {
public:
    Contact(const std::vector<SolidConfig>& solids, const ContactConfig& contact,
            const BoundaryConfig& boundary, const SimulationState& state, const Comm& comm,
            SolidWorkspace& work, BoundaryFill& fill);

    bool forcesOn() const { return m_forcesOn; }
    // Gaps and forces of the particles now (collective). `moves` names the
    // particles' state (ParticleMotion::moves()); current() tells whether
    // the last update was for it.
    void update(long long moves);
    bool current(long long moves) const { return m_updatedAt == moves; }
    // Forgets the last update (the particles changed without a move).
    void invalidate() { m_updatedAt = kNever; }

    // Per body, after update(): the smallest gap to a wall and to another
    // body (BodyContact::kNone when none is within reach), the total contact
    // force (zero with contact off) and that force per unit of the body's
    // volume, F_b / V_b (summed exactly: the same on every partition).
    const std::vector<double>& wallGaps() const { return m_bodies.wallGaps(); }
    const std::vector<double>& bodyGaps() const { return m_bodies.bodyGaps(); }
    const std::vector<Vec3>& forces() const { return m_bodies.forces(); }
    const std::vector<Vec3>& forcePerVolume() const { return m_forcePerVolume; }

private:
    static constexpr long long kNever = -1;

    // phi of the selected bodies at the cells (fractions of a cell), folded
    // and complete, ghosts not exchanged (collective).
    void depositFraction(BodySelection select, Field& phi);
    // Per body: the wall forces of contact.walls: cells (collective).
    std::vector<Vec3> cellWallForces();
    void forcesPerVolume();

    const SimulationState& m_state;
    Comm m_comm;
    SolidWorkspace& m_work;
    BoundaryFill& m_fill;
    int m_numBodies;
    bool m_forcesOn;
    bool m_cellWalls; // contact on with contact.walls: cells
    BodyContact m_bodies;
    CellWallContact m_cellWall;
    Field m_fraction;      // phi of all bodies (work layout)
    Field m_groupFraction; // one group's phi (contact.walls: cells with several bodies only)
    ParticleValues m_particleFraction;
    std::vector<Vec3> m_forcePerVolume;
    long long m_updatedAt = kNever;
};

} // namespace cubefsi
