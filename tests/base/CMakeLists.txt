cubefsi_add_mpi_test(test_comm SOURCES test_comm.cpp LIBS cubefsi_base)
