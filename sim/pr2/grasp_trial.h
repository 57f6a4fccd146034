#pragma once
// A rendered grasp trial: one item on the table, alone or with boxes set down beside
// it, seen by the head Kinect, segmented, planned for by the core's grasp planner and
// grasped by the simulated PR2. The simulator's ground truth says whether the item was
// lifted alone and whether a finger came down on a neighbour.
//
// A trial, from its spec:
//   The item (item_type) is dropped alone on the table of a copy of the base scenario and
//   settles (Scene::build, seed deriveSeed(seed, 1)): one of its faces down, any yaw.
//   Neighbours are boxes lying flat, broad side to the item, `neighbour_gap_m` beyond the
//   item's farthest point along their bearing; the bearings are taken from the item's
//   narrowest horizontal axis n (see GraspTrialLayout). They settle for half a second.
//   The Kinect frame (noise from deriveSeed(seed, 2) when spec.noise) is segmented with the
//   given config (deriveSeed(seed, 3)); the target is the unit holding most of the item's
//   pixels. planning::planGrasp plans on that scene alone, and SimulatedPr2::grasp executes.
//
// Deterministic in (base, spec, configs). Frames: base frame B, metres, radians.

#include <cstdint>
#include <string>
#include <vector>

#include "common/error.h"
#include "perception/segmentation.h"
#include "planning/grasp_planner.h"
#include "robot/robot_interface.h"
#include "sim/objects/item_type.h"
#include "sim/scenario/scenario.h"

namespace singulate::sim {

/// Where the neighbours of a grasp trial's item lie.
enum class GraspTrialLayout {
  kAlone,         ///< no neighbour
  kAcrossNarrow,  ///< one neighbour on the +n side: where a grasp across the narrow axis puts a finger
  kAlongLong,     ///< one neighbour at the end of the item's long axis (n turned +90 deg)
  kBothNarrow,    ///< two neighbours, on the +n and the -n sides
  /// A box touching the item on the +n side (1 mm apart: one spatial unit of two items) and
  /// another at the end of the item's long axis, neighbour_gap_m beyond: the first
  /// neighbour is in the target unit, the second is the neighbour a finger must not land on.
  kTouchingPair,
};

struct GraspTrialSpec {
  std::string item_type;  ///< the grasped item's type (an ItemLibrary name)
  GraspTrialLayout layout = GraspTrialLayout::kAlone;
  /// The neighbours' type; "" picks box_checker, or box_stripes when the item is a box_checker.
  std::string neighbour_type;
  double neighbour_gap_m = 0.015;  ///< free space between the item and each neighbour, m, in [0.005, 0.1]
  bool flip_side = false;          ///< put the one-sided neighbours on the opposite side (-n, or n turned -90 deg)
  /// Lay the item on its side before anything else: its mesh z axis (a can's or bottle's
  /// axis) horizontal, then settled for a second (it may roll).
  bool on_side = false;
  bool noise = true;  ///< Kinect noise on (the base scenario's model) or ideal frames
  /// After a grasp that counted, place the item in the first arrangement slot and measure
  /// where it comes to rest (GraspTrial::place_*).
  bool place = false;
  std::uint64_t seed = 1;  ///< the settled pose, the noise and the segmentation

  /// Appends a problem per invalid field (file "<grasp trial>").
  void validate(Problems* problems) const;
};

enum class GraspTrialStatus {
  kOk,                  ///< planned and executed (whatever came of it)
  kSegmentationFailed,  ///< the frame did not segment
  kItemNotSeen,         ///< the item is in no spatial unit
};

struct GraspTrial {
  GraspTrialSpec spec;
  GraspTrialStatus status = GraspTrialStatus::kOk;
  std::string reason;  ///< a sentence saying why the status, or what the grasp did

  int item_id = 0;  ///< the item's world id (0: a pile trial on a multi-item unit)
  /// Elevation of the item's mesh z axis above the table plane when the camera looked, degrees
  /// (0: a can's axis lies flat, on its side; 90: upright). 0 for pile trials.
  double item_axis_elevation_deg = 0.0;
  std::vector<int> neighbour_ids;      ///< the neighbours' world ids, but those in the target unit
  int target_unit_id = 0;              ///< the unit planned for
  std::vector<int> target_unit_items;  ///< items the target unit shows (ground truth, oracle rule)
  GraspPlan plan;
  GraspReport report;
  std::vector<int> lifted_item_ids;  ///< items the grasp lifted (ground truth)
  /// What stopped each descent, pressing down (SimulatedPr2::lastGraspLandings()).
  std::vector<std::string> landings;
  /// A descent stopped on a neighbour (a finger or the palm pressed down on another item).
  bool landed_on_neighbour = false;
  /// No seen point of the target unit lies within 5 mm of the planned grasp centre: the
  /// closing line's middle is off the unit's material.
  bool plan_centre_off_material = false;

  /// Filled when the spec asks to place and the grasp counted; `placed` when the hand opened
  /// in a slot with the item.
  bool placed = false;
  PlaceReport place_report;
  /// Horizontal distance from where the item was as the fingers began to open in the slot to
  /// where it came to rest after the arm retracted, metres.
  double place_drift_m = 0.0;
  /// Horizontal distance of the placed item's centre (the mean of its mesh vertices) at rest
  /// from the centre of its slot, metres.
  double place_offset_m = 0.0;

  /// Lifted the item and nothing else, and the robot reports it held.
  bool counted() const { return report.holding && lifted_item_ids == std::vector<int>{item_id}; }
};

/// The standard trial of a seed, as the tests and the grasp_trials benchmark run them: the
/// neighbours 1.0 + 0.05 (seed mod 21) cm away, on the flipped side for odd seeds, Kinect noise on.
GraspTrialSpec graspTrialSpecForSeed(const std::string& item_type, GraspTrialLayout layout, int seed);

/// Builds, renders, segments, plans and grasps the trial `spec` on a copy of `base` (table,
/// robot, camera, noise model, physics; its items are replaced). Throws InputError for a bad
/// spec or an unknown item type; SimulationError propagates.
GraspTrial runGraspTrial(const ScenarioSpec& base, const GraspTrialSpec& spec,
                         const perception::SegmentationConfig& segmentation,
                         const planning::GraspPlannerConfig& planner, ItemLibrary& library);

/// Which units of a pile a pile grasp trial picks from.
enum class PileTarget {
  kSingleItemUnit,  ///< units that show exactly one item (ground truth, oracle rule)
  kMultiItemUnit,   ///< units that show two items or more
};

/// A grasp in a pile: `pile` is built and settled with `seed` (Scene::build), the Kinect
/// frame is segmented (deriveSeed(seed, 3)), and of the units of the `target` kind the one
/// at index `pick`, in unit order, is planned for and grasped. The trial's item is a single
/// unit's item (0 for a multi-item unit), and every item outside the unit is a neighbour.
/// kItemNotSeen when fewer than pick + 1 units are of that kind.
GraspTrial runPileGraspTrial(const ScenarioSpec& pile, std::uint64_t seed, int pick, PileTarget target,
                             const perception::SegmentationConfig& segmentation,
                             const planning::GraspPlannerConfig& planner, ItemLibrary& library);

std::string toString(GraspTrialLayout layout);
std::string toString(GraspTrialStatus status);

}  // namespace singulate::sim
