# The core (src/) must see the world only through frames and the robot interface.
# Fail the configure step if it links, directly or transitively, anything of sim/
# or the simulator's libraries.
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

function(singulate_enforce_core_layering core_target)
  set(all "")
  _singulate_collect_links(${core_target} all)
  foreach(lib IN LISTS all)
    if(lib MATCHES "singulate_sim|Bullet|bullet|OSMesa|osmesa|OSMESA|urdf|URDF|assimp")
      message(FATAL_ERROR "Layering violation: core target '${core_target}' links '${lib}'. "
                          "src/ may depend on Eigen, PCL and OpenCV only; the simulator stays in sim/.")
    endif()
  endforeach()
endfunction()
