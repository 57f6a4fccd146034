# Training sequences for the likelihood model (issue 7, paper Sec. V-D).
target_sources(singulate_sim PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/training_sequences.cc
  ${CMAKE_CURRENT_LIST_DIR}/registration_trial.cc
  ${CMAKE_CURRENT_LIST_DIR}/registration_accuracy.cc
)
