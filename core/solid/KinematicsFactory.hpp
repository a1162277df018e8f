// KinematicsFactory: the deformation model of solid_model.deformation; the
// only code that knows every Kinematics implementation.
#pragma once

#include "core/solid/Kinematics.hpp"

#include <memory>

namespace cubefsi {

// It keeps references to its arguments.
std::unique_ptr<Kinematics> makeKinematics(const SolidModelConfig& model, int bodies,
                                           SimulationState& state, const Comm& comm,
                                           SolidWorkspace& work, BoundaryFill& boundary);

} // namespace cubefsi
