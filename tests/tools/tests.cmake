# End-to-end tests of the `singulate` command line: exit codes and messages.
singulate_test(test_cli ${CMAKE_CURRENT_LIST_DIR}/cli_test.cc LIBS singulate_core)
add_dependencies(test_cli singulate)
# `singulate batch` and `sweep` end to end (issue 7): resume after kill -9, --jobs, failures, bad flags.
singulate_test(test_batch ${CMAKE_CURRENT_LIST_DIR}/singulate/cmd_batch_test.cc ${CMAKE_CURRENT_LIST_DIR}/singulate/cmd_sweep_test.cc
  LIBS singulate_core)
add_dependencies(test_batch singulate)
# `singulate report` end to end and tools/plot_report.py (issue 7).
singulate_test(test_report_cli ${CMAKE_CURRENT_LIST_DIR}/singulate/cmd_report_test.cc ${CMAKE_CURRENT_LIST_DIR}/plot_report_test.cc LIBS singulate_core)
add_dependencies(test_report_cli singulate)
# `singulate train-sequences`, `fit-likelihood` and `roc` (issue 7).
singulate_test(test_cli_training ${CMAKE_CURRENT_LIST_DIR}/singulate/cmd_training_test.cc LIBS singulate_core)
add_dependencies(test_cli_training singulate)
# Hostile input end to end: exit 2 naming file, field and range; retry, resume and --force lose nothing.
singulate_test(test_hostile_input ${CMAKE_CURRENT_LIST_DIR}/hostile_input_test.cc LIBS singulate_core)
add_dependencies(test_hostile_input singulate)
