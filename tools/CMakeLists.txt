# One binary, one file per subcommand group (tools/singulate/cmd_*.cc); tools/slurm/
# writes the sbatch scripts of `singulate slurm submit`.
file(GLOB SINGULATE_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/singulate/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/slurm/sbatch_scripts.cc)
add_executable(singulate ${SINGULATE_CLI_SOURCES})
target_include_directories(singulate PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(singulate PRIVATE singulate_sim singulate_core CLI11::CLI11)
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
