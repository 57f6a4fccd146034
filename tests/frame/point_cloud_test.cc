#include "frame/point_cloud.h"

#include <gtest/gtest.h>

#include <cmath>

namespace singulate {
namespace {

TEST(OrganizedCloud, BackProjectsIntoTheBaseFrame) {
  Frame f;
  f.intrinsics.width = 8;
  f.intrinsics.height = 6;
  f.intrinsics.fx = f.intrinsics.fy = 10.0;
  f.intrinsics.cx = 3.5;
  f.intrinsics.cy = 2.5;
  f.rgb = cv::Mat(6, 8, CV_8UC3, cv::Scalar(10, 20, 30));  // BGR
  f.depth = cv::Mat(6, 8, CV_16UC1, cv::Scalar(1000));      // 1 m
  f.depth.at<std::uint16_t>(1, 2) = 0;                      // no reading
  f.depth.at<std::uint16_t>(0, 0) = 100;                    // 0.1 m: below min range
  // Camera 1 m above the base origin, looking straight down (optical z = -base z).
  f.X_BC.linear() << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  f.X_BC.translation() = Eigen::Vector3d(0, 0, 1);

  const auto cloud = organizedCloud(f);
  ASSERT_EQ(cloud->width, 8u);
  ASSERT_EQ(cloud->height, 6u);
  EXPECT_FALSE(cloud->is_dense);
  const auto& p = cloud->at(5, 4);  // (u, v) = (5, 4)
  EXPECT_NEAR(p.x, (5 - 3.5) / 10.0, 1e-6);
  EXPECT_NEAR(p.y, -(4 - 2.5) / 10.0, 1e-6);
  EXPECT_NEAR(p.z, 0.0, 1e-6);  // on the floor plane z = 0
  EXPECT_EQ(p.r, 30);
  EXPECT_EQ(p.b, 10);
  EXPECT_TRUE(std::isnan(cloud->at(2, 1).x));
  EXPECT_TRUE(std::isnan(cloud->at(0, 0).z));
}

}  // namespace
}  // namespace singulate
