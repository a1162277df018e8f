add_library(cubefsi_cube CubeGrid.cpp Partition.cpp Field.cpp HaloExchanger.cpp BoundaryFill.cpp CubeGather.cpp
  CubeRedistribution.cpp)
target_include_directories(cubefsi_cube PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(cubefsi_cube PUBLIC cubefsi_base PRIVATE cubefsi_metis)
