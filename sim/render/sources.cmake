# The OSMesa Kinect renderer and its noise model (issue 3).
target_sources(singulate_sim PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/depth_preview.cc
  ${CMAKE_CURRENT_LIST_DIR}/kinect_noise.cc
  ${CMAKE_CURRENT_LIST_DIR}/kinect_renderer.cc
  ${CMAKE_CURRENT_LIST_DIR}/osmesa_context.cc
  ${CMAKE_CURRENT_LIST_DIR}/shaders.cc
)
