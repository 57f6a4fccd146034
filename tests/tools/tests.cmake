# End-to-end tests of the `singulate` command line: exit codes and messages.
singulate_test(test_cli ${CMAKE_CURRENT_LIST_DIR}/cli_test.cc LIBS singulate_core)
add_dependencies(test_cli singulate)
