// Tests for perception/overlay: debug pictures.
#include "perception/overlay.h"

#include <gtest/gtest.h>

#include "tests/perception/synthetic_scene.h"

namespace singulate::perception {
namespace {

TEST(Overlay, UnitsAreTintedAndTheRestUntouched) {
  testing::SyntheticScene s;
  s.boxes.push_back(testing::boxOnTable(0.75, 0.0, 0.0, {0.08, 0.06, 0.05}, 1));
  const Frame f = testing::renderScene(s);
  const SceneState scene = testing::segmentOrDie(f);
  const cv::Mat out = drawUnits(f, scene);
  ASSERT_EQ(out.size(), f.rgb.size());
  ASSERT_EQ(out.type(), CV_8UC3);
  // A corner pixel (table or empty) is unchanged; most unit pixels changed.
  EXPECT_EQ(out.at<cv::Vec3b>(0, 0), f.rgb.at<cv::Vec3b>(0, 0));
  int changed = 0;
  for (int p : scene.units[0].pixel_indices) changed += out.at<cv::Vec3b>(p / 640, p % 640) != f.rgb.at<cv::Vec3b>(p / 640, p % 640);
  EXPECT_GT(changed, scene.units[0].size() / 2);
}

TEST(Overlay, CorrespondencePictureIsSideBySide) {
  const Frame f = testing::renderScene(testing::SyntheticScene{});
  const cv::Mat out = drawCorrespondences(f, f, SceneState{}, SceneState{}, PushEvaluation{}, 0.01);
  EXPECT_EQ(out.cols, 2 * f.rgb.cols);
  EXPECT_EQ(out.rows, f.rgb.rows);
}

}  // namespace
}  // namespace singulate::perception
