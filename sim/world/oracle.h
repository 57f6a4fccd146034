#pragma once
// Ground truth about a scene, for metrics and tests only — never for decisions.
// Answers which items a spatial unit really contains, which items the gripper
// lifted, which are in the arrangement area and which are lost.

#include <Eigen/Core>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "frame/frame.h"
#include "perception/segmentation.h"
#include "sim/world/world.h"

namespace singulate::sim {

struct OracleConfig {
  int min_pixels_per_item = 15;      ///< an item counts as in a unit when it covers this many of its pixels
  double lift_rise_m = 0.03;         ///< an item counts as lifted when it rose this much
  double arrangement_margin_m = 0.05;  ///< around the slot grid
};

/// Item ids whose label covers at least min_pixels of the unit's pixels (v * width + u).
std::vector<int> itemsInPixels(const cv::Mat& labels, const std::vector<int>& pixel_indices,
                               const OracleConfig& config = {});

/// The unit of `scene` holding the most pixels labelled `item` in `frame`, and that many
/// pixels; (0, 0) when no unit holds any.
std::pair<int, int> unitHoldingMostOf(const Frame& frame, const perception::SceneState& scene, int item);

/// Items at least lift_rise_m higher than in `before` (states from World::items()).
std::vector<int> itemsLifted(const World& world, const std::vector<ItemState>& before, const OracleConfig& config = {});

/// Items inside the rectangle spanned by the arrangement slots (plus margin), on the table.
std::vector<int> itemsInArea(const World& world, const std::vector<Eigen::Vector2d>& slots,
                             const OracleConfig& config = {});

/// Items off the table (outside its footprint, or below its top) or outside the workspace.
std::vector<int> lostItems(const World& world, const ScenarioSpec& spec);

}  // namespace singulate::sim
