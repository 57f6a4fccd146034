#pragma once
// The frame folder format, shared by the simulator and recorded real frames:
//   rgb.png     8-bit colour
//   depth.png   16-bit depth in millimetres (depth_scale in camera.yaml), 0 = no reading
//   labels.png  16-bit item ids (optional; simulator ground truth)
//   camera.yaml width, height, fx, fy, cx, cy, min_range, max_range, depth_scale, X_BC

#include <filesystem>

#include "frame/frame.h"

namespace singulate {

/// Reads a frame folder. Throws InputError naming the file and the problem for a
/// missing, corrupt or mismatched file.
Frame readFrame(const std::filesystem::path& dir);

/// Writes a frame folder (creating it). Output is byte-identical for identical frames.
void writeFrame(const Frame& frame, const std::filesystem::path& dir);

/// Prepares an output folder: creates it, or refuses (InputError) when it exists
/// and is not empty unless `force`; also refuses when it cannot be written.
void prepareOutputDir(const std::filesystem::path& dir, bool force);

}  // namespace singulate
