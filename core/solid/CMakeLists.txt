# The solid: particle motion, reference map to F, neo-Hookean stress, phi.
add_library(cubefsi_solid BodyGroups.cpp SolidModel.cpp DeformationGradient.cpp VelocityGradientModel.cpp StressRoughness.cpp ReferenceBoundary.cpp BodyContact.cpp CellWallContact.cpp)
cubefsi_include_root(cubefsi_solid core/solid)
target_link_libraries(cubefsi_solid PUBLIC cubefsi_state)
