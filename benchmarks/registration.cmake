# Registration accuracy of the push evaluation against simulator ground truth: a plain
# executable (not a Google Benchmark) printing per-type error percentiles as a Markdown table.
add_executable(registration_accuracy ${CMAKE_CURRENT_LIST_DIR}/registration_accuracy.cc)
target_link_libraries(registration_accuracy PRIVATE singulate_sim CLI11::CLI11)
target_include_directories(registration_accuracy PRIVATE ${CMAKE_SOURCE_DIR})
singulate_warnings(registration_accuracy)
# Grasp trials of the grasp planner and the simulated grasp against ground truth: a plain
# executable printing, per item type and neighbour layout, how often the item is lifted alone.
add_executable(grasp_trials ${CMAKE_CURRENT_LIST_DIR}/grasp_trials.cc)
target_link_libraries(grasp_trials PRIVATE singulate_sim CLI11::CLI11)
target_include_directories(grasp_trials PRIVATE ${CMAKE_SOURCE_DIR})
singulate_warnings(grasp_trials)
