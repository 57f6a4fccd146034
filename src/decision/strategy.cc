#include "decision/strategy.h"

#include <fmt/format.h>

#include <cmath>

namespace singulate::decision {

FixedPushingStrategy::FixedPushingStrategy(int pushes_before_grasp) : pushes_before_grasp_(pushes_before_grasp) {
  if (pushes_before_grasp < 0) {
    throw InputError("<config>", "pushes_before_grasp",
                     fmt::format("must not be negative, got {}", pushes_before_grasp));
  }
}

bool FixedPushingStrategy::confidentOfSingulation(const TargetState& t) const {
  // A new target: K pushes first.
  if (t.grasps_on_target == 0) return t.pushes_on_target >= pushes_before_grasp_;
  // After a grasp that counted nothing: one more push, then grasp again.
  return t.pushes_since_last_grasp >= 1;
}

AdaptiveStrategy::AdaptiveStrategy(double ratio_threshold, int min_pushes)
    : ratio_threshold_(ratio_threshold), log_threshold_(std::log(ratio_threshold)), min_pushes_(min_pushes) {
  if (!(std::isfinite(ratio_threshold) && ratio_threshold > 0)) {
    throw InputError("<config>", "ratio_threshold",
                     fmt::format("must be positive and finite, got {}", ratio_threshold));
  }
  if (min_pushes < 0)
    throw InputError("<config>", "min_pushes_adaptive", fmt::format("must not be negative, got {}", min_pushes));
}

bool AdaptiveStrategy::confidentOfSingulation(const TargetState& t) const {
  // Only right after a push (the updated state of its evaluation), never twice in a row.
  if (t.last_action != ActionKind::kPush) return false;
  if (t.pushes_on_target < min_pushes_) return false;
  // Compared in logs, where the accumulator keeps it (no overflow on long sequences);
  // the 1e-12 slack makes "at least r" hold for a product that equals r exactly
  // (log 2 + log 3 may round below log 6).
  return t.log_ratio >= log_threshold_ - 1e-12;
}

std::unique_ptr<Strategy> makeStrategy(const InteractionConfig& config) {
  if (config.strategy == "grasp-only") return std::make_unique<GraspOnlyStrategy>();
  if (config.strategy == "fixed") return std::make_unique<FixedPushingStrategy>(config.pushes_before_grasp);
  if (config.strategy == "adaptive") {
    return std::make_unique<AdaptiveStrategy>(config.ratio_threshold, config.min_pushes_adaptive);
  }
  throw InputError("<config>", "strategy",
                   fmt::format("expected 'grasp-only', 'fixed' or 'adaptive', got '{}'", config.strategy));
}

}  // namespace singulate::decision
