# Simulation-level tests (core/: Simulation, TimeStepControl).
# The explicit viscous time-step limit and its absence with Crank-Nicolson.
cubefsi_add_mpi_test(test_viscous_limit SOURCES test_viscous_limit.cpp LIBS cubefsi_core TIMEOUT 300 LABELS fluid)
