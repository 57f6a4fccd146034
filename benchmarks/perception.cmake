# Perception (issue 4) benchmark; results in BENCHMARKS.md, section "Perception (issue 4)".
singulate_benchmark(perception_bench perception_bench.cc ${CMAKE_SOURCE_DIR}/tests/perception/synthetic_scene.cc
                    LIBS singulate_core)
