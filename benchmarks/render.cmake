# Renderer benchmarks (issue 3); results in BENCHMARKS.md.
singulate_benchmark(render_bench ${CMAKE_CURRENT_LIST_DIR}/render_bench.cc LIBS singulate_sim)
