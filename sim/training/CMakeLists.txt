# Labelled push sequences for the likelihood model, and registration trials.
singulate_folder_library(singulate_sim_training FOLDER sim/training
  SOURCES registration_accuracy.cc registration_trial.cc training_sequences.cc
  DEPENDS singulate_sim_pr2 singulate_decision)
