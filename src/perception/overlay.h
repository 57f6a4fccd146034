#pragma once
// Debug pictures of perception results, drawn on the frames' colour images (BGR).

#include <opencv2/core.hpp>

#include "frame/frame.h"
#include "perception/push_evaluation.h"
#include "perception/segmentation.h"

namespace singulate::perception {

/// Draws the outer contour of a unit's pixels (`width`: the scene's image width) in `color` (BGR).
void outlineUnit(cv::Mat* image, const SpatialUnit& unit, int width, const cv::Scalar& color, int thickness);

/// The RGB image with every unit's pixels tinted in its own colour, its outline and id.
cv::Mat drawUnits(const Frame& frame, const SceneState& scene);

/// Before and after images side by side, the target and its after unit tinted, a line
/// per sparse pair (green: inlier of the best candidate, red: other).
cv::Mat drawCorrespondences(const Frame& before, const Frame& after, const SceneState& before_scene,
                            const SceneState& after_scene, const PushEvaluation& evaluation, double inlier_threshold_m);

}  // namespace singulate::perception
