// Tests for perception/perception_json: stable, complete JSON views.
#include "perception/perception_json.h"

#include <gtest/gtest.h>

namespace singulate::perception {
namespace {

TEST(PerceptionJson, SegmentationListsUnits) {
  SegmentationResult r;
  SpatialUnit u;
  u.id = 1;
  u.centroid_B = {0.7000001, -0.1, 0.8};
  u.footprint_area_m2 = 0.0048;
  u.height_m = 0.05;
  u.points_B.resize(3, 3);
  r.scene.units.push_back(u);
  const nlohmann::ordered_json j = toJson(r);
  EXPECT_EQ(j["status"], "ok");
  ASSERT_EQ(j["units"].size(), 1u);
  EXPECT_EQ(j["units"][0]["id"], 1);
  EXPECT_EQ(j["units"][0]["point_count"], 3);
  EXPECT_DOUBLE_EQ(j["units"][0]["centroid_B"][0].get<double>(), 0.7);  // rounded to 0.1 mm
  EXPECT_DOUBLE_EQ(j["units"][0]["footprint_area_m2"].get<double>(), 0.0048);
}

TEST(PerceptionJson, PushEvaluationHasEveryField) {
  PushEvaluation e;
  e.outcome = PushOutcome::kEvaluated;
  RigidCandidate c;
  c.motion_B = Eigen::Translation3d(0.03, 0.04, 0) * Eigen::AngleAxisd(M_PI / 18, Eigen::Vector3d::UnitZ());
  c.dense_score = 0.93;
  c.num_inliers = 40;
  e.candidates = {c};
  e.best_candidate = 0;
  e.best_motion_B = c.motion_B;
  e.best_score = 0.93;
  e.translation_m = 0.05;
  e.rotation_deg = 10;
  e.motion_class = MotionClass::kLarge;
  e.likelihood_ratio = 7.5;
  const nlohmann::ordered_json j = toJson(e);
  for (const char* key : {"outcome", "moved_before_ids", "moved_after_ids", "topology_change", "num_sparse_pairs",
                          "candidates", "best_motion", "translation_m", "rotation_deg", "motion_class",
                          "likelihood_ratio"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["outcome"], "evaluated");
  EXPECT_DOUBLE_EQ(j["candidates"][0]["translation_m"].get<double>(), 0.05);
  EXPECT_NEAR(j["candidates"][0]["rotation_deg"].get<double>(), 10.0, 1e-9);
  EXPECT_NEAR(j["best_motion"]["rpy_deg"][2].get<double>(), 10.0, 1e-9);
  EXPECT_EQ(j["motion_class"], "large");
  EXPECT_DOUBLE_EQ(j["likelihood_ratio"].get<double>(), 7.5);
  PushEvaluation none;
  EXPECT_TRUE(toJson(none)["likelihood_ratio"].is_null());
  EXPECT_TRUE(toJson(none)["best_motion"].is_null());
}

}  // namespace
}  // namespace singulate::perception
