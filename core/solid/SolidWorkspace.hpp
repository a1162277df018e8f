// SolidWorkspace: what the parts of the solid share, owned by Solid and
// handed to each part by reference: the one-ghost work layout and its halo
// plan, the particle-mesh transfer (its deposit buffers are scratch), the
// bodies' deposit groups and a scratch cell field.
//
// The parts' own cell fields need one ghost layer (deposits and stencils
// reach layer 1 only), not the state's two: a third less memory in 3D.
#pragma once

#include "core/base/Comm.hpp"
#include "core/solid/BodyGroups.hpp"
#include "core/state/CaseParameters.hpp"
#include "core/state/SimulationState.hpp"
#include "cube/HaloExchanger.hpp"
#include "particles/Transfer.hpp"

namespace cubefsi {

struct SolidWorkspace {
    // phiKernel: solid_model.volume_fraction_kernel.
    SolidWorkspace(const SimulationState& state, const Comm& comm, int bodies,
                   VolumeFractionKernel phiKernel)
        : transfer(state.grid(), state.partition()),
          volumeKernel(phiKernel == VolumeFractionKernel::Quadratic ? CellKernel::QuadraticBSpline
                                                                    : CellKernel::Tent),
          layout{state.dimension(), state.layout().n, 1},
          halo(state.grid(), state.partition(), comm, layout, 1),
          // Two cells: beyond the quadratic B-spline's 1.5 (BodyGroups' contract).
          groups(state.grid(), bodies, 2.0 * state.grid().dx()),
          cellScratch("cell_scratch", layout, state.partition().numMyCubes(), 1), m_bodies(bodies) {
    }

    // The deposit groups as of the particles now (collective; several bodies
    // only: one body needs no groups). Run after every migration.
    void updateGroups(const ParticleContainer& particles, const Comm& comm) {
        if (m_bodies > 1) {
            groups.update(particles, comm);
        }
    }
    bool severalBodies() const { return m_bodies > 1; }

    // out = sum of phi_b V_cell over the selected bodies at the cells, with
    // the volume fraction's kernel, folded and complete (ghosts not
    // exchanged; collective).
    void depositVolume(const ParticleContainer& particles, BodySelection select, Field& out) {
        transfer.depositToCells(particles, out, select, volumeKernel);
        transfer.completeDeposit(halo, DepositFields{&out, nullptr, kCellCentred});
    }

    ParticleTransfer transfer;
    CellKernel volumeKernel; // of the volume fraction (and of every phi deposit)
    CubeLayout layout;
    HaloExchanger halo;
    BodyGroups groups;
    // Scratch between calls: no part may expect its contents to survive a
    // call of another part.
    Field cellScratch;

private:
    int m_bodies;
};

} // namespace cubefsi
