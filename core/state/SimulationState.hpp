// SimulationState: everything that defines the flow at one instant on this
// rank: the mesh (grid, partition), the cell fields of the mixture and the
// face-normal velocities. Fields follow the Partition's local cube order.
//
// Face velocities: component a of `faceVelocity` at cell (i, j, k) is the
// normal velocity on the cell's LOW face in direction a (at i - 1/2 for a = x),
// so the high face of cell i is the low face of cell i + 1. Faces i = 0..N
// along a are stored per cube (face N in the first ghost layer), so a cube
// owns both faces of every interior cell.
//
// What defines the state: the Fields of cellFields(), the particles and the
// scalars below. A checkpoint writes exactly these, and repartition() moves
// exactly these, so a Field member that is not in cellFields() is lost by
// both (a new field goes into that list, nowhere else).
#pragma once

#include "core/base/Comm.hpp"
#include "cube/CubeGrid.hpp"
#include "cube/Field.hpp"
#include "cube/Partition.hpp"
#include "particles/ParticleContainer.hpp"

#include <vector>

namespace cubefsi {

constexpr int kGhostWidth = 2;

class SimulationState {
public:
    SimulationState(CubeGrid grid, Partition partition);

    const CubeGrid& grid() const { return m_grid; }
    const Partition& partition() const { return m_partition; }
    const CubeLayout& layout() const { return m_layout; }
    int dimension() const { return m_grid.dimension(); }

    Field velocity;          // cell-centred u (dimension components)
    Field pressure;          // p
    Field density;           // mixture rho
    Field viscosity;         // mixture mu
    Field volumeFraction;    // solid phi
    Field faceVelocity;      // face-normal U_f (dimension components, low faces)
    Field momentumRhsPrev;   // AB2 history: R^{n-1} of the predictor (dimension components)
    Field pressureIncrement; // the last step's dp: the next Poisson solve's initial guess
    // Solid stress on faces: component a * dim + m at the low face of family a
    // is sigma_{a m} (the traction components a face of family a transmits).
    Field solidStress;
    // A body force density of the solids at cells (dimension components):
    // the contact force. Not state: the solid model allocates it (none
    // without contact) and recomputes it from the particles, also after a
    // restart or a rebalance; the fluid adds it to its face accelerations,
    // beside gravity. Ghosts valid (zero normal gradient beyond walls).
    Field bodyForce;
    ParticleContainer particles;

    long long step = 0;
    double time = 0.0;
    double dtPrev = 0.0;         // the step that produced R^{n-1}; 0 before the first step
    bool hasRhsHistory = false;  // false: the next predictor is forward Euler
    double particleDtPrev = 0.0; // the step of the particles' vPrev; 0: next update is Euler

    // Every cell field of the state, in checkpoint order; Field::name() is
    // its checkpoint data set name.
    std::vector<Field*> cellFields();
    std::vector<const Field*> cellFields() const;

    // Collective: hands every cube (all cellFields() with their ghost layers,
    // raw bytes, and its particle set) to its owner under `to`, which must be
    // of the same grid and comm; the scalars stay as they are. Whatever holds
    // references into the old partition's layout (halo plans, solvers) must be
    // rebuilt. Returns the number of cubes that changed owner.
    int repartition(Partition to, const Comm& comm);

    // Bytes of cell data held on this rank.
    std::size_t bytes() const;

private:
    CubeGrid m_grid;
    Partition m_partition;
    CubeLayout m_layout;
};

} // namespace cubefsi
