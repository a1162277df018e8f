cubefsi_add_mpi_test(test_couette SOURCES test_couette.cpp LIBS cubefsi_io TIMEOUT 300 LABELS solid)
cubefsi_add_mpi_test(test_solid_model SOURCES test_solid_model.cpp LIBS cubefsi_io TIMEOUT 300 LABELS solid)
cubefsi_add_mpi_test(test_benchmarks SOURCES test_benchmarks.cpp LIBS cubefsi_io TIMEOUT 300 LABELS solid)
cubefsi_add_mpi_test(test_velocity_gradient SOURCES test_velocity_gradient.cpp LIBS cubefsi_io TIMEOUT 300 LABELS solid)
