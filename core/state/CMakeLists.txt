# What a run is: the case parameters, the mesh and partition built from them,
# the state (fields, particles) and where a failure happened.
add_library(cubefsi_state SimulationState.cpp MeshSetup.cpp SolidSeeding.cpp CellLocation.cpp BodyPacking.cpp)
cubefsi_include_root(cubefsi_state core/state)
target_link_libraries(cubefsi_state PUBLIC cubefsi_particles cubefsi_cube cubefsi_base)
