# The push and grasp planners.
singulate_folder_library(singulate_planning FOLDER src/planning
  SOURCES
  push_planner.cc
  grasp_planner.cc
  seen_points_grasp.cc
  narrow_axis.cc
  DEPENDS singulate_perception singulate_robot)
