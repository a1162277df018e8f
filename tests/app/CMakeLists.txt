add_test(NAME cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.sh $<TARGET_FILE:cubefsi>)
set_tests_properties(cli PROPERTIES TIMEOUT 300 PROCESSORS 2 LABELS "app")
add_test(NAME restart COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_restart.sh $<TARGET_FILE:cubefsi>)
set_tests_properties(restart PROPERTIES TIMEOUT 600 PROCESSORS 2 LABELS "app;io")
