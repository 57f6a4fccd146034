# Planning (issue 5): push and grasp planners.
target_sources(singulate_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/push_planner.cc
  ${CMAKE_CURRENT_LIST_DIR}/grasp_planner.cc
  ${CMAKE_CURRENT_LIST_DIR}/seen_points_grasp.cc
  ${CMAKE_CURRENT_LIST_DIR}/narrow_axis.cc
)
