singulate_benchmark(sim_bench ${CMAKE_CURRENT_LIST_DIR}/sim_bench.cc LIBS singulate_sim)
