#include "decision/action_history.h"

#include <cmath>

#include "perception/perception_json.h"

namespace singulate::decision {
namespace {

double round(double x, double step) { return std::round(x / step) * step; }

nlohmann::ordered_json mm(const Eigen::Vector3d& p) {
  return nlohmann::ordered_json::array({round(p.x(), 1e-4), round(p.y(), 1e-4), round(p.z(), 1e-4)});
}

nlohmann::ordered_json toJson(const ActionReport& r) {
  return {{"status", r.status == ActionStatus::kDone ? "done" : "failed"},
          {"reason", r.reason},
          {"duration_s", round(r.duration_s, 1e-6)}};
}

nlohmann::ordered_json toJson(const PushPlan& p) {
  nlohmann::ordered_json j = {
      {"target_unit", p.target_unit},
      {"start_B", mm(p.start_B)},
      {"direction_B", nlohmann::ordered_json::array({round(p.direction_B.x(), 1e-6), round(p.direction_B.y(), 1e-6),
                                                     round(p.direction_B.z(), 1e-6)})},
      {"length_m", round(p.length_m, 1e-4)},
      {"forward_clearance_m", round(p.forward_clearance_m, 1e-4)},
      {"backward_clearance_m", round(p.backward_clearance_m, 1e-4)}};
  if (p.upper_part) {
    j["upper_part"] = true;
    j["approach_m"] = round(p.approach_m, 1e-4);
  }
  return j;
}

nlohmann::ordered_json toJson(const GraspPlan& g) {
  nlohmann::ordered_json j = {{"target_unit", g.target_unit},
          {"grasp_B", mm(g.grasp_B)},
          {"closing_yaw_rad", round(g.closing_yaw_rad, 1e-6)},
          {"pregrasp_height_m", round(g.pregrasp_height_m, 1e-4)},
          {"unit_width_m", round(g.unit_width_m, 1e-4)},
          {"wider_than_gripper", g.wider_than_gripper},
          {"opening_m", round(g.opening_m, 1e-4)}};
  if (!g.why_not_clear.empty()) j["why_not_clear"] = g.why_not_clear;
  if (g.unit_centroid_B) j["unit_centroid_B"] = mm(*g.unit_centroid_B);
  return j;
}

}  // namespace

std::string toString(ActionKind kind) { return kind == ActionKind::kPush ? "push" : "grasp"; }

std::string toString(TargetFate fate) {
  switch (fate) {
    case TargetFate::kKept:
      return "kept";
    case TargetFate::kRemoved:
      return "removed";
    case TargetFate::kTopologyChange:
      return "topology_change";
    case TargetFate::kVanished:
      return "vanished";
  }
  return "unknown";
}

nlohmann::ordered_json toJson(const TargetState& t) {
  nlohmann::ordered_json j;
  j["unit_id"] = t.unit_id;
  j["pushes_on_target"] = t.pushes_on_target;
  j["pushes_since_last_grasp"] = t.pushes_since_last_grasp;
  j["grasps_on_target"] = t.grasps_on_target;
  j["evaluated_pushes"] = t.evaluated_pushes;
  j["freeing_pushes"] = t.freeing_pushes;
  j["log_ratio"] = round(t.log_ratio, 1e-6);
  j["ratio"] = round(t.ratio, 1e-6);
  j["last_action"] = t.last_action ? toString(*t.last_action) : "";
  return j;
}

nlohmann::ordered_json toJson(const ActionRecord& r) {
  nlohmann::ordered_json j;
  j["step"] = r.step;
  j["kind"] = toString(r.kind);
  j["selection"] = r.selection;
  j["reason"] = r.reason;
  j["target"] = {{"unit_id", r.target_unit_id},
                 {"points", r.target_points},
                 {"footprint_area_m2", round(r.target_footprint_area_m2, 1e-7)},
                 {"centroid_B", mm(r.target_centroid_B)}};
  j["observation_before"] = r.observation_before;
  j["observation_after"] = r.observation_after;
  if (r.kind == ActionKind::kPush) {
    j["freeing_push"] = r.freeing_push;
    j["inward_push"] = r.inward_push;
  }
  if (r.push_plan) j["push_plan"] = toJson(*r.push_plan);
  if (r.push_evaluation) j["push_evaluation"] = perception::toJson(*r.push_evaluation);
  if (r.push_ratio) j["push_ratio"] = round(*r.push_ratio, 1e-6);
  if (r.grasp_plan) j["grasp_plan"] = toJson(*r.grasp_plan);
  if (r.grasp_report) {
    nlohmann::ordered_json g = toJson(static_cast<const ActionReport&>(*r.grasp_report));
    g["fingertip_gap_m"] = round(r.grasp_report->fingertip_gap_m, 1e-5);
    g["holding"] = r.grasp_report->holding;
    j["grasp_report"] = g;
  }
  if (r.place_report) {
    nlohmann::ordered_json p = toJson(static_cast<const ActionReport&>(*r.place_report));
    p["delivered"] = r.place_report->delivered;
    j["place_report"] = p;
  }
  if (r.kind == ActionKind::kGrasp) j["counted"] = r.counted;
  j["robot_report"] = toJson(r.robot_report);
  j["target_fate"] = toString(r.target_fate);
  j["fate_reason"] = r.fate_reason;
  j["moved_nothing"] = r.moved_nothing;
  j["target_after_id"] = r.target_after_id;
  j["target_after"] = toJson(r.target_after);
  j["robot_clock_s"] = round(r.robot_clock_s, 1e-6);
  return j;
}

}  // namespace singulate::decision
