#include "perception/overlay.h"

#include <opencv2/imgproc.hpp>
#include <string>

namespace singulate::perception {
namespace {

// Distinct, deterministic colours (BGR) by unit id.
cv::Vec3b unitColor(int id) {
  static const cv::Vec3b palette[] = {{230, 25, 75},  {60, 180, 75},  {25, 225, 255}, {200, 130, 0},
                                      {48, 130, 245}, {180, 30, 145}, {240, 240, 70}, {230, 50, 240},
                                      {60, 245, 210}, {190, 190, 250}, {128, 128, 0},  {255, 190, 230}};
  return palette[static_cast<std::size_t>(id - 1) % (sizeof(palette) / sizeof(palette[0]))];
}

void tintUnit(cv::Mat* image, const SpatialUnit& unit, int width, const cv::Vec3b& color) {
  for (int p : unit.pixel_indices) {
    cv::Vec3b& px = image->at<cv::Vec3b>(p / width, p % width);
    for (int c = 0; c < 3; ++c) px[c] = static_cast<std::uint8_t>((px[c] + color[c]) / 2);
  }
  outlineUnit(image, unit, width, cv::Scalar(color[0], color[1], color[2]), 1);
}

void label(cv::Mat* image, const SpatialUnit& unit, int width, const std::string& text) {
  if (unit.pixel_indices.empty()) return;
  double su = 0, sv = 0;
  for (int p : unit.pixel_indices) {
    su += p % width;
    sv += p / width;
  }
  const cv::Point at(static_cast<int>(su / unit.size()) - 6, static_cast<int>(sv / unit.size()) + 5);
  cv::putText(*image, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 3);
  cv::putText(*image, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(255, 255, 255), 1);
}

}  // namespace

void outlineUnit(cv::Mat* image, const SpatialUnit& unit, int width, const cv::Scalar& color, int thickness) {
  cv::Mat mask = cv::Mat::zeros(image->rows, image->cols, CV_8UC1);
  for (int p : unit.pixel_indices) mask.at<std::uint8_t>(p / width, p % width) = 255;
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  cv::drawContours(*image, contours, -1, color, thickness);
}

cv::Mat drawUnits(const Frame& frame, const SceneState& scene) {
  cv::Mat out = frame.rgb.clone();
  for (const SpatialUnit& u : scene.units) tintUnit(&out, u, scene.width, unitColor(u.id));
  for (const SpatialUnit& u : scene.units) label(&out, u, scene.width, std::to_string(u.id));
  return out;
}

cv::Mat drawCorrespondences(const Frame& before, const Frame& after, const SceneState& before_scene,
                            const SceneState& after_scene, const PushEvaluation& e, double inlier_threshold_m) {
  cv::Mat left = before.rgb.clone(), right = after.rgb.clone();
  if (const SpatialUnit* u = before_scene.find(e.target_before_id)) tintUnit(&left, *u, before_scene.width, unitColor(1));
  if (const SpatialUnit* u = after_scene.find(e.target_after_id)) tintUnit(&right, *u, after_scene.width, unitColor(1));
  cv::Mat out;
  cv::hconcat(left, right, out);
  const int offset = before.rgb.cols;
  for (int i = 0; i < e.sparse.size(); ++i) {
    const Eigen::Vector3d moved = e.best_motion_B * Eigen::Vector3d(e.sparse.p_before_B.row(i).transpose());
    const bool inlier = e.best_candidate >= 0 &&
                        (moved - e.sparse.p_after_B.row(i).transpose()).norm() < inlier_threshold_m;
    const cv::Scalar color = inlier ? cv::Scalar(0, 220, 0) : cv::Scalar(0, 0, 230);
    const cv::Point a(static_cast<int>(std::lround(e.sparse.uv_before(i, 0))),
                      static_cast<int>(std::lround(e.sparse.uv_before(i, 1))));
    const cv::Point b(static_cast<int>(std::lround(e.sparse.uv_after(i, 0))) + offset,
                      static_cast<int>(std::lround(e.sparse.uv_after(i, 1))));
    cv::circle(out, a, 2, color, -1);
    cv::circle(out, b, 2, color, -1);
    cv::line(out, a, b, color, 1, cv::LINE_AA);
  }
  return out;
}

}  // namespace singulate::perception
