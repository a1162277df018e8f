# The time loop: Simulation (the step as the method's flowchart) and its
# time-step control, on top of the fluid and solid libraries.
add_library(cubefsi_core Simulation.cpp TimeStepControl.cpp)
cubefsi_include_root(cubefsi_core core)
target_link_libraries(cubefsi_core PUBLIC cubefsi_fluid cubefsi_solid)
