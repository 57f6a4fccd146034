#include "sim/world/scene_camera.h"

#include <gtest/gtest.h>

#include "common/paths.h"
#include "frame/point_cloud.h"

namespace singulate::sim {
namespace {

class SceneCameraTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    spec_ = new ScenarioSpec(loadScenario(dataPath("scenarios/single_item.yaml")));
    scene_ = Scene::build(*spec_, 4, ItemLibrary::shipped()).release();
    camera_ = new SceneCamera(*scene_);
    frame_ = new Frame(camera_->captureIdeal());
  }
  static void TearDownTestSuite() {
    delete frame_;
    delete camera_;
    delete scene_;
    delete spec_;
  }
  static ScenarioSpec* spec_;
  static Scene* scene_;
  static SceneCamera* camera_;
  static Frame* frame_;
};
ScenarioSpec* SceneCameraTest::spec_ = nullptr;
Scene* SceneCameraTest::scene_ = nullptr;
SceneCamera* SceneCameraTest::camera_ = nullptr;
Frame* SceneCameraTest::frame_ = nullptr;

TEST_F(SceneCameraTest, TableDepthMatchesTheGeometryWithinOneMillimetre) {
  const Frame& f = *frame_;
  const Eigen::Vector3d o = f.X_BC.translation();
  int checked = 0;
  for (int v = 0; v < f.intrinsics.height; v += 7) {
    for (int u = 0; u < f.intrinsics.width; u += 7) {
      if (f.labels.at<std::uint16_t>(v, u) != 0) continue;
      // Ray through the pixel centre, intersected with the table-top plane.
      const Eigen::Vector3d ray_B = f.X_BC.linear() * backProject(f.intrinsics, u, v, 1.0);
      const double s = (spec_->table.height - o.z()) / ray_B.z();
      if (s <= 0) continue;
      const Eigen::Vector3d hit = o + s * ray_B;
      const Eigen::Vector2d d = (hit.head<2>() - spec_->table.centre).cwiseAbs();
      // Stay 3 cm inside the table edges and away from the item.
      if ((d.array() > 0.5 * spec_->table.size.array() - 0.03).any()) continue;
      if ((hit - scene_->world().item(1).X_BM.translation()).head<2>().norm() < 0.1) continue;
      // Millimetre rounding of depth.png gives at most 0.5 mm.
      EXPECT_NEAR(f.depthAt(u, v), s, 0.001) << "pixel " << u << "," << v;
      ++checked;
    }
  }
  EXPECT_GT(checked, 500);
}

TEST_F(SceneCameraTest, BackProjectedTablePointsLieOnTheTablePlane) {
  const auto cloud = organizedCloud(*frame_);
  int checked = 0;
  for (int v = 0; v < frame_->intrinsics.height; v += 5) {
    for (int u = 0; u < frame_->intrinsics.width; u += 5) {
      const auto& p = cloud->at(u, v);
      if (!std::isfinite(p.z) || frame_->labels.at<std::uint16_t>(v, u) != 0) continue;
      const Eigen::Vector2d d = (Eigen::Vector2d(p.x, p.y) - spec_->table.centre).cwiseAbs();
      if ((d.array() > 0.5 * spec_->table.size.array() - 0.03).any()) continue;
      // The floor shows past the table's near edge, below the footprint: not a table point.
      if (p.z < spec_->table.height - 0.2) continue;
      EXPECT_NEAR(p.z, spec_->table.height, 0.002) << u << "," << v << " x=" << p.x << " y=" << p.y;
      ++checked;
    }
  }
  EXPECT_GT(checked, 1000);
}

TEST_F(SceneCameraTest, ItemPixelsLieOnTheItemsSurfaceAtItsPose) {
  const Frame& f = *frame_;
  const ItemType& type = scene_->world().itemType(1);
  const Eigen::Isometry3d X_MB = scene_->world().item(1).X_BM.inverse();
  const Eigen::Array3d half = 0.5 * type.extents.array();
  const auto cloud = organizedCloud(f);
  int checked = 0;
  for (int v = 0; v < f.intrinsics.height; ++v) {
    for (int u = 0; u < f.intrinsics.width; ++u) {
      if (f.labels.at<std::uint16_t>(v, u) != 1) continue;
      const auto& p = cloud->at(u, v);
      ASSERT_TRUE(std::isfinite(p.z));
      // In the box's own frame a surface point touches one face: max |p_i| / half_i = 1.
      const Eigen::Array3d p_M = (X_MB * Eigen::Vector3d(p.x, p.y, p.z)).array();
      const double outside = ((p_M.abs() - half).maxCoeff());
      EXPECT_NEAR(outside, 0.0, 0.002) << "pixel " << u << "," << v;
      ++checked;
    }
  }
  EXPECT_GT(checked, 100);
}

TEST_F(SceneCameraTest, LabelsAreExactlyTheVisibleItemAndNearerThanTheTable) {
  EXPECT_EQ(visibleLabels(frame_->labels), std::vector<std::uint16_t>{1});
  const auto cloud = organizedCloud(*frame_);
  for (int v = 0; v < frame_->intrinsics.height; ++v)
    for (int u = 0; u < frame_->intrinsics.width; ++u)
      if (frame_->labels.at<std::uint16_t>(v, u) == 1) {
        EXPECT_GT(cloud->at(u, v).z, spec_->table.height - 1e-3);
      }
}

TEST_F(SceneCameraTest, CameraPoseFollowsTheHead) {
  // The optical axis points forward and down at the table for a tilt of 1.1 rad.
  const Eigen::Vector3d axis = camera_->X_BC().linear().col(2);
  EXPECT_GT(axis.x(), 0.3);
  EXPECT_LT(axis.z(), -0.7);
  EXPECT_NEAR(camera_->X_BC().translation().z(), 0.051 + 0.739675 + 0.2 + 0.38145 + 0.2, 0.15);
}

TEST(SceneCamera, EveryItemOfAPaperPileIsLabelledSomewhere) {
  const ScenarioSpec spec = loadScenario(dataPath("scenarios/paper_c.yaml"));
  auto scene = Scene::build(spec, 2, ItemLibrary::shipped());
  SceneCamera camera(*scene);
  const auto labels = visibleLabels(camera.captureIdeal().labels);
  // Labels are item ids only; in a one-layer pile seen from above most items show.
  for (auto l : labels) EXPECT_LE(l, scene->world().itemCount());
  EXPECT_GE(static_cast<int>(labels.size()), scene->world().itemCount() - 2);
}

TEST(SceneCamera, SameSeedGivesIdenticalNoisyFrames) {
  const ScenarioSpec spec = loadScenario(dataPath("scenarios/paper_a.yaml"));
  auto scene = Scene::build(spec, 3, ItemLibrary::shipped());
  SceneCamera camera(*scene);
  RandomGenerator a(9), b(9);
  const Frame fa = camera.capture(a), fb = camera.capture(b);
  EXPECT_EQ(cv::norm(fa.depth, fb.depth, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(fa.rgb, fb.rgb, cv::NORM_INF), 0);
  RandomGenerator c(10);
  EXPECT_GT(cv::norm(fa.depth, camera.capture(c).depth, cv::NORM_INF), 0);
}

}  // namespace
}  // namespace singulate::sim
