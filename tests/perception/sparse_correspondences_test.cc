// Tests for perception/sparse_correspondences: Harris corners + pyramidal LK.
#include "perception/sparse_correspondences.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "common/random.h"

namespace singulate::perception {
namespace {

// A textured frame: random grey-level blocks (corners everywhere), blurred a little so
// LK has gradients to work with; constant 1 m depth.
Frame texturedFrame(std::uint64_t seed) {
  RandomGenerator rng(seed);
  cv::Mat small(60, 80, CV_8UC3);
  for (int v = 0; v < small.rows; ++v)
    for (int u = 0; u < small.cols; ++u)
      small.at<cv::Vec3b>(v, u) = cv::Vec3b(static_cast<std::uint8_t>(rng.uniformInt(0, 255)),
                                            static_cast<std::uint8_t>(rng.uniformInt(0, 255)),
                                            static_cast<std::uint8_t>(rng.uniformInt(0, 255)));
  Frame f;
  cv::resize(small, f.rgb, cv::Size(640, 480), 0, 0, cv::INTER_NEAREST);
  cv::GaussianBlur(f.rgb, f.rgb, cv::Size(5, 5), 1.0);
  f.depth = cv::Mat(480, 640, CV_16UC1, cv::Scalar(1000));
  return f;
}

Frame shifted(const Frame& f, double du, double dv) {
  Frame g = f;
  g.depth = f.depth.clone();  // cv::Mat copies share pixels
  g.rgb = cv::Mat();
  const cv::Mat M = (cv::Mat_<double>(2, 3) << 1, 0, du, 0, 1, dv);
  cv::warpAffine(f.rgb, g.rgb, M, f.rgb.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
  return g;
}

std::vector<int> centralSquare(int half) {
  std::vector<int> px;
  for (int v = 240 - half; v < 240 + half; ++v)
    for (int u = 320 - half; u < 320 + half; ++u) px.push_back(v * 640 + u);
  return px;
}

TEST(SparseCorrespondenceConfig, DefaultsValidate) {
  Problems p;
  SparseCorrespondenceConfig{}.validate(&p, "f", "sparse");
  EXPECT_TRUE(p.empty());
  SparseCorrespondenceConfig bad;
  bad.lk_window_px = 20;
  bad.validate(&p, "f", "sparse");
  ASSERT_EQ(p.list().size(), 1u);
  EXPECT_EQ(p.list()[0].field, "sparse.lk_window_px");
}

class SparseShift : public ::testing::TestWithParam<std::pair<double, double>> {};

TEST_P(SparseShift, RecoversAKnownImageShift) {
  const auto [du, dv] = GetParam();
  const Frame before = texturedFrame(1);
  const Frame after = shifted(before, du, dv);
  const SparseCorrespondences s =
      findSparseCorrespondences(before, after, centralSquare(100), {}, SparseCorrespondenceConfig{});
  ASSERT_GE(s.size(), 50);
  // Every pair within 0.5 px of the true shift, as required (observed worst 0.05 px).
  double worst = 0;
  for (int i = 0; i < s.size(); ++i) {
    const Eigen::Vector2d flow = s.uv_after.row(i) - s.uv_before.row(i);
    worst = std::max(worst, (flow - Eigen::Vector2d(du, dv)).norm());
  }
  EXPECT_LT(worst, 0.5);
  // Corners lie inside the mask.
  for (int i = 0; i < s.size(); ++i) {
    EXPECT_GE(s.uv_before(i, 0), 220);
    EXPECT_LT(s.uv_before(i, 0), 420);
  }
}

INSTANTIATE_TEST_SUITE_P(Shifts, SparseShift,
                         ::testing::Values(std::pair{3.0, 2.0}, std::pair{-6.5, 1.25}, std::pair{12.0, -8.0}));

TEST(SparseCorrespondences, PairsWithoutDepthAreDropped) {
  const Frame before = texturedFrame(2);
  Frame after = shifted(before, 2.0, 0.0);
  const SparseCorrespondences all =
      findSparseCorrespondences(before, after, centralSquare(100), {}, SparseCorrespondenceConfig{});
  after.depth(cv::Rect(0, 0, 320, 480)).setTo(0);  // no depth on the left half of the after frame
  const SparseCorrespondences some =
      findSparseCorrespondences(before, after, centralSquare(100), {}, SparseCorrespondenceConfig{});
  EXPECT_LT(some.size(), all.size());
  EXPECT_GT(some.size(), 0);
  for (int i = 0; i < some.size(); ++i) EXPECT_GE(some.uv_after(i, 0), 319.5);
  // Lifted points are 1 m away from the (identity-pose) camera along z.
  for (int i = 0; i < some.size(); ++i) EXPECT_NEAR(some.p_after_B(i, 2), 1.0, 1e-9);
}

TEST(SparseCorrespondences, AfterMaskRestrictsTrackEnds) {
  const Frame before = texturedFrame(3);
  const Frame after = shifted(before, 4.0, 0.0);
  std::vector<int> top_half;
  for (int v = 0; v < 240; ++v)
    for (int u = 0; u < 640; ++u) top_half.push_back(v * 640 + u);
  const SparseCorrespondences s =
      findSparseCorrespondences(before, after, centralSquare(100), top_half, SparseCorrespondenceConfig{});
  ASSERT_GT(s.size(), 0);
  for (int i = 0; i < s.size(); ++i) EXPECT_LT(s.uv_after(i, 1), 240.5);
}

TEST(SparseCorrespondences, UntexturedTargetGivesNoPairs) {
  Frame before;
  before.rgb = cv::Mat(480, 640, CV_8UC3, cv::Scalar(40, 160, 40));
  before.depth = cv::Mat(480, 640, CV_16UC1, cv::Scalar(1000));
  const SparseCorrespondences s =
      findSparseCorrespondences(before, before, centralSquare(50), {}, SparseCorrespondenceConfig{});
  EXPECT_EQ(s.size(), 0);
  EXPECT_EQ(s.num_corners, 0);
}

TEST(SparseCorrespondences, FramesOfDifferentSizesThrow) {
  const Frame before = texturedFrame(4);
  Frame after = before;
  cv::resize(before.rgb, after.rgb, cv::Size(320, 240));
  EXPECT_THROW(findSparseCorrespondences(before, after, centralSquare(10), {}, SparseCorrespondenceConfig{}),
               InputError);
}

}  // namespace
}  // namespace singulate::perception
