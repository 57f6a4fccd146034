#include "perception/perception_json.h"

#include <algorithm>
#include <cmath>

#include "perception/motion_refinement.h"

namespace singulate::perception {
namespace {

// Rounds to a decimal step (1e-4 ...): dividing by the integer 1/step keeps 0.045 printing as 0.045.
double round(double v, double step) {
  const double k = std::round(1.0 / step);
  const double r = std::round(v * k) / k;
  return r == 0.0 ? 0.0 : r;  // no "-0.0"
}

nlohmann::ordered_json vec(const Eigen::Vector3d& v, double step) {
  return nlohmann::ordered_json::array({round(v.x(), step), round(v.y(), step), round(v.z(), step)});
}

nlohmann::ordered_json ids(const std::vector<int>& v) { return nlohmann::ordered_json(v); }

}  // namespace

nlohmann::ordered_json motionToJson(const Eigen::Isometry3d& motion_B, const Eigen::Vector3d& p_B) {
  nlohmann::ordered_json j;
  j["xyz"] = vec(motion_B.translation(), 1e-4);
  // Roll-pitch-yaw (x, then y, then z, extrinsic) in degrees.
  const Eigen::Matrix3d R = motion_B.linear();
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double roll = std::atan2(R(2, 1), R(2, 2));
  const double deg = 180.0 / M_PI;
  j["rpy_deg"] = vec(Eigen::Vector3d(roll, pitch, yaw) * deg, 1e-3);
  j["translation_m"] = round((motion_B * p_B - p_B).norm(), 1e-4);
  j["rotation_deg"] = round(rotationAngleDeg(motion_B), 1e-3);
  j["tilt_deg"] = round(tiltDeg(motion_B), 1e-3);
  return j;
}

nlohmann::ordered_json toJson(const SegmentationResult& result) {
  nlohmann::ordered_json j;
  j["status"] = toString(result.status);
  j["reason"] = result.reason;
  j["cropped_points"] = result.cropped_points;
  j["plane_inliers"] = result.plane_inliers;
  j["foreground_points"] = result.foreground_points;
  if (result.status == SegmentationStatus::kOk) {
    j["table"] = {{"normal_B", vec(result.scene.table.normal_B, 1e-5)}, {"offset_m", round(result.scene.table.offset, 1e-5)}};
  }
  j["units"] = nlohmann::ordered_json::array();
  for (const SpatialUnit& u : result.scene.units) {
    nlohmann::ordered_json ju;
    ju["id"] = u.id;
    ju["centroid_B"] = vec(u.centroid_B, 1e-4);
    ju["footprint_area_m2"] = round(u.footprint_area_m2, 1e-6);
    ju["height_m"] = round(u.height_m, 1e-4);
    ju["point_count"] = u.size();
    ju["mean_rgb"] = vec(u.mean_rgb, 0.1);
    j["units"].push_back(ju);
  }
  return j;
}

nlohmann::ordered_json toJson(const PushEvaluation& e) {
  nlohmann::ordered_json j;
  j["outcome"] = toString(e.outcome);
  j["reason"] = e.reason;
  j["target_before_id"] = e.target_before_id;
  j["target_after_id"] = e.target_after_id;
  j["target_centroid_B"] = vec(e.target_centroid_B, 1e-4);
  j["moved_before_ids"] = ids(e.moved_before_ids);
  j["moved_after_ids"] = ids(e.moved_after_ids);
  j["topology_change"] = e.topology_change;
  j["topology_reason"] = e.topology_reason;
  j["registration"] = e.registration_used;
  j["num_corners"] = e.num_corners;
  j["num_sparse_pairs"] = e.num_sparse_pairs;
  j["target_levels"] = {{"levels", e.target_levels.levels},
                        {"step_m", round(e.target_levels.step_m, 1e-4)},
                        {"top_area_m2", round(e.target_levels.top_area_m2, 1e-6)}};
  j["candidates"] = nlohmann::ordered_json::array();
  for (const RigidCandidate& c : e.candidates) {
    nlohmann::ordered_json jc = motionToJson(c.motion_B, e.target_centroid_B);
    jc["source"] = toString(c.source);
    jc["num_inliers"] = c.num_inliers;
    jc["refined"] = c.refined;
    jc["dense_score"] = round(c.dense_score, 1e-4);
    jc["tight_score"] = round(c.tight_score, 1e-4);
    j["candidates"].push_back(jc);
  }
  j["best_candidate"] = e.best_candidate;
  if (e.best_candidate >= 0) {
    j["best_motion"] = motionToJson(e.best_motion_B, e.target_centroid_B);
    j["best_score"] = round(e.best_score, 1e-4);
    j["all_points_score"] = round(e.all_points_score, 1e-4);
    j["tight_score"] = round(e.tight_score, 1e-4);
    j["split_gain"] = round(e.split_gain, 1e-4);
    j["feature_value"] = round(e.feature_value, 1e-4);
    j["translation_m"] = round(e.translation_m, 1e-4);
    j["rotation_deg"] = round(e.rotation_deg, 1e-3);
    j["motion_class"] = toString(e.motion_class);
  } else {
    j["best_motion"] = nullptr;
  }
  if (e.likelihood_ratio) {
    j["likelihood_ratio"] = round(*e.likelihood_ratio, 1e-4);
    j["split_gain_ratio"] = round(e.split_gain_ratio, 1e-4);
    j["levels_ratio"] = round(e.levels_ratio, 1e-4);
  } else {
    j["likelihood_ratio"] = nullptr;
  }
  return j;
}

}  // namespace singulate::perception
