# The Bullet world: table, robot and items, pile placement, the scene camera and the ground-truth oracle.
singulate_folder_library(singulate_sim_world FOLDER sim/world
  SOURCES contact_islands.cc item_placement.cc oracle.cc scene.cc scene_camera.cc world.cc
  DEPENDS singulate_sim_scenario singulate_sim_robot singulate_sim_render singulate_sim_objects singulate_perception singulate_robot)
