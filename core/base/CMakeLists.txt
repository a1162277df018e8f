# Version.cpp is written at every build (WriteVersion.cmake), rewritten only
# when the commit or the dirty state changes.
set(version_source ${CMAKE_CURRENT_BINARY_DIR}/Version.cpp)
add_custom_target(cubefsi_version_source
                  COMMAND ${CMAKE_COMMAND} -DSOURCE=${CMAKE_SOURCE_DIR} -DOUT=${version_source}
                          -DPROJECT_VERSION=${PROJECT_VERSION} -P ${CMAKE_CURRENT_SOURCE_DIR}/WriteVersion.cmake
                  BYPRODUCTS ${version_source}
                  COMMENT "cubefsi version from git")
add_library(cubefsi_base Comm.cpp ExactSum.cpp Log.cpp ${version_source})
add_dependencies(cubefsi_base cubefsi_version_source)
cubefsi_include_root(cubefsi_base core/base)
target_link_libraries(cubefsi_base PUBLIC MPI::MPI_C Eigen3::Eigen)
# The deprecated MPI C++ bindings are not used; keep them out of every TU.
target_compile_definitions(cubefsi_base PUBLIC OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
