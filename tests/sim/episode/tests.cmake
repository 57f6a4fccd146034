# Episodes (issue 6): the runner on seeded scenarios, its golden summaries
# (tests/golden/, regenerated only by tools/regenerate_goldens.sh), `singulate run`,
# and the ground-truth observer on a hand-made observation.
singulate_test(test_sim_episode ${CMAKE_CURRENT_LIST_DIR}/episode_runner_test.cc
  ${CMAKE_CURRENT_LIST_DIR}/ground_truth_observer_test.cc LIBS singulate_sim)
target_compile_definitions(test_sim_episode PRIVATE SINGULATE_GOLDEN_DIR="${CMAKE_SOURCE_DIR}/tests/golden")
add_dependencies(test_sim_episode singulate)
# Episode videos, contact sheets and the arrangement picture (no change to the episode).
singulate_test(test_sim_video ${CMAKE_CURRENT_LIST_DIR}/episode_video_test.cc LIBS singulate_sim)
