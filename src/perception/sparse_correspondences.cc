#include "perception/sparse_correspondences.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "common/yaml_fields.h"

namespace singulate::perception {
namespace {

cv::Mat maskOf(const std::vector<int>& pixels, int width, int height) {
  cv::Mat mask = cv::Mat::zeros(height, width, CV_8UC1);
  for (int p : pixels) mask.at<std::uint8_t>(p / width, p % width) = 255;
  return mask;
}

// Lifts a sub-pixel location to 3-D with the depth of its nearest pixel; false without depth.
bool lift(const Frame& frame, const cv::Point2f& uv, Eigen::Vector3d* p_B) {
  const int u = static_cast<int>(std::lround(uv.x)), v = static_cast<int>(std::lround(uv.y));
  const CameraIntrinsics& k = frame.intrinsics;
  if (u < 0 || v < 0 || u >= k.width || v >= k.height) return false;
  const double z = frame.depthAt(u, v);
  if (z <= 0 || z < k.min_range || z > k.max_range) return false;
  *p_B = frame.X_BC * backProject(k, uv.x, uv.y, z);
  return true;
}

// Mean pixel position of a pixel set (v * width + u indices), not empty.
cv::Point2f pixelCentroid(const std::vector<int>& pixels, int width) {
  double su = 0, sv = 0;
  for (int p : pixels) {
    su += p % width;
    sv += p / width;
  }
  const auto n = static_cast<double>(pixels.size());
  return {static_cast<float>(su / n), static_cast<float>(sv / n)};
}

}  // namespace

void SparseCorrespondenceConfig::validate(Problems* p, const std::string& file, const std::string& path) const {
  ProblemScope s(p, file, path);
  s.checkRange(max_corners, 1, 2000, "max_corners");
  s.check(quality_level > 0 && quality_level < 1, "quality_level",
          fmt::format("must be in (0, 1), got {}", quality_level));
  s.checkRange(min_corner_distance_px, 0, 100, "min_corner_distance_px", "px");
  s.checkRange(harris_block_size, 2, 31, "harris_block_size");
  s.check(harris_k > 0 && harris_k < 0.25, "harris_k", fmt::format("must be in (0, 0.25), got {}", harris_k));
  s.checkRange(mask_erosion_px, 0, 20, "mask_erosion_px", "px");
  s.check(lk_window_px >= 3 && lk_window_px <= 51 && lk_window_px % 2 == 1, "lk_window_px",
          fmt::format("must be odd and at least 3, got {}", lk_window_px));
  s.check(lk_pyramid_levels >= 0 && lk_pyramid_levels <= 8, "lk_pyramid_levels",
          fmt::format("must be in [0, 8], got {}", lk_pyramid_levels));
  s.checkRange(lk_max_iterations, 1, 100, "lk_max_iterations");
  s.checkRange(lk_epsilon, 0.0001, 1, "lk_epsilon");
  s.checkRange(forward_backward_max_px, 0, 20, "forward_backward_max_px", "px");
}

SparseCorrespondences findSparseCorrespondences(const Frame& before, const Frame& after,
                                                const std::vector<int>& before_pixels,
                                                const std::vector<int>& after_pixels,
                                                const SparseCorrespondenceConfig& config) {
  Problems problems;
  config.validate(&problems, "<config>", "sparse");
  problems.throwIfAny();
  const int width = before.intrinsics.width, height = before.intrinsics.height;
  if (after.rgb.cols != before.rgb.cols || after.rgb.rows != before.rgb.rows) {
    throw InputError("<after frame>", "rgb",
                     fmt::format("is {}x{} but the before frame is {}x{}", after.rgb.cols, after.rgb.rows,
                                 before.rgb.cols, before.rgb.rows));
  }
  SparseCorrespondences out;
  if (before_pixels.empty()) return out;

  // Work on a region around both units only: corners, pyramids and flow cost per pixel.
  int u_min = width, u_max = -1, v_min = height, v_max = -1;
  for (const std::vector<int>* pixels : {&before_pixels, &after_pixels}) {
    for (int p : *pixels) {
      u_min = std::min(u_min, p % width);
      u_max = std::max(u_max, p % width);
      v_min = std::min(v_min, p / width);
      v_max = std::max(v_max, p / width);
    }
  }
  // Unless there is an after unit, the target may have gone anywhere: keep the whole image.
  const int margin = after_pixels.empty() ? std::max(width, height) : 2 * config.lk_window_px;
  const cv::Rect roi = cv::Rect(u_min - margin, v_min - margin, u_max - u_min + 1 + 2 * margin,
                                v_max - v_min + 1 + 2 * margin) &
                       cv::Rect(0, 0, width, height);
  const cv::Point2f origin(static_cast<float>(roi.x), static_cast<float>(roi.y));

  // Harris corners inside the (eroded) target mask.
  cv::Mat gray_before, gray_after;
  cv::cvtColor(before.rgb(roi), gray_before, cv::COLOR_BGR2GRAY);
  cv::cvtColor(after.rgb(roi), gray_after, cv::COLOR_BGR2GRAY);
  cv::Mat mask = maskOf(before_pixels, width, height)(roi).clone();
  if (config.mask_erosion_px > 0) {
    cv::erode(mask, mask, cv::Mat(), cv::Point(-1, -1), config.mask_erosion_px);
  }
  std::vector<cv::Point2f> corners;
  cv::goodFeaturesToTrack(gray_before, corners, config.max_corners, config.quality_level,
                          config.min_corner_distance_px, mask, config.harris_block_size, /*useHarrisDetector=*/true,
                          config.harris_k);
  out.num_corners = static_cast<int>(corners.size());
  if (corners.empty()) return out;

  // Pyramidal LK into the after image, and back again to reject unreliable tracks.
  const cv::Size window(config.lk_window_px, config.lk_window_px);
  const cv::TermCriteria criteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, config.lk_max_iterations,
                                  config.lk_epsilon);
  std::vector<cv::Point2f> tracked, back;
  std::vector<std::uint8_t> status, status_back;
  std::vector<float> error;
  int flags = 0;
  if (config.flow_from_centroid_shift && !after_pixels.empty()) {
    const cv::Point2f shift = pixelCentroid(after_pixels, width) - pixelCentroid(before_pixels, width);
    tracked = corners;
    for (auto& t : tracked) t += shift;
    flags = cv::OPTFLOW_USE_INITIAL_FLOW;
  }
  cv::calcOpticalFlowPyrLK(gray_before, gray_after, corners, tracked, status, error, window, config.lk_pyramid_levels,
                           criteria, flags);
  if (config.forward_backward_max_px > 0) {
    // Back from where each track ended, started at its own corner: a track that does not
    // lead back there (lost, occluded) is dropped. A track aliased by a whole period leads
    // back too; keeping tracks off the wrong period is the forward start's job.
    back = corners;
    cv::calcOpticalFlowPyrLK(gray_after, gray_before, tracked, back, status_back, error, window,
                             config.lk_pyramid_levels, criteria, flags);
  }
  // Back to full-image pixel coordinates.
  for (auto& c : corners) c += origin;
  for (auto& t : tracked) t += origin;
  for (auto& b : back) b += origin;
  const cv::Mat after_mask = after_pixels.empty() ? cv::Mat() : maskOf(after_pixels, width, height);

  // Keep tracks that stayed in the image, end on the after unit and have depth at both ends.
  std::vector<Eigen::Vector3d> pb, pa;
  std::vector<Eigen::Vector2d> ub, ua;
  for (std::size_t i = 0; i < corners.size(); ++i) {
    if (!status[i]) continue;
    if (config.forward_backward_max_px > 0) {
      const cv::Point2f d = back[i] - corners[i];
      if (!status_back[i] || std::hypot(d.x, d.y) > config.forward_backward_max_px) continue;
    }
    ++out.num_tracked;
    const int u = static_cast<int>(std::lround(tracked[i].x)), v = static_cast<int>(std::lround(tracked[i].y));
    if (u < 0 || v < 0 || u >= width || v >= height) continue;
    if (!after_mask.empty() && !after_mask.at<std::uint8_t>(v, u)) continue;
    Eigen::Vector3d p_before, p_after;
    if (!lift(before, corners[i], &p_before) || !lift(after, tracked[i], &p_after)) continue;
    pb.push_back(p_before);
    pa.push_back(p_after);
    ub.emplace_back(corners[i].x, corners[i].y);
    ua.emplace_back(tracked[i].x, tracked[i].y);
  }
  const auto n = static_cast<Eigen::Index>(pb.size());
  out.p_before_B.resize(n, 3);
  out.p_after_B.resize(n, 3);
  out.uv_before.resize(n, 2);
  out.uv_after.resize(n, 2);
  for (Eigen::Index i = 0; i < n; ++i) {
    out.p_before_B.row(i) = pb[static_cast<std::size_t>(i)].transpose();
    out.p_after_B.row(i) = pa[static_cast<std::size_t>(i)].transpose();
    out.uv_before.row(i) = ub[static_cast<std::size_t>(i)].transpose();
    out.uv_after.row(i) = ua[static_cast<std::size_t>(i)].transpose();
  }
  return out;
}

}  // namespace singulate::perception
