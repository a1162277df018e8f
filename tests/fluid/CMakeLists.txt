cubefsi_add_mpi_test(test_taylor_green SOURCES test_taylor_green.cpp LIBS cubefsi_io TIMEOUT 300 LABELS fluid)
cubefsi_add_mpi_test(test_rank_independence SOURCES test_rank_independence.cpp LIBS cubefsi_io TIMEOUT 300 LABELS fluid)
cubefsi_add_mpi_test(test_cavity SOURCES test_cavity.cpp LIBS cubefsi_io RANKS 1 3 TIMEOUT 300 LABELS fluid)
cubefsi_add_mpi_test(test_beltrami SOURCES test_beltrami.cpp LIBS cubefsi_io TIMEOUT 600 LABELS fluid)
cubefsi_add_mpi_test(test_cavity3d SOURCES test_cavity3d.cpp LIBS cubefsi_io TIMEOUT 300 LABELS fluid)
cubefsi_add_mpi_test(test_hydrostatic SOURCES test_hydrostatic.cpp LIBS cubefsi_io TIMEOUT 300 LABELS fluid)
cubefsi_add_mpi_test(test_wall_shear SOURCES test_wall_shear.cpp LIBS cubefsi_io TIMEOUT 300 LABELS fluid)
# The implicit viscous (Helmholtz) solve: manufactured solution, boundary
# rules, rank independence.
cubefsi_add_mpi_test(test_viscous_solver SOURCES test_viscous_solver.cpp LIBS cubefsi_fluid TIMEOUT 300 LABELS viscous)
