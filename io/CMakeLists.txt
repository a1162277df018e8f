add_library(cubefsi_io CaseConfig.cpp MonitorWriter.cpp CaseReader.cpp)
target_include_directories(cubefsi_io PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(cubefsi_io PUBLIC cubefsi_core yaml-cpp)
