#include "core/solid/KinematicsFactory.hpp"

#include "core/base/Error.hpp"
#include "core/solid/ReferenceMapKinematics.hpp"
#include "core/solid/VelocityGradientKinematics.hpp"

namespace cubefsi {

std::unique_ptr<Kinematics> makeKinematics(const SolidModelConfig& model, int bodies,
                                           SimulationState& state, const Comm& comm,
                                           SolidWorkspace& work, BoundaryFill& boundary) {
    switch (model.deformation) {
    case DeformationModel::ReferenceMap:
        return std::make_unique<ReferenceMapKinematics>(model, bodies, state, comm, work, boundary);
    case DeformationModel::VelocityGradient:
        return std::make_unique<VelocityGradientKinematics>(state, work, boundary);
    }
    throw InternalError("makeKinematics: unknown deformation model");
}

} // namespace cubefsi
