#include "sim/render/depth_preview.h"

#include <fmt/format.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/error.h"

namespace singulate::sim {

cv::Mat depthPreview(const cv::Mat& depth, double depth_scale, double near_m, double far_m) {
  if (depth.type() != CV_16UC1 && depth.type() != CV_32FC1) {
    throw InputError("<depth preview>", "depth", fmt::format("expected a CV_16UC1 or CV_32FC1 image, got type {}", depth.type()));
  }
  if (!(near_m < far_m)) {
    throw InputError("<depth preview>", "far_m", fmt::format("must exceed near_m ({}), got {}", near_m, far_m));
  }
  cv::Mat metres;
  depth.convertTo(metres, CV_32F, depth.type() == CV_16UC1 ? depth_scale : 1.0);
  // Linear map of [near, far] to [0, 255]; convertTo saturates outside it.
  cv::Mat index;
  const double gain = 255.0 / (far_m - near_m);
  metres.convertTo(index, CV_8U, gain, -near_m * gain);
  cv::Mat preview;
  cv::applyColorMap(index, preview, cv::COLORMAP_TURBO);
  preview.setTo(cv::Scalar(0, 0, 0), metres <= 0.0f);
  return preview;
}

cv::Mat depthPreview(const Frame& frame) {
  return depthPreview(frame.depth, frame.depth_scale, frame.intrinsics.min_range, frame.intrinsics.max_range);
}

void writeDepthPreview(const Frame& frame, const std::filesystem::path& png_path) {
  const cv::Mat preview = depthPreview(frame);
  bool ok = false;
  try {
    ok = cv::imwrite(png_path.string(), preview);
  } catch (const cv::Exception& e) {
    throw InputError(png_path.string(), "", fmt::format("cannot write depth preview: {}", e.what()));
  }
  if (!ok) throw InputError(png_path.string(), "", "cannot write depth preview");
}

}  // namespace singulate::sim
