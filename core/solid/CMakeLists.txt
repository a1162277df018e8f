# The solid: particle motion, the deformation models, contact, the coupling
# to the mesh and the diagnostics, owned by Solid.
add_library(cubefsi_solid
  Solid.cpp ParticleMotion.cpp KinematicsFactory.cpp ReferenceMapKinematics.cpp VelocityGradientKinematics.cpp
  Contact.cpp SolidToMesh.cpp SolidDiagnostics.cpp
  BodyGroups.cpp DeformationGradient.cpp VelocityGradientModel.cpp StressRoughness.cpp ReferenceBoundary.cpp
  BodyContact.cpp CellWallContact.cpp)
cubefsi_include_root(cubefsi_solid core/solid)
target_link_libraries(cubefsi_solid PUBLIC cubefsi_state)
