#pragma once
// JSON views of perception results, for the CLI and the episode log. Numbers are
// rounded (positions to 0.1 mm, scores to 1e-4) so the text is stable and readable.

#include <nlohmann/json.hpp>

#include "perception/push_evaluation.h"
#include "perception/segmentation.h"

namespace singulate::perception {

/// {status, reason, table, units: [{id, centroid_B, footprint_area_m2, height_m, point_count, mean_rgb}]}
nlohmann::ordered_json toJson(const SegmentationResult& result);
/// Every field of PushEvaluation except the raw pairs (their count is kept).
nlohmann::ordered_json toJson(const PushEvaluation& evaluation);
/// {xyz: [x, y, z] m, rpy_deg: [roll, pitch, yaw], translation_m, rotation_deg} of a motion
/// (base frame); translation_m is the displacement of the point p_B under the motion.
nlohmann::ordered_json motionToJson(const Eigen::Isometry3d& motion_B, const Eigen::Vector3d& p_B);

}  // namespace singulate::perception
