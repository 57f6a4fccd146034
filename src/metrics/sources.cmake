# Metrics (issue 6): Table I grasp labels and Table II rows from ground truth.
target_sources(singulate_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/grasp_outcome.cc
  ${CMAKE_CURRENT_LIST_DIR}/table2.cc
  ${CMAKE_CURRENT_LIST_DIR}/batch_results.cc
  ${CMAKE_CURRENT_LIST_DIR}/statistics.cc ${CMAKE_CURRENT_LIST_DIR}/paper_table2.cc ${CMAKE_CURRENT_LIST_DIR}/report.cc ${CMAKE_CURRENT_LIST_DIR}/report_output.cc
  ${CMAKE_CURRENT_LIST_DIR}/report_html.cc
  ${CMAKE_CURRENT_LIST_DIR}/grasps_by_type.cc
  ${CMAKE_CURRENT_LIST_DIR}/episode_pushes.cc
)
