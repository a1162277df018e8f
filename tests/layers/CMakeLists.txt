# The folders are the layers: no header or source includes a higher layer.
add_test(NAME layers COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.py ${CMAKE_SOURCE_DIR})
set_tests_properties(layers PROPERTIES LABELS "layers")
# ... and the check fails on a tree with a planted upward include.
add_test(NAME layers_refuses_upward
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.py ${CMAKE_CURRENT_SOURCE_DIR}/upward)
set_tests_properties(layers_refuses_upward PROPERTIES LABELS "layers"
                     PASS_REGULAR_EXPRESSION "layer core/base includes .cube/Field.hpp.(.|\n)*layer core/fluid includes .core/solid/Solid.hpp.(.|\n)*2 include\\(s\\) of a layer not below")

# The build itself refuses a reach upward: a library sees only the include
# roots of what it links. Two probes on the cube library, built on demand.
add_library(layer_probe_below OBJECT EXCLUDE_FROM_ALL probe/CubeSeesBase.cpp)
target_link_libraries(layer_probe_below PRIVATE cubefsi_cube)
add_library(layer_probe_above OBJECT EXCLUDE_FROM_ALL probe/CubeSeesSolid.cpp)
target_link_libraries(layer_probe_above PRIVATE cubefsi_cube)
add_test(NAME layers_build_sees_below
         COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target layer_probe_below)
add_test(NAME layers_build_refuses_upward
         COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target layer_probe_above)
set_tests_properties(layers_build_sees_below PROPERTIES LABELS "layers")
set_tests_properties(layers_build_refuses_upward PROPERTIES LABELS "layers"
                     PASS_REGULAR_EXPRESSION "core/solid/Solid.hpp: No such file")
