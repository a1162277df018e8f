# Marker particles (ParticleSet, seeding, transfer kernels, migration) arrive
# with the solid issue; the library exists now so the layer order is fixed.
add_library(cubefsi_particles INTERFACE)
target_link_libraries(cubefsi_particles INTERFACE cubefsi_cube)
