cubefsi_add_mpi_test(test_comm SOURCES test_comm.cpp LIBS cubefsi_base)
cubefsi_add_test(test_ab2 SOURCES test_ab2.cpp LIBS cubefsi_base)
