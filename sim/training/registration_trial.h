#pragma once
// A rendered push trial with a known true motion, for measuring how accurately the
// core's push evaluation registers an item's motion (perception::evaluatePush).
//
// A trial, from its spec:
//   The item (item_type) is dropped alone on the table of a copy of the base scenario and
//   settles (Scene::build, seed deriveSeed(seed, 1)). Its planned motion is the planar rigid
//   motion M = T(dx, dy, 0) * Rz(dyaw about the vertical through its centre of mass): a yaw
//   about that vertical line followed by a translation in the table plane.
//   With a neighbour, a box of another type lies flat on its largest face, broad side to the
//   item, on the side the item moves away from (opposite the translation, turned by
//   neighbour_offset_rad), neighbour_gap_m beyond the item's farthest point on that side in
//   either of its two poses: the moved item never touches it, the free space between them
//   is at least neighbour_gap_m in both frames, and exactly that (measured along the bearing)
//   in the frame where the item reaches farther towards the neighbour, usually the before one.
//   The head Kinect renders the before frame, the item is teleported to M * X_BM (no physics
//   step: only the picture changes, the neighbour stays exactly still), and the Kinect
//   renders the after frame. Noise (spec.noise) is the base scenario's Kinect model drawn
//   from deriveSeed(seed, 2); both frames are segmented with the given config, drawing from
//   deriveSeed(seed, 3).
//
// The item's centre of mass is its body origin, the mesh frame's origin (World::addItem
// gives Bullet the mesh frame as body frame).
//
// Deterministic in (base, spec, segmentation config). Frames: base frame B, metres, radians.

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "common/error.h"
#include "frame/frame.h"
#include "perception/segmentation.h"
#include "sim/objects/item_type.h"
#include "sim/scenario/scenario.h"

namespace singulate::sim {

/// What one trial shows: an item, an optional still neighbour, and the motion applied.
struct RegistrationTrialSpec {
  std::string item_type;        ///< the pushed item's type (an ItemLibrary name)
  bool with_neighbour = false;  ///< add a still box beside the item
  /// The neighbour's type; "" picks box_checker, or box_stripes when the item is a box_checker.
  std::string neighbour_type;
  double neighbour_gap_m = 0.015;     ///< free space between the item and the neighbour, m
  double neighbour_offset_rad = 0.0;  ///< neighbour's bearing, from opposite the translation, |.| <= pi/2
  double dx_m = 0.03;                 ///< translation of the centre of mass along x_B, m
  double dy_m = 0.0;                  ///< ... along y_B, m
  double dyaw_rad = 0.0;              ///< yaw about the vertical through the centre of mass, rad
  bool noise = false;                 ///< Kinect noise on (the base scenario's model) or ideal frames
  std::uint64_t seed = 1;             ///< the settled pose, the noise and the segmentation

  /// Appends a problem per invalid field (file "<registration trial>").
  void validate(Problems* problems) const;
};

/// Why a trial is or is not usable for measuring registration.
enum class RegistrationTrialStatus {
  kOk,
  kSegmentationFailed,  ///< a frame did not segment (no table plane)
  kItemNotSeen,         ///< the item is in no spatial unit of the before or the after frame
  kOutOfWorkspace,      ///< an item left the table or the scenario's workspace
};

/// One rendered trial and its ground truth.
struct RegistrationTrial {
  RegistrationTrialSpec spec;
  RegistrationTrialStatus status = RegistrationTrialStatus::kOk;
  std::string reason;  ///< a sentence saying why the status

  Frame before, after;                  ///< the head Kinect's frames, labels included
  perception::SceneState before_scene;  ///< segmentation of `before`
  perception::SceneState after_scene;   ///< segmentation of `after`
  int item_id = 0;                      ///< the moved item's world id and label
  int neighbour_id = 0;                 ///< the neighbour's world id and label, 0 without one
  /// The before unit holding most of the item's pixels (0 when kItemNotSeen): evaluatePush's target.
  int target_unit_id = 0;
  std::vector<int> target_unit_items;  ///< items the target unit shows (ground truth, oracle rule)
  int item_units_before = 0;           ///< before units showing the item (more than one: it is split)

  Eigen::Isometry3d X_BM_before = Eigen::Isometry3d::Identity();  ///< item mesh frame before, as the world holds it
  Eigen::Isometry3d X_BM_after = Eigen::Isometry3d::Identity();   ///< ... after the teleport, read back
  Eigen::Isometry3d X_BN_before = Eigen::Isometry3d::Identity();  ///< neighbour mesh frame at the before render
  Eigen::Isometry3d X_BN_after = Eigen::Isometry3d::Identity();   ///< ... at the after render
  /// The true motion: maps a before point of the item to its after point, X_BM_after * X_BM_before^-1.
  Eigen::Isometry3d true_motion_B = Eigen::Isometry3d::Identity();
  /// Centroid of the item's points seen in the before frame (pixels labelled with the item
  /// in the target unit), where translation errors are measured; metres, base frame.
  Eigen::Vector3d item_centroid_B = Eigen::Vector3d::Zero();

  double build_s = 0.0;    ///< wall time of the scene build and settle, s
  double render_s = 0.0;   ///< wall time of the two renders (noise included), s
  double segment_s = 0.0;  ///< wall time of the two segmentations, s
};

/// Builds, renders and segments the trial `spec` on a copy of `base` (table, robot, camera,
/// noise model, physics; its items are replaced). Throws InputError for a bad spec or an
/// unknown item type, and when no settled pose can be found; SimulationError propagates.
/// A trial that cannot serve (see RegistrationTrialStatus) comes back with its status.
RegistrationTrial makeRegistrationTrial(const ScenarioSpec& base, const RegistrationTrialSpec& spec,
                                        const perception::SegmentationConfig& segmentation, ItemLibrary& library);

/// The planar motion of the spec applied to an item at X_BM: a yaw of dyaw about the vertical
/// through X_BM's origin, then the translation (dx, dy, 0). Base frame.
Eigen::Isometry3d plannedMotion(const RegistrationTrialSpec& spec, const Eigen::Isometry3d& X_BM);

/// The neighbour type a spec uses (its neighbour_type, or the default for its item).
std::string neighbourType(const RegistrationTrialSpec& spec);

/// How far an estimated motion is from the true one.
struct RegistrationError {
  double translation_m = 0.0;  ///< |M_est * c - M_true * c| at the item's before centroid c, metres
  double rotation_deg = 0.0;   ///< rotation angle of R_est^T * R_true, degrees in [0, 180]
};

/// The error of `motion_B` (before -> after, base frame) against the trial's true motion.
RegistrationError registrationError(const RegistrationTrial& trial, const Eigen::Isometry3d& motion_B);

std::string toString(RegistrationTrialStatus status);

}  // namespace singulate::sim
