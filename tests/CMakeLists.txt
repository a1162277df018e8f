# Test registration helpers. Serial tests run once; MPI tests are registered
# once per rank count (name_np1, name_np2, ...) through mpiexec, with a timeout.
find_package(Catch2 2 REQUIRED)

cmake_host_system_information(RESULT CUBEFSI_HOST_CORES QUERY NUMBER_OF_PHYSICAL_CORES)
cmake_host_system_information(RESULT CUBEFSI_HOST_THREADS QUERY NUMBER_OF_LOGICAL_CORES)
if(CUBEFSI_HOST_THREADS GREATER CUBEFSI_HOST_CORES)
  set(CUBEFSI_HOST_CORES ${CUBEFSI_HOST_THREADS})
endif()

add_library(cubefsi_test_main STATIC support/MpiCatchMain.cpp)
target_link_libraries(cubefsi_test_main PUBLIC Catch2::Catch2 cubefsi_base)
cubefsi_include_root(cubefsi_test_main tests/support)

set(CUBEFSI_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)

# cubefsi_add_test(NAME SOURCES a.cpp ... LIBS lib ... [TIMEOUT s] [LABELS l ...])
function(cubefsi_add_test name)
  cmake_parse_arguments(T "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 120)
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE cubefsi_test_main ${T_LIBS})
  target_compile_definitions(${name} PRIVATE CUBEFSI_TEST_DATA_DIR="${CUBEFSI_TEST_DATA_DIR}"
                                             CUBEFSI_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_test(NAME ${name} COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 1 $<TARGET_FILE:${name}>)
  set_tests_properties(${name} PROPERTIES TIMEOUT ${T_TIMEOUT} LABELS "serial;${T_LABELS}")
endfunction()

# cubefsi_add_mpi_test(NAME SOURCES ... LIBS ... [RANKS 1 2 3 4] [TIMEOUT s] [LABELS ...])
function(cubefsi_add_mpi_test name)
  cmake_parse_arguments(T "" "TIMEOUT" "SOURCES;LIBS;RANKS;LABELS" ${ARGN})
  if(NOT T_RANKS)
    set(T_RANKS 1 2 3 4)
  endif()
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 180)
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE cubefsi_test_main ${T_LIBS})
  target_compile_definitions(${name} PRIVATE CUBEFSI_TEST_DATA_DIR="${CUBEFSI_TEST_DATA_DIR}"
                                             CUBEFSI_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  foreach(np ${T_RANKS})
    set(extra)
    if(np GREATER CUBEFSI_HOST_CORES)
      set(extra --oversubscribe)
    endif()
    add_test(NAME ${name}_np${np}
             COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${np} ${extra}
                     ${MPIEXEC_PREFLAGS} $<TARGET_FILE:${name}> ${MPIEXEC_POSTFLAGS})
    set_tests_properties(${name}_np${np} PROPERTIES TIMEOUT ${T_TIMEOUT}
                         PROCESSORS ${np} LABELS "mpi;np${np};${T_LABELS}")
  endforeach()
endfunction()

add_subdirectory(base)
add_subdirectory(cube)
add_subdirectory(io)
add_subdirectory(app)
add_subdirectory(state)
add_subdirectory(poisson)
add_subdirectory(fluid)
add_subdirectory(core)
add_subdirectory(particles)
add_subdirectory(solid)
add_subdirectory(layers)
add_subdirectory(format)
