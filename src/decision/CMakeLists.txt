# The pile-interaction loop (the paper's Fig. 3), the strategies and their config.
singulate_folder_library(singulate_decision FOLDER src/decision
  SOURCES
  action_history.cc
  episode_config.cc
  failed_spots.cc
  pile_interaction.cc
  strategy.cc
  DEPENDS singulate_planning singulate_perception singulate_robot)
