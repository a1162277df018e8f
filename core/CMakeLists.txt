# cubefsi_base (core/base) is added from the top level, below cube/.
add_library(cubefsi_core SimulationState.cpp)
target_include_directories(cubefsi_core PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(cubefsi_core PUBLIC cubefsi_particles cubefsi_cube cubefsi_base)
