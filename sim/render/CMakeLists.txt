# The OSMesa Kinect: the renderer, its noise model and depth previews.
singulate_folder_library(singulate_sim_render FOLDER sim/render
  SOURCES depth_preview.cc kinect_noise.cc kinect_renderer.cc osmesa_context.cc shaders.cc
  DEPENDS singulate_sim_geometry singulate_frame
  LIBS PkgConfig::OSMESA)
# The noise model's per-pixel loops compute both sides of a selection, so the compiler may
# vectorise them only when floating-point operations neither set errno nor trap. Neither
# flag changes a result.
set_source_files_properties(kinect_noise.cc PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
