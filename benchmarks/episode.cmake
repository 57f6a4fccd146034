# Episode benchmark (issue 6): one adaptive episode on paper_b and its wall-time split; results in BENCHMARKS.md.
singulate_benchmark(episode_bench ${CMAKE_CURRENT_LIST_DIR}/episode_bench.cc LIBS singulate_sim)
