# Renderer and Kinect noise model (issue 3).
singulate_test(test_render
  ${CMAKE_CURRENT_LIST_DIR}/kinect_renderer_test.cc
  ${CMAKE_CURRENT_LIST_DIR}/kinect_noise_test.cc
  ${CMAKE_CURRENT_LIST_DIR}/depth_preview_test.cc
  LIBS singulate_sim)
