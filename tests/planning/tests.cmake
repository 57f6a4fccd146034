# Planning (issue 5) tests: one file per source file in src/planning.
singulate_test(test_planning
  ${CMAKE_CURRENT_LIST_DIR}/push_planner_test.cc
  ${CMAKE_CURRENT_LIST_DIR}/grasp_planner_test.cc
  ${CMAKE_CURRENT_LIST_DIR}/seen_points_grasp_test.cc
  LIBS singulate_core)
