# Slurm benchmark (issue 25): a job array on a single-node cluster against a local batch; results in BENCHMARKS.md.
singulate_benchmark(slurm_bench ${CMAKE_CURRENT_LIST_DIR}/slurm_bench.cc LIBS singulate_slurm_local)
target_compile_definitions(slurm_bench PRIVATE SINGULATE_SOURCE_DATA_DIR="${CMAKE_SOURCE_DIR}"
                                               SINGULATE_BINARY="$<TARGET_FILE:singulate>")
add_dependencies(slurm_bench singulate)
