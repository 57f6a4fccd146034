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
include(cmake/Layering.cmake)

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

# Where the binaries find assets/ and scenarios/ unless SINGULATE_DATA_DIR says otherwise:
# beside an installed binary, <bindir>/<SINGULATE_DATA_FROM_BINDIR>; else the source tree.
include(GNUInstallDirs)
set(SINGULATE_SOURCE_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
set(SINGULATE_INSTALL_DATA_DIR "${CMAKE_INSTALL_DATADIR}/singulate")
file(RELATIVE_PATH SINGULATE_DATA_FROM_BINDIR "/${CMAKE_INSTALL_BINDIR}" "/${SINGULATE_INSTALL_DATA_DIR}")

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

# `cmake --install`: the binary on PATH, its data where dataDir() looks for it.
if(NOT SINGULATE_FUZZ)
  install(TARGETS singulate RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(DIRECTORY assets scenarios DESTINATION ${SINGULATE_INSTALL_DATA_DIR})
  install(FILES tools/plot_report.py tools/plot_roc.py tools/plot_sweep.py
          DESTINATION ${SINGULATE_INSTALL_DATA_DIR}/tools)
  install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
  # `cpack -G DEB` in the build folder: a .deb of the same install.
  set(CPACK_PACKAGE_NAME singulate)
  set(CPACK_PACKAGE_CONTACT "Singulate developers")
  set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Interactive singulation of objects from a pile, on a simulated PR2")
  set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
  set(CPACK_DEBIAN_PACKAGE_DEPENDS "python3-matplotlib")
  set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
  set(CPACK_GENERATOR DEB)
  include(CPack)
endif()

# Each folder includes only the folders it depends on, without cycles; the core never the simulator.
singulate_check_layering()
