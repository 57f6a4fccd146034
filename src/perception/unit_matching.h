#pragma once
// Spatial unit matching between the before and after frames of a push (paper Sec. V-B).
// The camera does not move, so a unit whose points are still there, at the same
// pixels with the same depth and colour, is stationary (background subtraction) and
// ignored. What is left decides whether the push can be evaluated.

#include <string>
#include <vector>

#include "common/error.h"
#include "frame/frame.h"
#include "perception/segmentation.h"

namespace singulate::perception {

// A point is unchanged when the other frame shows a point near it at (or next to) the
// same pixel, of a similar colour. "Near" grows with range like the Kinect's depth error:
// two captures of a still surface differ by up to a disparity quantisation step or two
// plus noise, and a step is z^2 * disparity_step_px / (fx * baseline_m), 3.8 mm at 1.1 m
// for the Kinect (Khoshelham & Elberink 2012). A fixed 5 mm is too tight at pile range: it
// leaves still units of a pile at 1.0-1.2 m only about 90 % unchanged between two noisy captures.
// Points whose window has no depth at all in the other frame (shadow, edge dropout) say
// nothing and are left out of the fraction.
struct UnitMatchingConfig {
  double stationary_distance = 0.005;      ///< the smallest "near" distance, m
  double stationary_quantisation_steps = 2.5;  ///< "near" is at least this many depth quantisation steps
  double disparity_step_px = 0.125;        ///< the sensor's disparity resolution (Kinect: 1/8 px)
  double baseline_m = 0.075;               ///< the depth sensor's projector-camera baseline (Kinect: 7.5 cm)
  double stationary_color_distance = 15.0; ///< ... and of a colour within this CIE76 delta-E
  int stationary_window_px = 2;            ///< ... at a pixel within this many pixels of its own (lateral jitter ~0.8 px)
  double stationary_min_fraction = 0.95;   ///< a unit is stationary when this fraction of its points is unchanged
  double max_match_distance = 0.3;         ///< the moved after unit must have its centroid this close to the target's, m
  /// The target merged with a still unit when the moved after unit holds this fraction of that
  /// unit's pixels: the still unit is part of it now, so its motion is not the target's alone.
  double merged_min_fraction = 0.5;
  /// When the push changed other units too (a neighbour pushed along, split or merged), the
  /// target is still followed, and its motion evaluated, when it plainly kept its identity:
  /// the changed after unit nearest its centroid (within pair_max_distance_m) lies nearer the
  /// target's footprint than any other changed before unit's, is of a similar size (point count and footprint area
  /// within a factor pair_size_ratio: not merged, not split), holds no still unit, and no
  /// other changed after unit is nearest the target (no part broke off). False: any other
  /// changed unit is a topology change (the paper's rule), which throws away the evidence of
  /// every push that disturbed a neighbour, as most pushes in a dense pile do.
  bool pair_moved_units = true;
  double pair_max_distance_m = 0.08;
  double pair_size_ratio = 1.3;
  /// When only the target changed, into one after unit, that unit must be of a similar size
  /// too (point count and footprint area within this factor): a target that came out much
  /// smaller or larger shed or gained a part the frames do not show apart (a box pushed off
  /// an item under it, the item still hidden), and what it became is a new unit whose
  /// evidence starts afresh. 0: no check, the paper's rule.
  double moved_size_ratio = 1.3;
  /// Followed among changed units, the target is looked for where the push was expected to
  /// leave it (its before centroid and footprint shifted by the caller's expected shift), not
  /// where it was: a pushed item slides about the push's length, and measured from its old
  /// place it often lies nearer a neighbour it pushed along. False: where it was.
  bool follow_expected_shift = true;

  /// Distance under which a point at camera depth z_m counts as unchanged, m.
  double nearDistance(double z_m, double fx_px) const;

  void validate(Problems* problems, const std::string& file, const std::string& path) const;
  /// Lists the fields for readConfig and configToJson (common/config_fields.h).
  template <class Fields>
  void visitFields(Fields& f) {
    f("stationary_distance", stationary_distance);
    f("stationary_quantisation_steps", stationary_quantisation_steps);
    f("disparity_step_px", disparity_step_px);
    f("baseline_m", baseline_m);
    f("stationary_color_distance", stationary_color_distance);
    f("stationary_window_px", stationary_window_px);
    f("stationary_min_fraction", stationary_min_fraction);
    f("max_match_distance", max_match_distance);
    f("merged_min_fraction", merged_min_fraction);
    f("pair_moved_units", pair_moved_units);
    f("pair_max_distance_m", pair_max_distance_m);
    f("pair_size_ratio", pair_size_ratio);
    f("moved_size_ratio", moved_size_ratio);
    f("follow_expected_shift", follow_expected_shift);
  }
};

enum class MatchOutcome {
  kNoMotion,        ///< no unit changed
  kSingleMoved,     ///< the target changed into exactly one after unit, alone or followed among changed
                    ///< neighbours (pair_moved_units): evaluate the push
  kTopologyChange,  ///< several units changed, or the target split, merged (with a moved or a still unit) or vanished
};

struct UnitMatchResult {
  MatchOutcome outcome = MatchOutcome::kNoMotion;
  std::string reason;                ///< a sentence saying why, for every outcome
  std::vector<int> moved_before_ids; ///< before units that are not stationary, ascending
  std::vector<int> moved_after_ids;  ///< after units that are not stationary, ascending
  std::vector<double> before_unchanged_fraction;  ///< per before unit (index id - 1)
  std::vector<double> after_unchanged_fraction;   ///< per after unit (index id - 1)
  int target_after_id = 0;           ///< the after unit the target became, when kSingleMoved
};

/// Matches the target unit across a push. Both scenes must come from the given frames
/// (same camera). `expected_shift_B` is where the action was expected to move the target on
/// the table (a push's direction times its length; zero when unknown, as after a grasp).
/// Throws InputError when target_id is not a unit of before_scene.
UnitMatchResult matchUnits(const Frame& before_frame, const SceneState& before_scene, const Frame& after_frame,
                           const SceneState& after_scene, int target_id, const UnitMatchingConfig& config,
                           const Eigen::Vector2d& expected_shift_B = Eigen::Vector2d::Zero());

std::string toString(MatchOutcome outcome);

}  // namespace singulate::perception
