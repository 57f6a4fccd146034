# End-to-end tests of the `singulate` command line: exit codes and messages.
singulate_test(test_cli ${CMAKE_CURRENT_LIST_DIR}/cli_test.cc LIBS singulate_core)
add_dependencies(test_cli singulate)
# `singulate batch` and `sweep` end to end: resume after kill -9, --jobs, failures, bad flags.
singulate_test(test_batch ${CMAKE_CURRENT_LIST_DIR}/singulate/cmd_batch_test.cc ${CMAKE_CURRENT_LIST_DIR}/singulate/cmd_sweep_test.cc
  LIBS singulate_core)
add_dependencies(test_batch singulate)
# The batch runner's parts, unit by unit: progress lines and worker bookkeeping.
singulate_test(test_batch_parts ${CMAKE_CURRENT_LIST_DIR}/singulate/batch_progress_test.cc
  ${CMAKE_CURRENT_LIST_DIR}/singulate/worker_pool_test.cc ${CMAKE_SOURCE_DIR}/tools/singulate/batch_progress.cc
  ${CMAKE_SOURCE_DIR}/tools/singulate/worker_pool.cc LIBS singulate_core)
# `singulate report` end to end and tools/plot_report.py.
singulate_test(test_report_cli ${CMAKE_CURRENT_LIST_DIR}/singulate/cmd_report_test.cc ${CMAKE_CURRENT_LIST_DIR}/plot_report_test.cc LIBS singulate_core)
add_dependencies(test_report_cli singulate)
# `singulate run --video` and `singulate replay` end to end.
singulate_test(test_replay ${CMAKE_CURRENT_LIST_DIR}/singulate/cmd_replay_test.cc LIBS singulate_core opencv_videoio)
add_dependencies(test_replay singulate)
# `singulate train-sequences`, `fit-likelihood` and `roc`.
singulate_test(test_cli_training ${CMAKE_CURRENT_LIST_DIR}/singulate/cmd_training_test.cc LIBS singulate_core)
add_dependencies(test_cli_training singulate)
# Hostile input end to end: exit 2 naming file, field and range; retry, resume and --force lose nothing.
singulate_test(test_hostile_input ${CMAKE_CURRENT_LIST_DIR}/hostile_input_test.cc LIBS singulate_core)
add_dependencies(test_hostile_input singulate)
# `singulate slurm submit` on a single-node Slurm cluster the test starts (label slurm).
# One test at a time: each starts its own cluster on this machine's CPUs.
add_executable(test_slurm ${CMAKE_CURRENT_LIST_DIR}/slurm/slurm_submit_test.cc)
target_link_libraries(test_slurm PRIVATE singulate_core singulate_slurm_local GTest::gtest GTest::gtest_main)
target_include_directories(test_slurm PRIVATE ${CMAKE_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/tests)
target_compile_definitions(test_slurm PRIVATE SINGULATE_SOURCE_DATA_DIR="${CMAKE_SOURCE_DIR}"
                                              SINGULATE_BINARY="$<TARGET_FILE:singulate>")
singulate_warnings(test_slurm)
gtest_discover_tests(test_slurm DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS slurm RUN_SERIAL TRUE)
add_dependencies(test_slurm singulate)
# The scripts `singulate slurm submit` writes, run without a cluster; its checks and sbatch calls.
singulate_test(test_slurm_scripts ${CMAKE_CURRENT_LIST_DIR}/slurm/sbatch_scripts_test.cc LIBS singulate_core)
add_dependencies(test_slurm_scripts singulate)
# `cmake --install` into a scratch prefix; the installed binary runs without the source tree.
singulate_test(test_install ${CMAKE_CURRENT_LIST_DIR}/install_test.cc LIBS singulate_core)
target_compile_definitions(test_install PRIVATE CMAKE_COMMAND="${CMAKE_COMMAND}" SINGULATE_BUILD_DIR="${CMAKE_BINARY_DIR}")
add_dependencies(test_install singulate)
# report.html in headless Chromium: every image and link resolves, the page is not blank.
singulate_test(test_report_html ${CMAKE_CURRENT_LIST_DIR}/singulate/report_html_browser_test.cc LIBS singulate_core)
add_dependencies(test_report_html singulate)
