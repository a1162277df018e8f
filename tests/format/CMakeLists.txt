# The tree follows its own .clang-format (Debian's clang-format, which
# scripts/test.sh installs; found on PATH when the test runs). The selftest
# shows that the check catches a difference.
add_test(NAME format COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_format.py ${CMAKE_SOURCE_DIR}
                             clang-format)
add_test(NAME format_catches_difference
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_format.py ${CMAKE_SOURCE_DIR} clang-format
                 --selftest)
set_tests_properties(format format_catches_difference PROPERTIES LABELS "format")
