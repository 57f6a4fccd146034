# One binary, one file per subcommand group (tools/singulate/cmd_*.cc); tools/slurm/
# writes the sbatch scripts of `singulate slurm submit`.
add_executable(singulate
  singulate/batch_manifest.cc
  singulate/batch_options.cc
  singulate/batch_progress.cc
  singulate/batch_runner.cc
  singulate/cmd_batch.cc
  singulate/cmd_config.cc
  singulate/cmd_perception.cc
  singulate/cmd_primitives.cc
  singulate/cmd_render.cc
  singulate/cmd_replay.cc
  singulate/cmd_report.cc
  singulate/cmd_run.cc
  singulate/cmd_scene.cc
  singulate/cmd_slurm.cc
  singulate/cmd_sweep.cc
  singulate/cmd_training.cc
  singulate/main.cc
  singulate/python_figures.cc
  singulate/run_provenance.cc
  singulate/video_options.cc
  singulate/worker_pool.cc
  slurm/sbatch_scripts.cc)
target_include_directories(singulate PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(singulate PRIVATE singulate_sim singulate_core CLI11::CLI11)

# The commit the source tree was at when it was configured, for batch manifests ("" outside a
# git checkout). A commit or a checkout re-runs the configure step, so it stays current.
set(SINGULATE_GIT_COMMIT "")
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                  OUTPUT_VARIABLE SINGULATE_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE git_rc)
  if(NOT git_rc EQUAL 0)
    set(SINGULATE_GIT_COMMIT "")
  endif()
  foreach(git_file IN ITEMS HEAD logs/HEAD)
    execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --path-format=absolute --git-path ${git_file}
                    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE git_path OUTPUT_STRIP_TRAILING_WHITESPACE
                    ERROR_QUIET)
    if(git_path AND EXISTS "${git_path}")
      set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${git_path}")
    endif()
  endforeach()
endif()
set_property(SOURCE singulate/batch_manifest.cc APPEND PROPERTY COMPILE_DEFINITIONS
             SINGULATE_GIT_COMMIT="${SINGULATE_GIT_COMMIT}")
singulate_warnings(singulate)

# Asset generator: writes assets/objects/ (meshes, textures, item YAML). Run by hand.
add_executable(make_objects make_objects.cc)
target_include_directories(make_objects PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(make_objects PRIVATE singulate_sim CLI11::CLI11)
singulate_warnings(make_objects)

# A single-node Slurm cluster run by the calling process, for the `slurm` tests and benchmarks.
add_library(singulate_slurm_local STATIC slurm/local_cluster.cc)
target_include_directories(singulate_slurm_local PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(singulate_slurm_local PUBLIC fmt::fmt)
singulate_warnings(singulate_slurm_local)
