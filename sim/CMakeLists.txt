# The simulator: one library per folder (cmake/Layering.cmake checks what each may
# include). It implements the robot interface the core consumes; its headers are included
# relative to the source root ("sim/world/world.h"), the core's relative to src/.
if(NOT TARGET opencv_videoio)
  message(FATAL_ERROR "OpenCV's videoio module is missing (Debian: libopencv-dev brings libopencv-videoio-dev)")
endif()
add_subdirectory(geometry)
add_subdirectory(objects)
add_subdirectory(render)
add_subdirectory(robot)
add_subdirectory(scenario)
add_subdirectory(world)
add_subdirectory(pr2)
add_subdirectory(episode)
add_subdirectory(training)
foreach(target IN ITEMS singulate_sim_geometry singulate_sim_objects singulate_sim_render singulate_sim_robot singulate_sim_scenario singulate_sim_world singulate_sim_pr2 singulate_sim_episode singulate_sim_training)
  target_include_directories(${target} PUBLIC ${CMAKE_SOURCE_DIR})
endforeach()

# singulate_sim: the whole simulator (and the core), for the tools and tests.
add_library(singulate_sim INTERFACE)
target_link_libraries(singulate_sim INTERFACE singulate_core singulate_sim_geometry singulate_sim_objects singulate_sim_render singulate_sim_robot singulate_sim_scenario singulate_sim_world singulate_sim_pr2 singulate_sim_episode singulate_sim_training)
