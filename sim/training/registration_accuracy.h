#pragma once
// Registration accuracy of the core's push evaluation against ground truth: draws push
// trials with random planar motions (registration_trial.h), runs perception::evaluatePush
// on each, and summarises the errors of its best motion.
//
// Trial k of item type T in a run with seed s has the seed
// deriveSeed(deriveSeed(s, fnv1a64(T)), k); its motion is drawn from
// RandomGenerator(deriveSeed(trial seed, 4)): the translation's direction uniform in
// [0, 2 pi), its length uniform in [min_translation_m, max_translation_m], the yaw uniform
// in [-max_yaw_rad, max_yaw_rad] and the neighbour's bearing offset uniform in
// [-max_neighbour_offset_rad, max_neighbour_offset_rad]. So each type gets its own motions and
// settled poses, and the four settings of a type (alone or with a neighbour, ideal or noisy
// frames) get the same ones: the settings compare trial by trial.
//
// Frames: base frame B. Errors in metres and degrees.

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "perception/likelihood_model.h"
#include "perception/perception_config.h"
#include "perception/push_evaluation.h"
#include "sim/training/registration_trial.h"

namespace singulate::sim {

/// Ranges the motions of a run are drawn from.
struct RegistrationMotionRange {
  double min_translation_m = 0.01;                        ///< shortest translation of the centre of mass, m
  double max_translation_m = 0.05;                        ///< longest, m
  double max_yaw_rad = 20.0 * M_PI / 180.0;               ///< largest yaw either way, rad
  double max_neighbour_offset_rad = 60.0 * M_PI / 180.0;  ///< the neighbour's bearing from behind the motion, rad

  /// Appends a problem per invalid field (file "<registration run>").
  void validate(Problems* problems) const;
};

/// The spec of one trial: the item, the neighbour and noise switches, and a motion drawn
/// from `range` with the trial's seed (see the header). Throws InputError for a bad range.
RegistrationTrialSpec drawRegistrationTrialSpec(const std::string& item_type, bool with_neighbour, bool noise,
                                                std::uint64_t trial_seed, const RegistrationMotionRange& range = {});

/// One trial evaluated.
struct RegistrationOutcome {
  RegistrationTrialSpec spec;
  RegistrationTrialStatus trial_status = RegistrationTrialStatus::kOk;
  std::string trial_reason;
  std::vector<int> target_unit_items;                                    ///< items of the target unit (ground truth)
  int item_units_before = 0;                                             ///< before units showing the item
  perception::PushOutcome outcome = perception::PushOutcome::kNoMotion;  ///< evaluatePush's outcome
  std::string reason;                                                    ///< evaluatePush's reason
  std::string registration_used;                                         ///< "sparse", "shape" or ""
  bool target_moved = false;             ///< unit matching counts the target among the moved before units
  bool has_motion = false;               ///< evaluatePush returned a best motion
  double estimated_translation_m = 0.0;  ///< evaluatePush's translation, m (0 without a motion)
  double estimated_rotation_deg = 0.0;   ///< evaluatePush's rotation, degrees (0 without one)
  /// Error of the best motion; infinite in both parts without one (a miss at any tolerance).
  RegistrationError error;
  double applied_translation_m = 0.0;  ///< |translation of the centre of mass| of the true motion, m
  double applied_yaw_deg = 0.0;        ///< rotation angle of the true motion, degrees
  double build_s = 0.0, render_s = 0.0, segment_s = 0.0, evaluate_s = 0.0;  ///< wall times, s

  /// True when the trial served and the error is within both tolerances.
  bool within(double max_translation_m, double max_rotation_deg) const;
};

/// Runs evaluatePush on a trial (drawing from deriveSeed(trial seed, 5)) and measures its best
/// motion. A trial whose status is not kOk comes back with that status and no evaluation.
RegistrationOutcome evaluateRegistrationTrial(const RegistrationTrial& trial,
                                              const perception::PushEvaluationConfig& config,
                                              const perception::LikelihoodModel& model);

/// `trials` trials of one item type and setting (run seed `run_seed`, see the header), built
/// on `base` and evaluated with `config` and `model`. Throws as makeRegistrationTrial.
std::vector<RegistrationOutcome> runRegistrationTrials(const ScenarioSpec& base, const std::string& item_type,
                                                       bool with_neighbour, bool noise, int trials,
                                                       std::uint64_t run_seed,
                                                       const perception::PerceptionConfig& config,
                                                       const perception::LikelihoodModel& model, ItemLibrary& library,
                                                       const RegistrationMotionRange& range = {});

/// Error statistics of a set of outcomes. Percentiles are nearest-rank over the trials that
/// served (trial_status kOk); a trial without a motion counts as an infinite error.
struct RegistrationAccuracy {
  int n = 0;               ///< trials that served
  int unusable = 0;        ///< trials that did not (not in n)
  int without_motion = 0;  ///< served trials with no best motion (in n, as misses)
  double median_translation_mm = 0.0, p90_translation_mm = 0.0, p95_translation_mm = 0.0;
  double median_rotation_deg = 0.0, p90_rotation_deg = 0.0, p95_rotation_deg = 0.0;
  double within_3mm_3deg = 0.0;  ///< fraction of n within 3 mm and 3 degrees
  double within_5mm_5deg = 0.0;  ///< fraction of n within 5 mm and 5 degrees
};
RegistrationAccuracy summarizeRegistration(const std::vector<RegistrationOutcome>& outcomes);

/// Fraction of the served outcomes within both tolerances (0 when none served).
double fractionWithin(const std::vector<RegistrationOutcome>& outcomes, double max_translation_m,
                      double max_rotation_deg);

}  // namespace singulate::sim
