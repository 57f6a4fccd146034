#pragma once
// Organised XYZRGB point cloud of a frame, in the robot base frame B.

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "frame/frame.h"

namespace singulate {

using CloudXYZRGB = pcl::PointCloud<pcl::PointXYZRGB>;

/// (height x width) organised cloud, metres, base frame; pixels without a depth
/// reading (or outside the camera's range) are NaN. is_dense is false.
CloudXYZRGB::Ptr organizedCloud(const Frame& frame);

}  // namespace singulate
