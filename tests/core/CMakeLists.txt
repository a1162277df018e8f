# Pressure Poisson solvers: accuracy, multigrid efficiency, agreement of the
# three solvers, partition independence, failure reporting.
cubefsi_add_mpi_test(test_poisson SOURCES test_poisson.cpp LIBS cubefsi_core TIMEOUT 300 LABELS poisson)
# Moving the state between partitions (rebalancing).
cubefsi_add_mpi_test(test_repartition SOURCES test_repartition.cpp LIBS cubefsi_core TIMEOUT 60 LABELS rebalance)
