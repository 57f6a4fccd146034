# Decision (issue 6): the Fig. 3 pile interaction loop, the strategies, their config.
target_sources(singulate_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/action_history.cc
  ${CMAKE_CURRENT_LIST_DIR}/episode_config.cc
  ${CMAKE_CURRENT_LIST_DIR}/failed_spots.cc
  ${CMAKE_CURRENT_LIST_DIR}/pile_interaction.cc
  ${CMAKE_CURRENT_LIST_DIR}/strategy.cc
)
