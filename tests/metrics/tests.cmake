# Metrics tests: one file per source file in src/metrics.
singulate_test(test_metrics
  ${CMAKE_CURRENT_LIST_DIR}/grasp_outcome_test.cc
  ${CMAKE_CURRENT_LIST_DIR}/table2_test.cc
  ${CMAKE_CURRENT_LIST_DIR}/batch_results_test.cc
  LIBS singulate_core)
# Batch report: interval maths, the paper's Table II, aggregation and its text forms.
singulate_test(test_metrics_report ${CMAKE_CURRENT_LIST_DIR}/statistics_test.cc ${CMAKE_CURRENT_LIST_DIR}/paper_table2_test.cc ${CMAKE_CURRENT_LIST_DIR}/report_test.cc ${CMAKE_CURRENT_LIST_DIR}/batch_merge_test.cc ${CMAKE_CURRENT_LIST_DIR}/report_output_test.cc ${CMAKE_CURRENT_LIST_DIR}/report_html_test.cc
  ${CMAKE_CURRENT_LIST_DIR}/grasps_by_type_test.cc ${CMAKE_CURRENT_LIST_DIR}/episode_pushes_test.cc LIBS singulate_core)
