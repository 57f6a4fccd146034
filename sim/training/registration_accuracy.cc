#include "sim/training/registration_accuracy.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "common/hash.h"
#include "common/random.h"
#include "decision/episode_config.h"

namespace singulate::sim {
namespace {

constexpr const char* kRunFile = "<registration run>";

// Seed streams of a trial beyond registration_trial.h's 1-3 (see the header).
constexpr std::uint64_t kMotionStream = 4;
constexpr std::uint64_t kEvaluationStream = 5;

// Nearest-rank percentile p in (0, 1] of a non-empty sample.
double percentile(std::vector<double> x, double p) {
  std::sort(x.begin(), x.end());
  const auto rank = static_cast<std::size_t>(std::ceil(p * static_cast<double>(x.size())));
  return x[std::clamp<std::size_t>(rank, 1, x.size()) - 1];
}

}  // namespace

void RegistrationMotionRange::validate(Problems* p) const {
  p->check(min_translation_m >= 0, kRunFile, "min_translation_m",
           fmt::format("must be >= 0, got {}", min_translation_m));
  p->check(max_translation_m >= min_translation_m, kRunFile, "max_translation_m",
           fmt::format("must be at least min_translation_m ({}), got {}", min_translation_m, max_translation_m));
  p->check(max_yaw_rad >= 0 && max_yaw_rad < M_PI, kRunFile, "max_yaw_rad",
           fmt::format("must be within [0, pi), got {}", max_yaw_rad));
  p->check(max_neighbour_offset_rad >= 0 && max_neighbour_offset_rad <= M_PI_2, kRunFile, "max_neighbour_offset_rad",
           fmt::format("must be within [0, pi/2], got {}", max_neighbour_offset_rad));
}

bool RegistrationOutcome::within(double max_translation_m, double max_rotation_deg) const {
  return trial_status == RegistrationTrialStatus::kOk && has_motion && error.translation_m <= max_translation_m &&
         error.rotation_deg <= max_rotation_deg;
}

RegistrationTrialSpec drawRegistrationTrialSpec(const std::string& item_type, bool with_neighbour, bool noise,
                                                std::uint64_t trial_seed, const RegistrationMotionRange& range) {
  Problems problems;
  range.validate(&problems);
  problems.throwIfAny();
  RegistrationTrialSpec spec;
  spec.item_type = item_type;
  spec.with_neighbour = with_neighbour;
  spec.noise = noise;
  spec.seed = trial_seed;
  // Drawn in a fixed order, whatever the switches, so every setting gets the same motion.
  RandomGenerator rng(deriveSeed(trial_seed, kMotionStream));
  const double direction = rng.uniform(0.0, 2 * M_PI);
  const double length = rng.uniform(range.min_translation_m, range.max_translation_m);
  spec.dx_m = length * std::cos(direction);
  spec.dy_m = length * std::sin(direction);
  spec.dyaw_rad = rng.uniform(-range.max_yaw_rad, range.max_yaw_rad);
  spec.neighbour_offset_rad = rng.uniform(-range.max_neighbour_offset_rad, range.max_neighbour_offset_rad);
  return spec;
}

RegistrationOutcome evaluateRegistrationTrial(const RegistrationTrial& trial,
                                              const perception::PushEvaluationConfig& config,
                                              const perception::LikelihoodModel& model) {
  RegistrationOutcome o;
  o.spec = trial.spec;
  o.trial_status = trial.status;
  o.trial_reason = trial.reason;
  o.target_unit_items = trial.target_unit_items;
  o.item_units_before = trial.item_units_before;
  o.build_s = trial.build_s;
  o.render_s = trial.render_s;
  o.segment_s = trial.segment_s;
  const Eigen::Vector3d p_B = trial.X_BM_before.translation();
  o.applied_translation_m = (trial.true_motion_B * p_B - p_B).norm();
  o.applied_yaw_deg = Eigen::AngleAxisd(trial.true_motion_B.linear()).angle() * 180.0 / M_PI;
  o.error.translation_m = o.error.rotation_deg = std::numeric_limits<double>::infinity();
  if (trial.status != RegistrationTrialStatus::kOk) return o;

  // The push evaluated as the core evaluates a real one.
  const auto start = std::chrono::steady_clock::now();
  RandomGenerator rng(deriveSeed(trial.spec.seed, kEvaluationStream));
  const perception::PushEvaluation e = perception::evaluatePush(
      trial.before, trial.before_scene, trial.after, trial.after_scene, trial.target_unit_id, config, model, rng);
  o.evaluate_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  o.outcome = e.outcome;
  o.reason = e.reason;
  o.registration_used = e.registration_used;
  o.target_moved =
      std::find(e.moved_before_ids.begin(), e.moved_before_ids.end(), trial.target_unit_id) != e.moved_before_ids.end();
  o.has_motion = e.best_candidate >= 0;
  if (o.has_motion) {
    o.estimated_translation_m = e.translation_m;
    o.estimated_rotation_deg = e.rotation_deg;
    o.error = registrationError(trial, e.best_motion_B);
  }
  return o;
}

std::vector<RegistrationOutcome> runRegistrationTrials(const ScenarioSpec& base, const std::string& item_type,
                                                       bool with_neighbour, bool noise, int trials,
                                                       std::uint64_t run_seed,
                                                       const perception::PerceptionConfig& config,
                                                       const perception::LikelihoodModel& model, ItemLibrary& library,
                                                       const RegistrationMotionRange& range) {
  std::vector<RegistrationOutcome> out;
  const std::uint64_t type_seed = deriveSeed(run_seed, fnv1a64(item_type));
  for (int k = 0; k < trials; ++k) {
    const RegistrationTrialSpec spec = drawRegistrationTrialSpec(
        item_type, with_neighbour, noise, deriveSeed(type_seed, static_cast<std::uint64_t>(k)), range);
    const RegistrationTrial trial = makeRegistrationTrial(base, spec, config.segmentation, library);
    out.push_back(evaluateRegistrationTrial(trial, config.push_evaluation, model));
  }
  return out;
}

RegistrationAccuracy summarizeRegistration(const std::vector<RegistrationOutcome>& outcomes) {
  RegistrationAccuracy a;
  std::vector<double> t_mm, r_deg;
  for (const RegistrationOutcome& o : outcomes) {
    if (o.trial_status != RegistrationTrialStatus::kOk) {
      ++a.unusable;
      continue;
    }
    ++a.n;
    if (!o.has_motion) ++a.without_motion;
    t_mm.push_back(o.error.translation_m * 1000.0);
    r_deg.push_back(o.error.rotation_deg);
  }
  if (a.n == 0) return a;
  a.median_translation_mm = percentile(t_mm, 0.5);
  a.p90_translation_mm = percentile(t_mm, 0.9);
  a.p95_translation_mm = percentile(t_mm, 0.95);
  a.median_rotation_deg = percentile(r_deg, 0.5);
  a.p90_rotation_deg = percentile(r_deg, 0.9);
  a.p95_rotation_deg = percentile(r_deg, 0.95);
  a.within_3mm_3deg = fractionWithin(outcomes, 0.003, 3.0);
  a.within_5mm_5deg = fractionWithin(outcomes, 0.005, 5.0);
  return a;
}

double fractionWithin(const std::vector<RegistrationOutcome>& outcomes, double max_translation_m,
                      double max_rotation_deg) {
  int served = 0, within = 0;
  for (const RegistrationOutcome& o : outcomes) {
    if (o.trial_status != RegistrationTrialStatus::kOk) continue;
    ++served;
    within += o.within(max_translation_m, max_rotation_deg);
  }
  return served == 0 ? 0.0 : static_cast<double>(within) / served;
}

}  // namespace singulate::sim
