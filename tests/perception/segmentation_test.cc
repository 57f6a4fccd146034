// Tests for perception/segmentation: spatial units from synthetic table scenes.
#include "perception/segmentation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <iterator>

#include "common/config_fields.h"
#include "common/yaml_fields.h"
#include "frame/frame_io.h"
#include "tests/perception/synthetic_scene.h"

namespace singulate::perception {
namespace {

using testing::boxOnTable;
using testing::renderScene;
using testing::SyntheticBox;
using testing::SyntheticScene;

SegmentationResult segment(const Frame& frame, const SegmentationConfig& config = {}, std::uint64_t seed = 7) {
  RandomGenerator rng(seed);
  return segmentScene(frame, config, rng);
}

SyntheticScene threeSeparatedBoxes() {
  SyntheticScene s;
  s.boxes.push_back(boxOnTable(0.70, -0.15, 0.0, {0.08, 0.06, 0.05}, 1));
  s.boxes.push_back(boxOnTable(0.72, 0.00, 0.3, {0.06, 0.06, 0.08}, 2));
  s.boxes.push_back(boxOnTable(0.85, 0.15, -0.2, {0.10, 0.05, 0.04}, 3));
  return s;
}

TEST(SegmentationConfig, DefaultsValidate) {
  Problems p;
  SegmentationConfig{}.validate(&p, "f", "segmentation");
  EXPECT_TRUE(p.empty());
}

TEST(SegmentationConfig, InvalidValueNamesTheField) {
  SegmentationConfig c;
  c.cluster_tolerance = -1;
  Problems p;
  c.validate(&p, "perception.yaml", "segmentation");
  ASSERT_EQ(p.list().size(), 1u);
  EXPECT_EQ(p.list()[0].field, "segmentation.cluster_tolerance");
  EXPECT_NE(p.list()[0].message.find("-1"), std::string::npos);
  EXPECT_THROW(segment(renderScene(threeSeparatedBoxes()), c), InputError);
}

TEST(SegmentationConfig, LoadsYamlAndRejectsUnknownKeys) {
  const YAML::Node node = parseYaml("cluster_tolerance: 0.02\nclustering: euclidean\nbogus: 1\n", "mem");
  Problems p;
  SegmentationConfig c;
  YamlFields y(node, "mem", "segmentation", &p);
  readConfig(y, &c);
  y.finish();
  EXPECT_DOUBLE_EQ(c.cluster_tolerance, 0.02);
  EXPECT_EQ(c.clustering, ClusteringMethod::kEuclidean);
  ASSERT_EQ(p.list().size(), 1u);
  EXPECT_EQ(p.list()[0].field, "segmentation.bogus");
}

TEST(Segmentation, SeparatedBoxesGiveOneUnitEach) {
  const SyntheticScene scene = threeSeparatedBoxes();
  const SegmentationResult r = segment(renderScene(scene));
  ASSERT_EQ(r.status, SegmentationStatus::kOk) << r.reason;
  ASSERT_EQ(r.scene.units.size(), 3u);
  // The table plane is found at its true height (residual ~0.1 mm; tolerance 2 mm).
  EXPECT_NEAR(-r.scene.table.offset / r.scene.table.normal_B.z(), 0.75, 0.002);
  // The scene remembers how far the camera's view was cropped (the push planner's edge).
  const SegmentationConfig defaults;
  EXPECT_EQ(r.scene.workspace_min_B, defaults.workspace_min_B.head<2>());
  EXPECT_EQ(r.scene.workspace_max_B, defaults.workspace_max_B.head<2>());
  for (const SyntheticBox& box : scene.boxes) {
    // Match by nearest centroid in (x, y); the footprint is the box's base area within 10%.
    const SpatialUnit* best = nullptr;
    double best_d = 1e9;
    for (const SpatialUnit& u : r.scene.units) {
      const double d = (u.centroid_B.head<2>() - box.X_BO.translation().head<2>()).norm();
      if (d < best_d) {
        best_d = d;
        best = &u;
      }
    }
    ASSERT_NE(best, nullptr);
    EXPECT_LT(best_d, 0.03);
    const double truth = box.size.x() * box.size.y();
    EXPECT_NEAR(best->footprint_area_m2, truth, 0.10 * truth);
    EXPECT_NEAR(best->height_m, box.size.z(), 0.005);
    EXPECT_EQ(best->points_B.rows(), static_cast<Eigen::Index>(best->pixel_indices.size()));
    EXPECT_EQ(best->colors_rgb.rows(), best->points_B.rows());
  }
}

TEST(Segmentation, UnitsReachingASideOfTheWorkspaceAreMarkedCut) {
  // Crop at y = 0: box 1 (y = -0.15) is out of view, box 2 (y = 0, 6 cm) straddles the side
  // (half of it is seen), box 3 (y = 0.15) is wholly inside.
  SegmentationConfig config;
  config.workspace_min_B.y() = 0.0;
  const SegmentationResult r = segment(renderScene(threeSeparatedBoxes()), config);
  ASSERT_EQ(r.status, SegmentationStatus::kOk) << r.reason;
  ASSERT_EQ(r.scene.units.size(), 2u);
  for (const SpatialUnit& u : r.scene.units) {
    const bool straddles = u.centroid_B.y() < 0.08;
    EXPECT_EQ(u.cut_by_workspace, straddles) << "unit at y " << u.centroid_B.y();
  }
  // Without the crop nothing is cut.
  const SegmentationResult whole = segment(renderScene(threeSeparatedBoxes()));
  for (const SpatialUnit& u : whole.scene.units) EXPECT_FALSE(u.cut_by_workspace) << "unit " << u.id;
}

TEST(Segmentation, ASmallFlatItemFarAwayIsKeptAndASliverIsNot) {
  // A 2.5 x 2.5 x 1.1 cm item (the floss) at the far side of the table gives fewer points
  // than a fixed count would need; a 4 mm wide strip standing near it is a sliver.
  SyntheticScene s;
  s.boxes.push_back(boxOnTable(1.05, 0.10, 0.3, {0.025, 0.025, 0.011}, 1));
  s.boxes.push_back(boxOnTable(1.00, -0.10, 0.0, {0.004, 0.06, 0.03}, 2));
  const SegmentationResult r = segment(renderScene(s));
  ASSERT_EQ(r.status, SegmentationStatus::kOk) << r.reason;
  ASSERT_EQ(r.scene.units.size(), 1u);
  const SpatialUnit& floss = r.scene.units[0];
  EXPECT_NEAR(floss.centroid_B.x(), 1.05, 0.02);
  EXPECT_NEAR(floss.centroid_B.y(), 0.10, 0.02);
  EXPECT_LT(floss.size(), 150);  // the former fixed threshold would have dropped it
  // With the area rule off the strip is a unit; with a larger area the floss is dropped.
  SegmentationConfig no_width;
  no_width.min_cluster_width_m = 0.0;
  EXPECT_EQ(segment(renderScene(s), no_width).scene.units.size(), 2u);
  SegmentationConfig larger;
  larger.min_cluster_area_m2 = 20e-4;
  EXPECT_EQ(segment(renderScene(s), larger).scene.units.size(), 0u);
}

TEST(Segmentation, UnitsCarryPixelIndicesOfTheirPoints) {
  const Frame frame = renderScene(threeSeparatedBoxes());
  const SegmentationResult r = segment(frame);
  ASSERT_EQ(r.status, SegmentationStatus::kOk);
  for (const SpatialUnit& u : r.scene.units) {
    // Every pixel of a unit shows a box (label > 0) in the ground truth.
    int on_box = 0;
    for (int p : u.pixel_indices) on_box += frame.labels.at<std::uint16_t>(p / 640, p % 640) > 0;
    EXPECT_EQ(on_box, u.size());
    EXPECT_TRUE(std::is_sorted(u.pixel_indices.begin(), u.pixel_indices.end()));
  }
}

TEST(Segmentation, TouchingBoxesGiveOneUnit) {
  SyntheticScene s;
  s.boxes.push_back(boxOnTable(0.75, -0.04, 0.0, {0.08, 0.08, 0.05}, 1));
  s.boxes.push_back(boxOnTable(0.75, 0.04, 0.0, {0.08, 0.08, 0.05}, 2));
  const SegmentationResult r = segment(renderScene(s));
  ASSERT_EQ(r.status, SegmentationStatus::kOk);
  ASSERT_EQ(r.scene.units.size(), 1u);
  EXPECT_NEAR(r.scene.units[0].footprint_area_m2, 0.08 * 0.16, 0.10 * 0.08 * 0.16);
}

TEST(Segmentation, OrganizedAndEuclideanGiveTheSameUnits) {
  const Frame frame = renderScene(testing::pileScene(12, 0.02, 3));
  SegmentationConfig organized, euclidean;
  euclidean.clustering = ClusteringMethod::kEuclidean;
  const SegmentationResult a = segment(frame, organized), b = segment(frame, euclidean);
  ASSERT_EQ(a.scene.units.size(), 12u);
  ASSERT_EQ(b.scene.units.size(), a.scene.units.size());
  for (std::size_t i = 0; i < a.scene.units.size(); ++i) {
    // Same units up to grazing side-face pixels that are near in 3-D but not pixel
    // neighbours (observed: at most 16 of ~900 points, IoU >= 0.98).
    const auto& pa = a.scene.units[i].pixel_indices;
    const auto& pb = b.scene.units[i].pixel_indices;
    std::vector<int> common;
    std::set_intersection(pa.begin(), pa.end(), pb.begin(), pb.end(), std::back_inserter(common));
    const double iou = static_cast<double>(common.size()) / static_cast<double>(pa.size() + pb.size() - common.size());
    EXPECT_GE(iou, 0.95) << "unit " << i + 1;
  }
}

TEST(Segmentation, SameSeedGivesIdenticalUnits) {
  const Frame frame = renderScene(threeSeparatedBoxes());
  const SegmentationResult a = segment(frame, {}, 11), b = segment(frame, {}, 11);
  ASSERT_EQ(a.scene.units.size(), b.scene.units.size());
  EXPECT_EQ(a.scene.table.normal_B, b.scene.table.normal_B);
  EXPECT_EQ(a.scene.table.offset, b.scene.table.offset);
  for (std::size_t i = 0; i < a.scene.units.size(); ++i) {
    EXPECT_EQ(a.scene.units[i].points_B, b.scene.units[i].points_B);
    EXPECT_EQ(a.scene.units[i].footprint_area_m2, b.scene.units[i].footprint_area_m2);
  }
}

TEST(Segmentation, NoTablePlaneIsAStatusNotAnException) {
  // Only a tall box face-on and no table: no horizontal plane holds enough points.
  SyntheticScene s;
  s.has_table = false;
  s.boxes.push_back(boxOnTable(0.75, 0.0, 0.0, {0.02, 0.5, 0.5}, 1));
  SegmentationConfig c;
  c.plane_min_inlier_fraction = 0.5;
  const SegmentationResult r = segment(renderScene(s), c);
  EXPECT_EQ(r.status, SegmentationStatus::kNoTablePlane);
  EXPECT_NE(r.reason.find("no table plane"), std::string::npos);
  EXPECT_TRUE(r.scene.units.empty());
}

TEST(Segmentation, EmptyCloudThrows) {
  Frame f = renderScene(threeSeparatedBoxes());
  f.depth.setTo(0);
  try {
    segment(f);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("empty cloud"), std::string::npos) << e.what();
  }
}

TEST(Segmentation, MismatchedFrameThrows) {
  Frame f = renderScene(threeSeparatedBoxes());
  f.depth = cv::Mat::zeros(240, 320, CV_16UC1);
  try {
    segment(f);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("320x240"), std::string::npos) << e.what();
  }
  Frame g;
  EXPECT_THROW(segment(g), InputError);
}

TEST(Segmentation, MissingFrameFolderThrows) {
  const auto dir = std::filesystem::temp_directory_path() / "singulate_perception_missing_frame";
  std::filesystem::remove_all(dir);
  EXPECT_THROW(readFrame(dir), InputError);
  // A folder with camera.yaml and depth but no rgb.png.
  const Frame f = renderScene(threeSeparatedBoxes());
  writeFrame(f, dir);
  std::filesystem::remove(dir / "rgb.png");
  EXPECT_THROW(readFrame(dir), InputError);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace singulate::perception
