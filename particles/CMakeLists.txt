# Marker particles: ParticleSet (SoA per cube) and ParticleContainer, body
# shapes and seeding, migration between cubes and ranks. Above cube/, below core/.
add_library(cubefsi_particles
  ParticleSet.cpp
  ParticleContainer.cpp
  Shape.cpp
  ShapeGeometry.cpp
  Seeding.cpp
  Migration.cpp
  Transfer.cpp ParticleColumns.cpp)
cubefsi_include_root(cubefsi_particles particles)
target_link_libraries(cubefsi_particles PUBLIC cubefsi_cube)
