# Pressure Poisson solvers (core/poisson), one executable per subject.
# Second-order accuracy against manufactured solutions.
cubefsi_add_mpi_test(test_poisson_accuracy SOURCES test_poisson_accuracy.cpp LIBS cubefsi_poisson TIMEOUT 300
                     LABELS poisson)
# Multigrid efficiency: bounded iteration counts under refinement.
cubefsi_add_mpi_test(test_poisson_iterations SOURCES test_poisson_iterations.cpp LIBS cubefsi_poisson TIMEOUT 300
                     LABELS poisson)
# The three solvers: agreement, partition independence, failure reporting,
# the contract of a solve.
cubefsi_add_mpi_test(test_poisson_solvers SOURCES test_poisson_solvers.cpp LIBS cubefsi_poisson TIMEOUT 300
                     LABELS poisson)
# Grid transfers, coarse coefficients, the coarsest-level direct solve.
cubefsi_add_mpi_test(test_poisson_levels SOURCES test_poisson_levels.cpp LIBS cubefsi_poisson TIMEOUT 300
                     LABELS poisson)
# The multigrid hierarchy: replicated coarse levels, the mgcg preconditioner.
cubefsi_add_mpi_test(test_poisson_multigrid SOURCES test_poisson_multigrid.cpp LIBS cubefsi_poisson TIMEOUT 300
                     LABELS poisson)
