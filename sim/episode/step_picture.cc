#include "sim/episode/step_picture.h"

#include <fmt/format.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "perception/overlay.h"

namespace singulate::sim {
namespace {

const cv::Scalar kTargetColour(0, 230, 255);   // BGR yellow
const cv::Scalar kPushColour(40, 90, 255);     // orange-red
const cv::Scalar kFingerColour(255, 120, 30);  // blue
const cv::Scalar kTextColour(235, 235, 235);
const cv::Scalar kTruthColour(200, 140, 255);  // pink: ground truth, never seen by the robot
const cv::Scalar kDimColour(160, 160, 160);
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

cv::Point toPoint(const cv::Point2d& p) {
  return {static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y))};
}

// Writes `text` at (x, baseline y), cut with "..." so that it ends before max_x.
void putClipped(cv::Mat* image, std::string text, cv::Point at, double scale, const cv::Scalar& colour, int max_x) {
  int baseline = 0;
  while (text.size() > 4 && at.x + cv::getTextSize(text, kFont, scale, 1, &baseline).width > max_x) {
    text = text.substr(0, text.size() - 4) + "...";
  }
  cv::putText(*image, text, at, kFont, scale, colour, 1, cv::LINE_AA);
}

std::string pushSummary(const decision::ActionRecord& r) {
  std::string s = fmt::format("last: push on unit {} of observation {}", r.target_unit_id, r.observation_before);
  if (r.inward_push) s += " (back inward)";
  if (r.robot_report.status != ActionStatus::kDone) return s + " failed: " + r.robot_report.reason;
  if (!r.push_evaluation) return s + ": not evaluated";
  const perception::PushEvaluation& e = *r.push_evaluation;
  s += ": " + perception::toString(e.outcome);
  if (e.outcome == perception::PushOutcome::kEvaluated) {
    s += fmt::format(", moved {:.1f} cm {:.0f} deg, dense score {:.2f}", 100.0 * e.translation_m, e.rotation_deg,
                     e.best_score);
  } else if (e.topology_change && !e.topology_reason.empty()) {
    s += " (" + e.topology_reason + ")";
  }
  if (r.push_ratio) s += fmt::format(", ratio {:.2f}", *r.push_ratio);
  return s;
}

std::string graspSummary(const decision::ActionRecord& r) {
  std::string s = fmt::format("last: grasp on unit {} of observation {}", r.target_unit_id, r.observation_before);
  if (r.robot_report.status != ActionStatus::kDone) return s + " failed: " + r.robot_report.reason;
  if (!r.grasp_report) return s;
  if (r.counted)
    return s + fmt::format(": holding, placed and counted (gap {:.1f} cm)", 100 * r.grasp_report->fingertip_gap_m);
  if (r.grasp_report->holding) return s + ": holding, but lost on the way to the slot";
  return s + fmt::format(": closed on nothing (gap {:.1f} cm)", 100 * r.grasp_report->fingertip_gap_m);
}

// The strategy's test state of the last target: the accumulated ratio against the
// threshold (adaptive), the pushes against K (fixed).
std::string testState(const decision::ActionRecord& r, const decision::InteractionConfig& config) {
  std::string s = "target " + decision::toString(r.target_fate);
  if (r.target_fate != decision::TargetFate::kKept) return s + (r.fate_reason.empty() ? "" : ": " + r.fate_reason);
  if (config.strategy == "adaptive") {
    s += fmt::format(", accumulated ratio {:.2f} of threshold {:g}", r.target_after.ratio, config.ratio_threshold);
    s += r.target_after.ratio >= config.ratio_threshold ? ": confident" : ": keep testing";
  } else if (config.strategy == "fixed") {
    s += fmt::format(", {} of {} pushes before a grasp", r.target_after.pushes_since_last_grasp,
                     config.pushes_before_grasp);
  }
  return s;
}

std::string idList(const std::vector<int>& ids) {
  std::string s;
  for (std::size_t i = 0; i < ids.size(); ++i) s += (i ? ", " : "") + std::to_string(ids[i]);
  return s;
}

std::string truthSummary(const ActionTruth& t) {
  std::string s = fmt::format("ground truth: the target was {} item{} (id {})", t.target_item_ids.size(),
                              t.target_item_ids.size() == 1 ? "" : "s", idList(t.target_item_ids));
  if (t.outcome) return s + ", Table I: " + metrics::toString(*t.outcome);
  return s + fmt::format(", {} item{} moved", t.moved_item_ids.size(), t.moved_item_ids.size() == 1 ? "" : "s");
}

std::string nextSummary(const StepView& v) {
  if (!v.next) return "end: " + v.ending;
  const decision::ActionRecord& r = *v.next;
  std::string s = fmt::format("next: {} unit {} ({})", decision::toString(r.kind), r.target_unit_id, r.reason);
  if (r.push_plan) s += fmt::format(", {:.0f} cm", 100 * r.push_plan->length_m);
  return s;
}

// The next action's target and plan, on the camera image.
void drawPlan(cv::Mat* image, const StepView& v) {
  if (!v.next) return;
  const decision::ActionRecord& r = *v.next;
  if (const perception::SpatialUnit* unit = v.scene->find(r.target_unit_id)) {
    perception::outlineUnit(image, *unit, v.scene->width, kTargetColour, 2);
  }
  cv::Point2d a, b, c;
  if (r.push_plan) {
    const PushPlan& p = *r.push_plan;
    const Eigen::Vector3d contact_B = p.start_B + p.approach_m * p.direction_B;
    const Eigen::Vector3d end_B = contact_B + p.length_m * p.direction_B;
    if (projectToImage(*v.frame, p.start_B, &a) && projectToImage(*v.frame, contact_B, &b) &&
        projectToImage(*v.frame, end_B, &c)) {
      cv::line(*image, toPoint(a), toPoint(b), kPushColour, 1, cv::LINE_AA);
      cv::circle(*image, toPoint(a), 4, kPushColour, 1, cv::LINE_AA);
      cv::arrowedLine(*image, toPoint(b), toPoint(c), kPushColour, 2, cv::LINE_AA, 0, 0.25);
    }
  }
  if (r.grasp_plan) {
    const GraspPlan& g = *r.grasp_plan;
    const double opening_m = g.opening_m > 0 ? g.opening_m : g.unit_width_m;
    const Eigen::Vector3d half_B =
        0.5 * opening_m * Eigen::Vector3d(std::cos(g.closing_yaw_rad), std::sin(g.closing_yaw_rad), 0.0);
    if (projectToImage(*v.frame, g.grasp_B - half_B, &a) && projectToImage(*v.frame, g.grasp_B + half_B, &b)) {
      cv::line(*image, toPoint(a), toPoint(b), kFingerColour, 1, cv::LINE_AA);
      for (const cv::Point2d& f : {a, b}) {
        cv::rectangle(*image, toPoint(f) - cv::Point(3, 3), toPoint(f) + cv::Point(3, 3), kFingerColour, cv::FILLED);
      }
    }
  }
}

}  // namespace

cv::Mat drawStepImage(const StepView& v, const decision::InteractionConfig& config) {
  cv::Mat image = perception::drawUnits(*v.frame, *v.scene);
  drawPlan(&image, v);
  const cv::Rect crop = workspaceImageRect(*v.frame, config.perception.segmentation);
  const double scale = std::min(static_cast<double>(kStepImageWidthPx) / crop.width,
                                static_cast<double>(kStepImageHeightPx) / crop.height);
  const cv::Size size(std::min(kStepImageWidthPx, static_cast<int>(std::lround(crop.width * scale))),
                      std::min(kStepImageHeightPx, static_cast<int>(std::lround(crop.height * scale))));
  cv::Mat scaled;
  cv::resize(image(crop), scaled, size, 0, 0, scale >= 1 ? cv::INTER_LINEAR : cv::INTER_AREA);
  cv::Mat out(kStepImageHeightPx, kStepImageWidthPx, CV_8UC3, cv::Scalar(0, 0, 0));
  scaled.copyTo(out(cv::Rect((out.cols - size.width) / 2, (out.rows - size.height) / 2, size.width, size.height)));
  return out;
}

bool projectToImage(const Frame& frame, const Eigen::Vector3d& p_B, cv::Point2d* uv) {
  const Eigen::Vector3d p_C = frame.X_BC.inverse() * p_B;
  if (p_C.z() <= 1e-6) return false;
  const CameraIntrinsics& k = frame.intrinsics;
  const Eigen::Vector2d pixel = project(k, p_C);
  *uv = {pixel.x(), pixel.y()};
  return std::isfinite(uv->x) && std::isfinite(uv->y);
}

cv::Rect workspaceImageRect(const Frame& frame, const perception::SegmentationConfig& segmentation) {
  const Eigen::Vector3d& lo = segmentation.workspace_min_B;
  const Eigen::Vector3d hi(segmentation.workspace_max_B.x(), segmentation.workspace_max_B.y(),
                           std::min(segmentation.workspace_max_B.z(), lo.z() + 0.3));
  const cv::Rect image(0, 0, frame.rgb.cols, frame.rgb.rows);
  double u0 = frame.rgb.cols, v0 = frame.rgb.rows, u1 = 0, v1 = 0;
  int seen = 0;
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d p_B((corner & 1) ? hi.x() : lo.x(), (corner & 2) ? hi.y() : lo.y(),
                              (corner & 4) ? hi.z() : lo.z());
    cv::Point2d uv;
    if (!projectToImage(frame, p_B, &uv)) continue;
    ++seen;
    u0 = std::min(u0, uv.x), v0 = std::min(v0, uv.y), u1 = std::max(u1, uv.x), v1 = std::max(v1, uv.y);
  }
  if (seen < 8) return image;  // a corner behind the camera: the whole image
  const double margin = 0.03 * std::max(u1 - u0, v1 - v0);
  const cv::Rect box(cv::Point(static_cast<int>(std::floor(u0 - margin)), static_cast<int>(std::floor(v0 - margin))),
                     cv::Point(static_cast<int>(std::ceil(u1 + margin)), static_cast<int>(std::ceil(v1 + margin))));
  const cv::Rect inside = box & image;
  return inside.width >= 16 && inside.height >= 16 ? inside : image;
}

cv::Mat drawStep(const StepView& v, const decision::InteractionConfig& config, const cv::Mat& image) {
  cv::Mat out(image.rows + kStepCaptionHeightPx, image.cols, CV_8UC3, cv::Scalar(32, 32, 32));
  image.copyTo(out(cv::Rect(0, 0, image.cols, image.rows)));
  const int max_x = out.cols - 6;
  int y = image.rows + 26;
  auto line = [&](const std::string& text, const cv::Scalar& colour) {
    putClipped(&out, text, {10, y}, 0.58, colour, max_x);
    y += 27;
  };
  const double clock_s = v.last ? v.last->robot_clock_s : 0.0;
  line(fmt::format("observation {} | {} | robot clock {:.1f} s | counted {}", v.observation, config.strategy, clock_s,
                   v.counted_so_far),
       kDimColour);
  if (v.last) {
    line(v.last->kind == decision::ActionKind::kPush ? pushSummary(*v.last) : graspSummary(*v.last), kTextColour);
    line(testState(*v.last, config), kTextColour);
    if (v.last_truth) line(truthSummary(*v.last_truth), kTruthColour);
  } else {
    line("the initial observation", kTextColour);
  }
  y = image.rows + 26 + 4 * 27;  // the next action always on the last line
  line(nextSummary(v), kTargetColour);
  return out;
}

cv::Mat drawStepThumbnail(const StepView& v, const decision::InteractionConfig& config, const cv::Mat& image,
                          double scale) {
  cv::Mat small;
  cv::resize(image, small, cv::Size(), scale, scale, cv::INTER_AREA);
  cv::Mat out(small.rows + 40, small.cols, CV_8UC3, cv::Scalar(32, 32, 32));
  small.copyTo(out(cv::Rect(0, 0, small.cols, small.rows)));
  std::string first = fmt::format("#{}", v.observation);
  if (v.last && v.last->kind == decision::ActionKind::kPush) {
    first += fmt::format(" pushed u{}", v.last->target_unit_id);
    if (v.last->push_ratio) first += fmt::format(" r {:.2f}", *v.last->push_ratio);
    if (config.strategy == "adaptive" && v.last->target_fate == decision::TargetFate::kKept) {
      first += fmt::format(" acc {:.1f}", v.last->target_after.ratio);
    }
  } else if (v.last) {
    first += fmt::format(" grasped u{}: {}", v.last->target_unit_id, v.last->counted ? "counted" : "not counted");
  }
  std::string second =
      v.next ? fmt::format("next {} u{}", decision::toString(v.next->kind), v.next->target_unit_id) : "end";
  if (v.last_truth && v.last_truth->outcome) second += " | truth: " + metrics::toString(*v.last_truth->outcome);
  putClipped(&out, first, {4, small.rows + 16}, 0.4, kTextColour, out.cols - 2);
  putClipped(&out, second, {4, small.rows + 34}, 0.4,
             v.last_truth && v.last_truth->outcome ? kTruthColour : kTargetColour, out.cols - 2);
  return out;
}

}  // namespace singulate::sim
