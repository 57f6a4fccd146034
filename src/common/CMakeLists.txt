# Errors, file I/O, data paths, polygons, the seeded generator, strict YAML and config fields.
singulate_folder_library(singulate_common FOLDER src/common
  SOURCES error.cc file_io.cc gaussian_sampling.cc hash.cc paths.cc polygon.cc random.cc yaml_fields.cc
  LIBS Eigen3::Eigen ${SINGULATE_YAML} fmt::fmt spdlog::spdlog nlohmann_json::nlohmann_json)
target_include_directories(singulate_common PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_compile_definitions(singulate_common PRIVATE SINGULATE_SOURCE_DATA_DIR="${SINGULATE_SOURCE_DATA_DIR}"
                                                    SINGULATE_DATA_FROM_BINDIR="${SINGULATE_DATA_FROM_BINDIR}")
