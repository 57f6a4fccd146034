#include "frame/point_cloud.h"

#include <limits>

namespace singulate {

CloudXYZRGB::Ptr organizedCloud(const Frame& frame) {
  const CameraIntrinsics& k = frame.intrinsics;
  auto cloud = std::make_shared<CloudXYZRGB>(static_cast<std::uint32_t>(k.width), static_cast<std::uint32_t>(k.height));
  cloud->is_dense = false;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const Eigen::Matrix3f R = frame.X_BC.linear().cast<float>();
  const Eigen::Vector3f t = frame.X_BC.translation().cast<float>();
  const float inv_fx = static_cast<float>(1.0 / k.fx), inv_fy = static_cast<float>(1.0 / k.fy);
  const float scale = static_cast<float>(frame.depth_scale);
  const float zmin = static_cast<float>(k.min_range), zmax = static_cast<float>(k.max_range);

  for (int v = 0; v < k.height; ++v) {
    const std::uint16_t* depth_row = frame.depth.ptr<std::uint16_t>(v);
    const cv::Vec3b* rgb_row = frame.rgb.ptr<cv::Vec3b>(v);
    pcl::PointXYZRGB* out = &(*cloud)[static_cast<std::size_t>(v) * k.width];
    const float y_over_z = (static_cast<float>(v) - static_cast<float>(k.cy)) * inv_fy;
    for (int u = 0; u < k.width; ++u) {
      pcl::PointXYZRGB& p = out[u];
      const cv::Vec3b& bgr = rgb_row[u];
      p.b = bgr[0];
      p.g = bgr[1];
      p.r = bgr[2];
      const float z = static_cast<float>(depth_row[u]) * scale;
      if (depth_row[u] == 0 || z < zmin || z > zmax) {
        p.x = p.y = p.z = nan;
        continue;
      }
      // Back-project in the optical frame, then move to the base frame.
      const Eigen::Vector3f p_C((static_cast<float>(u) - static_cast<float>(k.cx)) * inv_fx * z, y_over_z * z, z);
      const Eigen::Vector3f p_B = R * p_C + t;
      p.x = p_B.x();
      p.y = p_B.y();
      p.z = p_B.z();
    }
  }
  return cloud;
}

}  // namespace singulate
