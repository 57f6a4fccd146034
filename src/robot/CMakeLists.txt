# The robot interface the core acts through, and the table's reach.
singulate_folder_library(singulate_robot FOLDER src/robot
  SOURCES table_reach.cc
  DEPENDS singulate_frame)
