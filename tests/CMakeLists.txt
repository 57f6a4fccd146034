find_package(GTest REQUIRED)
include(GoogleTest)

# singulate_test(<name> <source>... LIBS <lib>...): one GoogleTest executable,
# its tests registered with ctest one by one.
function(singulate_test name)
  cmake_parse_arguments(T "" "" "LIBS" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main GTest::gmock)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE SINGULATE_TEST_DATA_DIR="${CMAKE_SOURCE_DIR}/tests/data"
                                             SINGULATE_SOURCE_DATA_DIR="${CMAKE_SOURCE_DIR}"
                                             SINGULATE_BINARY="$<TARGET_FILE:singulate>")
  singulate_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

singulate_test(test_common common/error_test.cc common/file_io_test.cc common/polygon_test.cc common/random_test.cc
  common/yaml_fields_test.cc common/config_fields_test.cc common/gaussian_sampling_test.cc common/hash_test.cc
  common/parallel_rows_test.cc
               LIBS singulate_core)
singulate_test(test_frame frame/frame_io_test.cc frame/point_cloud_test.cc LIBS singulate_core)
singulate_test(test_robot robot/table_reach_test.cc LIBS singulate_core)

# Each component keeps its own list so parallel work does not collide.
include(${CMAKE_CURRENT_SOURCE_DIR}/sim/tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/sim/episode/tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/sim/training/tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/sim/render/tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/perception/tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/planning/tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/tools/tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/decision/tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/metrics/tests.cmake)
