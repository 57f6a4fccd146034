# One episode on the simulated PR2: the runner, ground-truth labels, pictures and videos.
singulate_folder_library(singulate_sim_episode FOLDER sim/episode
  SOURCES arrangement_picture.cc episode_runner.cc episode_video.cc ground_truth_observer.cc step_picture.cc
  DEPENDS singulate_sim_pr2 singulate_decision singulate_metrics
  LIBS opencv_videoio)
set_property(SOURCE episode_runner.cc APPEND PROPERTY COMPILE_DEFINITIONS SINGULATE_VERSION="${PROJECT_VERSION}")
