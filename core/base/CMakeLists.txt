add_library(cubefsi_base Comm.cpp ExactSum.cpp Log.cpp)
cubefsi_include_root(cubefsi_base core/base)
target_link_libraries(cubefsi_base PUBLIC MPI::MPI_C Eigen3::Eigen)
target_compile_definitions(cubefsi_base PUBLIC CUBEFSI_VERSION="${PROJECT_VERSION}-${CUBEFSI_GIT_DESCRIBE}")
# The deprecated MPI C++ bindings are not used; keep them out of every TU.
target_compile_definitions(cubefsi_base PUBLIC OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
