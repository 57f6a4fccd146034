# Scenario files: the table, the pile, the robot, the camera, the noise, physics and manipulation settings.
singulate_folder_library(singulate_sim_scenario FOLDER sim/scenario
  SOURCES physics_config.cc scenario.cc
  DEPENDS singulate_sim_objects singulate_sim_render singulate_sim_robot singulate_frame)
target_include_directories(singulate_sim_scenario PUBLIC ${CMAKE_BINARY_DIR}/generated)
# The default scenario is compiled in, so the binary runs with no files given.
file(READ ${CMAKE_SOURCE_DIR}/scenarios/default.yaml SINGULATE_DEFAULT_SCENARIO)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/scenarios/default.yaml)
configure_file(default_scenario_text.h.in ${CMAKE_BINARY_DIR}/generated/sim/scenario/default_scenario_text.h @ONLY)
