#pragma once
// One picture per observation of an episode, for its video and contact sheet: the head
// camera's RGB, cropped to the perception's workspace box and scaled to a fixed size,
// with the spatial units outlined, the target of the next action
// highlighted and its plan drawn (a push as an arrow, a grasp as the two finger
// positions), above a caption strip. The caption says what the last action did (the
// push evaluation's outcome, this push's likelihood ratio, the accumulated ratio against
// the threshold), what comes next, and, marked "ground truth", the true items of the
// last target and a grasp's Table I label.
//
// Pictures only: nothing here feeds a decision. Frames: base frame B, metres.

#include <opencv2/core.hpp>
#include <string>

#include "decision/action_history.h"
#include "decision/episode_config.h"
#include "frame/frame.h"
#include "perception/segmentation.h"
#include "sim/episode/ground_truth_observer.h"

namespace singulate::sim {

/// The camera image's part of a step picture: the workspace's crop, scaled to fit and
/// centred (4:3), pixels.
inline constexpr int kStepImageWidthPx = 960;
inline constexpr int kStepImageHeightPx = 720;
/// Height of the caption strip below the camera image, pixels.
inline constexpr int kStepCaptionHeightPx = 150;

/// What one step's picture shows. Pointers may be null where nothing applies.
struct StepView {
  int observation = 0;                            ///< the observation's index (0: the initial one)
  const Frame* frame = nullptr;                   ///< required
  const perception::SceneState* scene = nullptr;  ///< required: the frame's units
  const decision::ActionRecord* last = nullptr;   ///< the action that ended in this observation
  const ActionTruth* last_truth = nullptr;        ///< its ground truth
  const decision::ActionRecord* next = nullptr;   ///< the action planned on this observation
  std::string ending;                             ///< when next is null: how the episode ended
  int counted_so_far = 0;                         ///< items counted up to this observation
};

/// The step's camera part: units, target and plan drawn on the frame, its workspace crop
/// scaled to fit kStepImageWidthPx x kStepImageHeightPx. Both pictures below start from it.
cv::Mat drawStepImage(const StepView& view, const decision::InteractionConfig& config);

/// The step's picture: `image` (drawStepImage) above the caption,
/// kStepImageWidthPx x (kStepImageHeightPx + kStepCaptionHeightPx), BGR.
cv::Mat drawStep(const StepView& view, const decision::InteractionConfig& config, const cv::Mat& image);
inline cv::Mat drawStep(const StepView& view, const decision::InteractionConfig& config) {
  return drawStep(view, config, drawStepImage(view, config));
}

/// A small version for a contact sheet: `image` (drawStepImage) scaled by `scale` with a
/// two-line caption drawn at that size (so it stays legible).
cv::Mat drawStepThumbnail(const StepView& view, const decision::InteractionConfig& config, const cv::Mat& image,
                          double scale);

/// Projects a point of the base frame into the frame's image; false behind the camera.
bool projectToImage(const Frame& frame, const Eigen::Vector3d& p_B, cv::Point2d* uv);

/// The part of the frame's image that shows the workspace box (its corners up to 0.3 m
/// above its floor, projected), with a small margin, inside the image.
cv::Rect workspaceImageRect(const Frame& frame, const perception::SegmentationConfig& segmentation);

}  // namespace singulate::sim
