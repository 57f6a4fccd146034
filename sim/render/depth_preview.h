#pragma once
// Colourised depth previews for people (not for the core): near is blue, far is
// red (OpenCV's TURBO colour map), pixels without a reading are black.

#include <filesystem>
#include <opencv2/core.hpp>

#include "frame/frame.h"

namespace singulate::sim {

/// (height x width) CV_8UC3 BGR preview of a depth image: CV_16UC1 in units of
/// depth_scale metres, or CV_32FC1 in metres (depth_scale ignored); 0 = no reading.
/// Depths are mapped linearly from near_m (first colour) to far_m (last colour)
/// and clamped. Throws InputError for another image type or near_m >= far_m.
cv::Mat depthPreview(const cv::Mat& depth, double depth_scale, double near_m, double far_m);

/// Preview of a frame's depth over the camera's range [min_range, max_range].
cv::Mat depthPreview(const Frame& frame);

/// Writes depthPreview(frame) as a PNG. Throws InputError naming the path when it
/// cannot be written.
void writeDepthPreview(const Frame& frame, const std::filesystem::path& png_path);

}  // namespace singulate::sim
