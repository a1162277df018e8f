# The folders are the layers: no header or source includes a higher layer.
add_test(NAME layers COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.py ${CMAKE_SOURCE_DIR})
set_tests_properties(layers PROPERTIES LABELS "layers")
# ... and the check fails on a tree with a planted upward include.
add_test(NAME layers_refuses_upward
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.py ${CMAKE_CURRENT_SOURCE_DIR}/upward)
set_tests_properties(layers_refuses_upward PROPERTIES LABELS "layers"
                     PASS_REGULAR_EXPRESSION "layer core/base includes 'cube/Field.hpp'.*1 upward include")
