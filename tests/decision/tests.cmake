# Decision (issue 6) tests: one file per source file in src/decision, against a
# scripted fake robot that renders synthetic frames (no simulator).
singulate_test(test_decision
  ${CMAKE_CURRENT_LIST_DIR}/scripted_robot.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/perception/synthetic_scene.cc
  ${CMAKE_CURRENT_LIST_DIR}/action_history_test.cc
  ${CMAKE_CURRENT_LIST_DIR}/episode_config_test.cc
  ${CMAKE_CURRENT_LIST_DIR}/failed_spots_test.cc
  ${CMAKE_CURRENT_LIST_DIR}/pile_interaction_test.cc
  ${CMAKE_CURRENT_LIST_DIR}/strategy_test.cc
  LIBS singulate_core)
