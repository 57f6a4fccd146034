# Training sequences (issue 7): the item set and config checks; generation itself is
# tested end to end through `singulate train-sequences` (tests/tools/singulate/cmd_training_test.cc).
singulate_test(test_sim_training ${CMAKE_CURRENT_LIST_DIR}/training_sequences_test.cc LIBS singulate_sim)
# Push-evaluation registration accuracy against ground truth: every shipped item type,
# alone and beside a still box, on ideal and on noisy Kinect frames.
singulate_test(test_sim_registration ${CMAKE_CURRENT_LIST_DIR}/registration_trial_test.cc LIBS singulate_sim)
