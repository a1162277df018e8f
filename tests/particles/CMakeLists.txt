cubefsi_add_test(test_particle_set SOURCES test_particle_set.cpp LIBS cubefsi_particles LABELS particles)
cubefsi_add_test(test_shape SOURCES test_shape.cpp LIBS cubefsi_particles LABELS particles)
cubefsi_add_test(test_shape_geometry SOURCES test_shape_geometry.cpp LIBS cubefsi_particles LABELS particles)
cubefsi_add_mpi_test(test_seeding SOURCES test_seeding.cpp LIBS cubefsi_particles TIMEOUT 60 LABELS particles)
cubefsi_add_mpi_test(test_migration SOURCES test_migration.cpp LIBS cubefsi_particles TIMEOUT 60 LABELS particles)
# Particle <-> mesh transfer, one executable per subject.
cubefsi_add_mpi_test(test_transfer_interpolation SOURCES test_transfer_interpolation.cpp LIBS cubefsi_particles
                     TIMEOUT 120 LABELS particles)
cubefsi_add_mpi_test(test_transfer_solid_weighted SOURCES test_transfer_solid_weighted.cpp LIBS cubefsi_particles
                     TIMEOUT 120 LABELS particles)
cubefsi_add_mpi_test(test_transfer_deposits SOURCES test_transfer_deposits.cpp LIBS cubefsi_particles
                     TIMEOUT 120 LABELS particles)
cubefsi_add_mpi_test(test_transfer_partition SOURCES test_transfer_partition.cpp LIBS cubefsi_particles
                     TIMEOUT 120 LABELS particles)
cubefsi_add_mpi_test(test_transfer_volume_fraction SOURCES test_transfer_volume_fraction.cpp LIBS cubefsi_particles
                     TIMEOUT 120 LABELS particles)
