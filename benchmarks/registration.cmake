# Registration accuracy of the push evaluation against simulator ground truth: a plain
# executable (not a Google Benchmark) printing per-type error percentiles as a Markdown table.
add_executable(registration_accuracy ${CMAKE_CURRENT_LIST_DIR}/registration_accuracy.cc)
target_link_libraries(registration_accuracy PRIVATE singulate_sim CLI11::CLI11)
target_include_directories(registration_accuracy PRIVATE ${CMAKE_SOURCE_DIR})
singulate_warnings(registration_accuracy)
