# Training sequences (issue 7): the item set and config checks; generation itself is
# tested end to end through `singulate train-sequences` (tests/tools/cmd_training_test.cc).
singulate_test(test_sim_training ${CMAKE_CURRENT_LIST_DIR}/training_sequences_test.cc LIBS singulate_sim)
