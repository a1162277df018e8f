# Pressure Poisson solvers (core/poisson): accuracy, multigrid efficiency,
# agreement of the three solvers, partition independence, failure reporting.
cubefsi_add_mpi_test(test_poisson SOURCES test_poisson.cpp LIBS cubefsi_poisson TIMEOUT 300 LABELS poisson)
