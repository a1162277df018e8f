// WallShear: the mean tangential viscous traction the fluid exerts on each
// wall face of the domain (docs/output.md, columns wall_shear_<face>_<axis>).
//
// At a wall cell the viscous flux through the wall uses the compact normal
// derivative (u_c - u_g) / h with the mirrored ghost u_g = 2 u_b - u_c, so
// the force per unit area on the wall along a tangential axis m is
//   tau_m = mu_f (u_m,c - u_m,g) / h,   mu_f the mean of the cell and its ghost,
// the same value on either side of the domain (the fluid drags the wall in
// the direction it moves relative to it). Each cube's partial sum is summed
// exactly (one collective for all components), so the mean does not depend
// on the rank count. A solid touching the wall would
// also transmit its elastic stress; that is not included.
#pragma once

#include "core/base/Comm.hpp"
#include "core/state/CaseParameters.hpp"
#include "core/state/SimulationState.hpp"

#include <vector>

namespace cubefsi {

struct WallShearComponent {
    int face; // x_lo .. z_hi
    int axis; // the tangential axis of the traction component
};

// The components reported, in column order: every wall face (x_lo first),
// each with its tangential axes in order.
std::vector<WallShearComponent> wallShearComponents(const BoundaryConfig& boundary, int dimension);

// Their mean over each face, in the order of wallShearComponents(). The
// velocity's and viscosity's ghosts must be valid. Collective.
std::vector<double> wallShear(const SimulationState& state, const BoundaryConfig& boundary,
                              const Comm& comm);

} // namespace cubefsi
