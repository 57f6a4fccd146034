# One static library per source folder, and the rules between them.
#
#   singulate_folder_library(<target> FOLDER <folder> SOURCES <file>... [DEPENDS <folder target>...]
#                            [LIBS <external library>...])
#
# declares the library of one folder (a path below the source root, e.g. src/perception or
# sim/world): its sources, relative to the folder, the folder libraries it uses (DEPENDS)
# and the external ones (LIBS). singulate_check_layering() then fails the configure step
# when
#   - a file of a folder includes a header of another folder that is not among the
#     folders it depends on, directly or through them;
#   - the folders' dependencies form a cycle;
#   - a folder of the core (src/) depends on a folder of the simulator (sim/), or links,
#     directly or transitively, the simulator's libraries (Bullet, OSMesa, urdfdom,
#     assimp): the core sees the world only through frames and the robot interface.
# Headers are found by listing each folder's files (the check only reads them; the
# libraries are built from their explicit SOURCES lists).

set_property(GLOBAL PROPERTY SINGULATE_FOLDER_LIBRARIES "")

function(singulate_folder_library target)
  cmake_parse_arguments(L "" "FOLDER" "SOURCES;DEPENDS;LIBS" ${ARGN})
  if(NOT L_FOLDER OR NOT L_SOURCES)
    message(FATAL_ERROR "singulate_folder_library(${target}): FOLDER and SOURCES are required")
  endif()
  if(L_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "singulate_folder_library(${target}): unexpected arguments ${L_UNPARSED_ARGUMENTS}")
  endif()
  list(TRANSFORM L_SOURCES PREPEND "${CMAKE_SOURCE_DIR}/${L_FOLDER}/")
  add_library(${target} STATIC ${L_SOURCES})
  target_link_libraries(${target} PUBLIC ${L_DEPENDS} ${L_LIBS})
  set_target_properties(${target} PROPERTIES SINGULATE_FOLDER "${L_FOLDER}" SINGULATE_DEPENDS "${L_DEPENDS}")
  singulate_warnings(${target})
  set_property(GLOBAL APPEND PROPERTY SINGULATE_FOLDER_LIBRARIES ${target})
endfunction()

# The folder an #include "<path>" names: sim/<dir> for "sim/<dir>/...", src/<dir> for a core
# header ("perception/...", resolved against src/); empty for anything else.
function(_singulate_include_folder include out_var)
  set(folder "")
  if(include MATCHES "^sim/([^/]+)/")
    set(folder "sim/${CMAKE_MATCH_1}")
  elseif(include MATCHES "^([^/]+)/" AND IS_DIRECTORY "${CMAKE_SOURCE_DIR}/src/${CMAKE_MATCH_1}")
    set(folder "src/${CMAKE_MATCH_1}")
  endif()
  set(${out_var} "${folder}" PARENT_SCOPE)
endfunction()

# Folder targets reachable from `target` through DEPENDS, the target itself excluded.
# Fails on a cycle (`path` is the chain of targets being expanded).
function(_singulate_folder_closure target path out_var)
  get_target_property(deps ${target} SINGULATE_DEPENDS)
  set(closure "")
  foreach(dep IN LISTS deps)
    if(dep IN_LIST path OR dep STREQUAL target)
      string(REPLACE ";" " -> " chain "${path};${target};${dep}")
      message(FATAL_ERROR "Layering: the folders depend on each other in a cycle: ${chain}")
    endif()
    list(APPEND closure ${dep})
    _singulate_folder_closure(${dep} "${path};${target}" sub)
    list(APPEND closure ${sub})
  endforeach()
  list(REMOVE_DUPLICATES closure)
  set(${out_var} "${closure}" PARENT_SCOPE)
endfunction()

# Every library `target` links, directly or transitively.
function(_singulate_collect_links target out_var)
  set(seen "${${out_var}}")
  get_target_property(libs ${target} LINK_LIBRARIES)
  get_target_property(ilibs ${target} INTERFACE_LINK_LIBRARIES)
  foreach(lib IN LISTS libs ilibs)
    if(NOT lib OR lib MATCHES "NOTFOUND$" OR lib IN_LIST seen)
      continue()
    endif()
    list(APPEND seen ${lib})
    if(TARGET ${lib})
      _singulate_collect_links(${lib} seen)
    endif()
  endforeach()
  set(${out_var} "${seen}" PARENT_SCOPE)
endfunction()

function(singulate_check_layering)
  get_property(targets GLOBAL PROPERTY SINGULATE_FOLDER_LIBRARIES)
  foreach(target IN LISTS targets)
    get_target_property(folder ${target} SINGULATE_FOLDER)
    _singulate_folder_closure(${target} "" closure)
    set(allowed "${folder}")
    foreach(dep IN LISTS closure)
      get_target_property(dep_folder ${dep} SINGULATE_FOLDER)
      list(APPEND allowed "${dep_folder}")
      if(folder MATCHES "^src/" AND dep_folder MATCHES "^sim/")
        message(FATAL_ERROR "Layering: core folder ${folder} depends on the simulator's ${dep_folder}")
      endif()
    endforeach()
    if(folder MATCHES "^src/")
      set(links "")
      _singulate_collect_links(${target} links)
      foreach(lib IN LISTS links)
        if(lib MATCHES "singulate_sim|Bullet|bullet|OSMesa|osmesa|OSMESA|urdf|URDF|assimp")
          message(FATAL_ERROR "Layering: core target '${target}' (${folder}) links '${lib}'. "
                              "src/ sees the world through frames and the robot interface; the simulator stays in sim/.")
        endif()
      endforeach()
    endif()
    file(GLOB files RELATIVE "${CMAKE_SOURCE_DIR}" "${CMAKE_SOURCE_DIR}/${folder}/*.h" "${CMAKE_SOURCE_DIR}/${folder}/*.cc")
    foreach(file IN LISTS files)
      file(STRINGS "${CMAKE_SOURCE_DIR}/${file}" lines REGEX "^[ \t]*#[ \t]*include[ \t]*\"")
      foreach(line IN LISTS lines)
        string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*\"([^\"]+)\".*$" "\\1" include "${line}")
        _singulate_include_folder("${include}" included)
        if(included AND NOT included IN_LIST allowed)
          message(FATAL_ERROR "Layering: ${file} includes \"${include}\" of ${included}, "
                              "but ${target} (${folder}) does not depend on ${included}. "
                              "Add it to DEPENDS if the dependency is meant, and keep the folders free of cycles.")
        endif()
      endforeach()
    endforeach()
  endforeach()
endfunction()
