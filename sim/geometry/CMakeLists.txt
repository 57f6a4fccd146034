# Triangle meshes (assimp) and Bullet-Eigen conversions.
singulate_folder_library(singulate_sim_geometry FOLDER sim/geometry
  SOURCES mesh.cc
  DEPENDS singulate_common
  LIBS PkgConfig::BULLET assimp::assimp ${OpenCV_LIBS})
target_include_directories(singulate_sim_geometry SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
