cmake_minimum_required(VERSION 3.18)
project(cubefsi VERSION 0.1.0 LANGUAGES C CXX)

# Release by default: this is a solver, and the test suite runs the physics.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(CUBEFSI_NATIVE "Compile with -march=native (not portable across machines)" OFF)
option(CUBEFSI_BUILD_TESTS "Build the test suite" ON)
# The tree builds clean with -Wall -Wextra on Debian's GCC; a new warning
# fails the build (and so the tests). Another compiler may warn where this
# one does not: -DCUBEFSI_WARNINGS_AS_ERRORS=OFF.
option(CUBEFSI_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" ON)

add_compile_options(-Wall -Wextra)
if(CUBEFSI_WARNINGS_AS_ERRORS)
  add_compile_options(-Werror)
endif()
# GCC 12 reports false -Wrestrict positives inside std::string concatenation
# at -O2/-O3 (GCC bug 105651); silence only that one, only there.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_GREATER_EQUAL 12
   AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()
if(CUBEFSI_NATIVE)
  add_compile_options(-march=native)
endif()

find_package(MPI REQUIRED COMPONENTS C)
set(HDF5_PREFER_PARALLEL TRUE)
find_package(HDF5 REQUIRED COMPONENTS C)
if(NOT HDF5_IS_PARALLEL)
  message(FATAL_ERROR "cubefsi needs the parallel (MPI) build of HDF5: apt install libhdf5-openmpi-dev")
endif()
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_path(METIS_INCLUDE_DIR metis.h REQUIRED)
find_library(METIS_LIBRARY metis REQUIRED)
add_library(cubefsi_metis INTERFACE)
target_include_directories(cubefsi_metis INTERFACE ${METIS_INCLUDE_DIR})
target_link_libraries(cubefsi_metis INTERFACE ${METIS_LIBRARY})

# cubefsi_include_root(TARGET FOLDER): TARGET's headers are FOLDER/*.hpp, and
# TARGET exports an include root that holds those headers and nothing else
# (symbolic links under build/include-roots/TARGET/FOLDER). A library thus
# sees only its own headers and those of the libraries it links, so an
# include of a layer above, or of a sibling, does not compile.
function(cubefsi_include_root target folder)
  set(root ${CMAKE_BINARY_DIR}/include-roots/${target})
  file(REMOVE_RECURSE ${root})
  file(MAKE_DIRECTORY ${root}/${folder})
  file(GLOB headers CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/${folder}/*.hpp)
  foreach(header ${headers})
    get_filename_component(name ${header} NAME)
    file(CREATE_LINK ${header} ${root}/${folder}/${name} SYMBOLIC)
  endforeach()
  target_include_directories(${target} PUBLIC ${root})
endfunction()

# Layers, bottom up; each folder is one library and links only downward:
#   core/base < cube < particles < core/state < core/poisson < core/fluid,
#   core/state < core/solid;  core (Simulation) < io < app.
add_subdirectory(core/base)
add_subdirectory(cube)
add_subdirectory(particles)
add_subdirectory(core/state)
add_subdirectory(core/poisson)
add_subdirectory(core/fluid)
add_subdirectory(core/solid)
add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(app)

if(CUBEFSI_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
