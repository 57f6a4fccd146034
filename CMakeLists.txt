cmake_minimum_required(VERSION 3.25)
project(singulate VERSION 0.1.0 LANGUAGES C CXX)

# Interactive singulation testbed: a perception/decision core (src/) that sees
# frames only, and a Bullet + OSMesa simulated PR2 workcell (sim/) that serves them.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SINGULATE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SINGULATE_BUILD_BENCHMARKS "Build the Google Benchmark target" ON)
option(SINGULATE_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(SINGULATE_FUZZ "Build the libFuzzer harnesses (clang; the core and simulator instrumented)" OFF)

include(cmake/Warnings.cmake)
include(cmake/Dependencies.cmake)

if(SINGULATE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SINGULATE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SINGULATE_FUZZ needs clang (libFuzzer); use the 'fuzz' preset")
  endif()
  # Coverage for libFuzzer and the sanitizers in every library the harnesses call; the
  # harnesses themselves link -fsanitize=fuzzer (fuzz/CMakeLists.txt).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# Where the binaries find assets/ and scenarios/ unless SINGULATE_DATA_DIR says otherwise.
set(SINGULATE_SOURCE_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}")

add_subdirectory(src)
add_subdirectory(sim)
if(SINGULATE_FUZZ)
  enable_testing()
  add_subdirectory(fuzz)
else()
  add_subdirectory(tools)
endif()

if(SINGULATE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SINGULATE_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

include(cmake/Layering.cmake)
singulate_enforce_core_layering(singulate_core)
