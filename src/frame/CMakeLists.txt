# Frame (RGB, depth, intrinsics, camera pose), its folder format and point clouds.
singulate_folder_library(singulate_frame FOLDER src/frame
  SOURCES camera.cc frame_io.cc point_cloud.cc
  DEPENDS singulate_common
  LIBS ${OpenCV_LIBS} singulate_pcl)
target_include_directories(singulate_frame SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
