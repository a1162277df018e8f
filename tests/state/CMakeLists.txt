# Moving the state between partitions (rebalancing).
cubefsi_add_mpi_test(test_repartition SOURCES test_repartition.cpp LIBS cubefsi_state TIMEOUT 60 LABELS rebalance)
