# Marker particles: ParticleSet (SoA per cube) and ParticleContainer, body
# shapes and seeding, migration between cubes and ranks. Above cube/, below core/.
add_library(cubefsi_particles
  ParticleSet.cpp
  ParticleContainer.cpp
  Shape.cpp
  ShapeGeometry.cpp
  Seeding.cpp
  Migration.cpp
  Transfer.cpp)
target_include_directories(cubefsi_particles PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(cubefsi_particles PUBLIC cubefsi_cube)
