# The simulated PR2 behind the robot interface (observe, push, grasp, place), and grasp trials.
singulate_folder_library(singulate_sim_pr2 FOLDER sim/pr2
  SOURCES grasp_trial.cc simulated_pr2.cc
  DEPENDS singulate_sim_world singulate_planning)
