# Item types: meshes, textures, masses and friction of the pile items.
singulate_folder_library(singulate_sim_objects FOLDER sim/objects
  SOURCES item_type.cc
  DEPENDS singulate_sim_geometry)
