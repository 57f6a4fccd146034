# singulate_core: perception, decision, planning, metrics, frames.
# Depends on Eigen, PCL and OpenCV (plus yaml-cpp/fmt/spdlog/json utilities) only;
# cmake/Layering.cmake fails the configure step if it ever links the simulator.
add_library(singulate_core
  common/error.cc
  common/file_io.cc
  common/paths.cc
  common/polygon.cc
  common/random.cc
  common/yaml_fields.cc
  frame/camera.cc
  frame/frame_io.cc
  frame/point_cloud.cc
  robot/table_reach.cc
)
target_include_directories(singulate_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(singulate_core PRIVATE SINGULATE_SOURCE_DATA_DIR="${SINGULATE_SOURCE_DATA_DIR}"
                                                  SINGULATE_DATA_FROM_BINDIR="${SINGULATE_DATA_FROM_BINDIR}")
target_link_libraries(singulate_core PUBLIC
  Eigen3::Eigen singulate_pcl ${OpenCV_LIBS} ${SINGULATE_YAML} fmt::fmt spdlog::spdlog nlohmann_json::nlohmann_json)
target_include_directories(singulate_core SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
singulate_warnings(singulate_core)
# Perception (issue 4) keeps its source list beside its code.
include(${CMAKE_CURRENT_SOURCE_DIR}/perception/sources.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/planning/sources.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/decision/sources.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/metrics/sources.cmake OPTIONAL)
