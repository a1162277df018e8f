#include "core/state/SimulationState.hpp"

#include "cube/CubeRedistribution.hpp"
#include "particles/Migration.hpp"

namespace cubefsi {

namespace {
CubeLayout layoutFor(const CubeGrid& grid) {
    return CubeLayout{grid.dimension(), grid.cellsPerCube(), kGhostWidth};
}
} // namespace

SimulationState::SimulationState(CubeGrid grid, Partition partition)
    : velocity("velocity", layoutFor(grid), partition.numMyCubes(), grid.dimension()),
      pressure("pressure", layoutFor(grid), partition.numMyCubes()),
      density("density", layoutFor(grid), partition.numMyCubes()),
      viscosity("viscosity", layoutFor(grid), partition.numMyCubes()),
      volumeFraction("volume_fraction", layoutFor(grid), partition.numMyCubes()),
      faceVelocity("face_velocity", layoutFor(grid), partition.numMyCubes(), grid.dimension()),
      momentumRhsPrev("momentum_rhs_prev", layoutFor(grid), partition.numMyCubes(),
                      grid.dimension()),
      pressureIncrement("pressure_increment", layoutFor(grid), partition.numMyCubes(), 1),
      solidStress("solid_stress", layoutFor(grid), partition.numMyCubes(),
                  grid.dimension() * grid.dimension()),
      bodyForce("body_force", layoutFor(grid), 0, grid.dimension()), particles(partition),
      m_grid(std::move(grid)), m_partition(std::move(partition)), m_layout(layoutFor(m_grid)) {}

std::vector<Field*> SimulationState::cellFields() {
    return {&velocity,     &pressure,        &density,           &viscosity,  &volumeFraction,
            &faceVelocity, &momentumRhsPrev, &pressureIncrement, &solidStress};
}

std::vector<const Field*> SimulationState::cellFields() const {
    const std::vector<Field*> fields = const_cast<SimulationState*>(this)->cellFields();
    return {fields.begin(), fields.end()};
}

int SimulationState::repartition(Partition to, const Comm& comm) {
    const CubeRedistribution plan(m_partition, to, comm);
    for (Field* field : cellFields()) {
        Field moved(field->name(), field->layout(), to.numMyCubes(), field->numComponents());
        plan.move(*field, moved);
        *field =
            std::move(moved); // one field at a time: the old copy goes before the next is built
    }
    moveSets(particles, m_partition, to, comm);
    m_partition = std::move(to);
    return plan.movedCubes();
}

std::size_t SimulationState::bytes() const {
    std::size_t total = 0;
    for (const Field* f : cellFields()) {
        total += f->data().size() * sizeof(Real);
    }
    return total;
}

} // namespace cubefsi
