# The OSMesa Kinect: the renderer, its noise model and depth previews.
singulate_folder_library(singulate_sim_render FOLDER sim/render
  SOURCES depth_preview.cc kinect_noise.cc kinect_renderer.cc osmesa_context.cc shaders.cc
  DEPENDS singulate_sim_geometry singulate_frame
  LIBS PkgConfig::OSMESA)
