# Pressure Poisson solvers: accuracy, multigrid efficiency, agreement of the
# three solvers, partition independence, failure reporting.
cubefsi_add_mpi_test(test_poisson SOURCES test_poisson.cpp LIBS cubefsi_core TIMEOUT 300 LABELS poisson)
# The implicit viscous (Helmholtz) solve: manufactured solution, boundary
# rules, rank independence.
cubefsi_add_mpi_test(test_viscous_solver SOURCES test_viscous_solver.cpp LIBS cubefsi_core TIMEOUT 300 LABELS viscous)
# Moving the state between partitions (rebalancing).
cubefsi_add_mpi_test(test_repartition SOURCES test_repartition.cpp LIBS cubefsi_core TIMEOUT 60 LABELS rebalance)
