# Metrics (issue 6) tests: one file per source file in src/metrics.
singulate_test(test_metrics
  ${CMAKE_CURRENT_LIST_DIR}/grasp_outcome_test.cc
  ${CMAKE_CURRENT_LIST_DIR}/table2_test.cc
  LIBS singulate_core)
