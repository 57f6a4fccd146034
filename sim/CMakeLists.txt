# singulate_sim: the Bullet world, URDF robot, meshes, piles, the OSMesa Kinect and
# the ground-truth oracle. It implements the robot interface the core consumes.

# The default scenario is compiled in, so the binary runs with no files given.
file(READ ${CMAKE_SOURCE_DIR}/scenarios/default.yaml SINGULATE_DEFAULT_SCENARIO)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/scenarios/default.yaml)
configure_file(scenario/default_scenario_text.h.in ${CMAKE_BINARY_DIR}/generated/sim/scenario/default_scenario_text.h @ONLY)

add_library(singulate_sim
  episode/arrangement_picture.cc
  episode/episode_runner.cc
  episode/episode_video.cc
  episode/ground_truth_observer.cc
  episode/step_picture.cc
  geometry/mesh.cc
  objects/item_type.cc
  robot/robot_model.cc
  robot/arm_kinematics.cc
  robot/manipulation_config.cc
  robot/robot_multibody.cc
  robot/simulated_pr2.cc
  robot/grasp_trial.cc
  scenario/scenario.cc
  world/contact_islands.cc
  world/item_placement.cc
  world/physics_config.cc
  world/oracle.cc
  world/scene.cc
  world/scene_camera.cc
  world/world.cc
)
target_include_directories(singulate_sim PUBLIC ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
# OpenCV's videoio (episode videos) is for the simulator's outputs only; the core does not link it.
if(NOT TARGET opencv_videoio)
  message(FATAL_ERROR "OpenCV's videoio module is missing (Debian: libopencv-dev brings libopencv-videoio-dev)")
endif()
target_link_libraries(singulate_sim PUBLIC singulate_core PkgConfig::BULLET PkgConfig::OSMESA PkgConfig::URDFDOM
                                          assimp::assimp orocos-kdl opencv_videoio)
target_compile_definitions(singulate_sim PRIVATE SINGULATE_SOURCE_DATA_DIR="${SINGULATE_SOURCE_DATA_DIR}")
set_property(SOURCE episode/episode_runner.cc APPEND PROPERTY COMPILE_DEFINITIONS SINGULATE_VERSION="${PROJECT_VERSION}")
singulate_warnings(singulate_sim)
# The renderer (issue 3) lives in sim/render and adds its sources here.
include(${CMAKE_CURRENT_SOURCE_DIR}/render/sources.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/training/sources.cmake OPTIONAL)
