add_library(cubefsi_cube CubeGrid.cpp Partition.cpp Field.cpp CellLoops.cpp HaloExchanger.cpp BoundaryFill.cpp CubeGather.cpp
  CubeRedistribution.cpp)
cubefsi_include_root(cubefsi_cube cube)
target_link_libraries(cubefsi_cube PUBLIC cubefsi_base PRIVATE cubefsi_metis)
