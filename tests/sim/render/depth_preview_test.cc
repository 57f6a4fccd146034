// Tests of sim/render/depth_preview.
#include "sim/render/depth_preview.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/error.h"

namespace singulate::sim {
namespace {

cv::Vec3b turbo(int index) {
  cv::Mat one(1, 1, CV_8UC1, cv::Scalar(index)), out;
  cv::applyColorMap(one, out, cv::COLORMAP_TURBO);
  return out.at<cv::Vec3b>(0, 0);
}

TEST(DepthPreview, MapsRangeToColoursAndMissingToBlack) {
  cv::Mat depth_mm(2, 3, CV_16UC1);
  depth_mm.at<std::uint16_t>(0, 0) = 500;   // near end
  depth_mm.at<std::uint16_t>(0, 1) = 4000;  // far end
  depth_mm.at<std::uint16_t>(0, 2) = 0;     // no reading
  depth_mm.at<std::uint16_t>(1, 0) = 100;   // nearer than near: clamped
  depth_mm.at<std::uint16_t>(1, 1) = 9000;  // beyond far: clamped
  depth_mm.at<std::uint16_t>(1, 2) = 2250;  // middle
  const cv::Mat p = depthPreview(depth_mm, 0.001, 0.5, 4.0);
  ASSERT_EQ(p.type(), CV_8UC3);
  EXPECT_EQ(p.at<cv::Vec3b>(0, 0), turbo(0));
  EXPECT_EQ(p.at<cv::Vec3b>(0, 1), turbo(255));
  EXPECT_EQ(p.at<cv::Vec3b>(0, 2), cv::Vec3b(0, 0, 0));
  EXPECT_EQ(p.at<cv::Vec3b>(1, 0), turbo(0));
  EXPECT_EQ(p.at<cv::Vec3b>(1, 1), turbo(255));
  // 2.25 m is index 127.5: either neighbour, depending on rounding.
  EXPECT_TRUE(p.at<cv::Vec3b>(1, 2) == turbo(127) || p.at<cv::Vec3b>(1, 2) == turbo(128)) << p.at<cv::Vec3b>(1, 2);

  cv::Mat depth_m(1, 2, CV_32FC1);
  depth_m.at<float>(0, 0) = 4.0f;
  depth_m.at<float>(0, 1) = 0.0f;
  const cv::Mat q = depthPreview(depth_m, 123.0, 0.5, 4.0);  // metres: scale ignored
  EXPECT_EQ(q.at<cv::Vec3b>(0, 0), turbo(255));
  EXPECT_EQ(q.at<cv::Vec3b>(0, 1), cv::Vec3b(0, 0, 0));
}

TEST(DepthPreview, RejectsBadInput) {
  EXPECT_THROW(depthPreview(cv::Mat(2, 2, CV_8UC1, cv::Scalar(1)), 0.001, 0.5, 4.0), InputError);
  EXPECT_THROW(depthPreview(cv::Mat(2, 2, CV_16UC1, cv::Scalar(1)), 0.001, 4.0, 4.0), InputError);
  Frame f;
  f.depth = cv::Mat(4, 4, CV_16UC1, cv::Scalar(1000));
  EXPECT_THROW(writeDepthPreview(f, "/nonexistent_dir_for_test/preview.png"), InputError);
}

TEST(DepthPreview, WritesFramePreviewPng) {
  Frame f;
  f.intrinsics.width = 8;
  f.intrinsics.height = 6;
  f.depth = cv::Mat(6, 8, CV_16UC1, cv::Scalar(1000));
  f.depth.at<std::uint16_t>(2, 3) = 0;
  const auto path = std::filesystem::temp_directory_path() /
                    ("singulate_depth_preview_" + std::to_string(::getpid()) + ".png");
  writeDepthPreview(f, path);
  const cv::Mat back = cv::imread(path.string(), cv::IMREAD_COLOR);
  std::filesystem::remove(path);
  ASSERT_EQ(back.size(), cv::Size(8, 6));
  EXPECT_EQ(cv::norm(back, depthPreview(f), cv::NORM_INF), 0.0);
  EXPECT_EQ(back.at<cv::Vec3b>(2, 3), cv::Vec3b(0, 0, 0));
}

}  // namespace
}  // namespace singulate::sim
