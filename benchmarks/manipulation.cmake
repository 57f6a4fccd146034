singulate_benchmark(manipulation_bench ${CMAKE_CURRENT_LIST_DIR}/manipulation_bench.cc LIBS singulate_sim)
