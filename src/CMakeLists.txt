# The core: one library per folder (cmake/Layering.cmake checks what each may include).
# It depends on Eigen, PCL and OpenCV (plus the yaml-cpp, fmt, spdlog and nlohmann-json
# utilities) only, and never on the simulator. Its headers are included relative to src/.
add_subdirectory(common)
add_subdirectory(frame)
add_subdirectory(robot)
add_subdirectory(perception)
add_subdirectory(planning)
add_subdirectory(decision)
add_subdirectory(metrics)

# singulate_core: the whole core, for tools and tests that use most of it.
add_library(singulate_core INTERFACE)
target_link_libraries(singulate_core INTERFACE singulate_common singulate_frame singulate_robot singulate_perception
                                               singulate_planning singulate_decision singulate_metrics)
