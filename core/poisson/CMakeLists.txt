# Pressure Poisson solvers (red-black SOR, multigrid, MG-preconditioned CG)
# behind one interface; PoissonFactory is the only file that knows them all.
add_library(cubefsi_poisson
  PoissonFactory.cpp
  PoissonSolverBase.cpp
  PoissonLevel.cpp
  PoissonTransfer.cpp
  PoissonCoarseSolver.cpp
  ReplicatedCoarseSolver.cpp
  Multigrid.cpp
  PoissonMultigrid.cpp
  RedBlackSor.cpp
  MgCg.cpp)
cubefsi_include_root(cubefsi_poisson core/poisson)
target_link_libraries(cubefsi_poisson PUBLIC cubefsi_state)
