# cubefsi_base (core/base) is added from the top level, below cube/.
add_library(cubefsi_core SimulationState.cpp MeshSetup.cpp)
target_include_directories(cubefsi_core PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(cubefsi_core PUBLIC cubefsi_particles cubefsi_cube cubefsi_base)

# Pressure Poisson solvers (red-black SOR, multigrid, MG-preconditioned CG).
target_sources(cubefsi_core PRIVATE
  PoissonSolver.cpp
  PoissonSolverBase.cpp
  PoissonLevel.cpp
  PoissonTransfer.cpp
  PoissonCoarseSolver.cpp
  ReplicatedCoarseSolver.cpp
  Multigrid.cpp
  PoissonMultigrid.cpp
  RedBlackSor.cpp
  MgCg.cpp)

# Where a failure happened (the first bad cell over the ranks).
target_sources(cubefsi_core PRIVATE CellLocation.cpp)

# Fluid step and time loop.
target_sources(cubefsi_core PRIVATE FluidSolver.cpp ViscousSolver.cpp TimeStepControl.cpp Simulation.cpp SolidModel.cpp DeformationGradient.cpp SolidSeeding.cpp)
