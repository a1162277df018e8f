# io tests
cubefsi_add_test(test_case_config SOURCES test_case_config.cpp LIBS cubefsi_io LABELS io)

# The XDMF reference library reads our ParaView files in the output test.
# Debian's libxdmf-dev ships only the versioned .so names.
find_path(XDMF_INCLUDE_DIR XdmfReader.hpp)
find_library(XDMF_LIBRARY NAMES Xdmf libXdmf.so.3)
find_library(XDMF_CORE_LIBRARY NAMES XdmfCore libXdmfCore.so.3)
if(NOT XDMF_INCLUDE_DIR OR NOT XDMF_LIBRARY OR NOT XDMF_CORE_LIBRARY)
  message(FATAL_ERROR "the tests need the XDMF library: apt install libxdmf-dev (scripts/setup.sh does)")
endif()
cubefsi_add_mpi_test(test_snapshot_xdmf SOURCES test_snapshot_xdmf.cpp LIBS cubefsi_io LABELS io)
target_include_directories(test_snapshot_xdmf SYSTEM PRIVATE ${XDMF_INCLUDE_DIR} /usr/include/libxml2)
target_link_libraries(test_snapshot_xdmf PRIVATE ${XDMF_LIBRARY} ${XDMF_CORE_LIBRARY})

# ParaView itself (pvpython under Xvfb) opens a 2D and a 3D run's output.
add_test(NAME paraview COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_paraview.sh $<TARGET_FILE:cubefsi>)
set_tests_properties(paraview PROPERTIES TIMEOUT 300 PROCESSORS 2 LABELS "io;paraview")
cubefsi_add_test(test_yaml_text SOURCES test_yaml_text.cpp LIBS cubefsi_io LABELS io faults)
cubefsi_add_test(test_case_reference SOURCES test_case_reference.cpp LIBS cubefsi_io LABELS io docs)
cubefsi_add_test(test_body_packing SOURCES test_body_packing.cpp LIBS cubefsi_io LABELS io)
cubefsi_add_test(test_enum_names SOURCES test_enum_names.cpp LIBS cubefsi_io LABELS io)
# A new enumerator must get a case in the test's exhaustive switches (and so a name).
target_compile_options(test_enum_names PRIVATE -Werror=switch)
