# libFuzzer harnesses, one per loader of user input (the 'fuzz' preset builds them with
# clang, AddressSanitizer and UBSan). Each runs as a ctest with label 'fuzz' for
# SINGULATE_FUZZ_SECONDS on a working copy of its seed corpus, built here from the
# shipped files (scenarios, models, the robot, items) and the seeds in fuzz/corpus/.
set(SINGULATE_FUZZ_SECONDS 30 CACHE STRING "Seconds each fuzz smoke test runs")

set(FUZZ_CORPUS ${CMAKE_CURRENT_BINARY_DIR}/corpus)
set(SEPARATOR "\n#---\n")

function(singulate_fuzzer name)
  cmake_parse_arguments(F "" "" "LIBS;SEEDS" ${ARGN})
  add_executable(${name} ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cc)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${F_LIBS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  singulate_warnings(${name})
  file(MAKE_DIRECTORY ${FUZZ_CORPUS}/${name})
  foreach(seed IN LISTS F_SEEDS)
    get_filename_component(seed_name ${seed} NAME)
    configure_file(${seed} ${FUZZ_CORPUS}/${name}/${seed_name} COPYONLY)
  endforeach()
  add_test(NAME ${name}
           COMMAND ${name} -max_total_time=${SINGULATE_FUZZ_SECONDS} -timeout=20 -rss_limit_mb=4096
                   -dict=${CMAKE_CURRENT_SOURCE_DIR}/dict/singulate.dict -print_final_stats=1 ${FUZZ_CORPUS}/${name})
  # lsan.supp: leaks inside third-party libraries (assimp) that no caller can free.
  set_tests_properties(${name} PROPERTIES LABELS fuzz ENVIRONMENT
    "SINGULATE_DATA_DIR=${CMAKE_SOURCE_DIR};LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
endfunction()

# Two-part seeds ("part one, separator, part two"), written at configure time.
function(two_part_seed out first second)
  file(READ ${first} a)
  file(READ ${second} b)
  file(WRITE ${out} "${a}${SEPARATOR}${b}")
endfunction()
set(GENERATED_SEEDS ${CMAKE_CURRENT_BINARY_DIR}/seeds)
foreach(item box_flat toy_l can_bands)
  two_part_seed(${GENERATED_SEEDS}/item_${item} ${CMAKE_SOURCE_DIR}/assets/objects/${item}/item.yaml
                ${CMAKE_SOURCE_DIR}/assets/objects/${item}/mesh.obj)
endforeach()

singulate_fuzzer(fuzz_scenario LIBS singulate_sim
  SEEDS ${CMAKE_SOURCE_DIR}/scenarios/default.yaml ${CMAKE_SOURCE_DIR}/scenarios/paper_a.yaml
        ${CMAKE_SOURCE_DIR}/scenarios/paper_b.yaml ${CMAKE_SOURCE_DIR}/scenarios/concave_round.yaml
        ${CMAKE_SOURCE_DIR}/scenarios/training_clutter.yaml ${CMAKE_SOURCE_DIR}/scenarios/single_item.yaml)
singulate_fuzzer(fuzz_model LIBS singulate_core
  SEEDS ${CMAKE_SOURCE_DIR}/assets/models/likelihood_trained.yaml
        ${CMAKE_SOURCE_DIR}/assets/models/likelihood_paper_style.yaml
        ${CMAKE_SOURCE_DIR}/fuzz/corpus/model/split_gain.yaml)
singulate_fuzzer(fuzz_config LIBS singulate_core SEEDS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/config/overrides)
singulate_fuzzer(fuzz_urdf LIBS singulate_sim SEEDS ${CMAKE_SOURCE_DIR}/assets/pr2/pr2.urdf
                 ${CMAKE_CURRENT_SOURCE_DIR}/corpus/urdf/two_links.urdf ${CMAKE_CURRENT_SOURCE_DIR}/corpus/urdf/urdfdom_error_path_leak.urdf)
singulate_fuzzer(fuzz_item LIBS singulate_sim
  SEEDS ${GENERATED_SEEDS}/item_box_flat ${GENERATED_SEEDS}/item_toy_l ${GENERATED_SEEDS}/item_can_bands
        ${CMAKE_CURRENT_SOURCE_DIR}/corpus/item/assimp_obj_leak)
singulate_fuzzer(fuzz_frame LIBS singulate_core SEEDS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/frame/frame_32x24)
singulate_fuzzer(fuzz_results LIBS singulate_core SEEDS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/results/one_episode)
# run.json is read by `singulate replay`; its reader lives in the command line's sources.
singulate_fuzzer(fuzz_run_record LIBS singulate_sim SEEDS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/run_record/one_run)
target_sources(fuzz_run_record PRIVATE ${CMAKE_SOURCE_DIR}/tools/singulate/run_provenance.cc)
