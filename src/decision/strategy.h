#pragma once
// The three singulation strategies of the paper (Sec. VI-A), as the one decision
// that differs between them: ConfidentOfSingulation, i.e. whether the next action
// on the target is the complete action (grasp) or the test action (push). The
// rest of the Fig. 3 loop is shared (PileInteraction).

#include <memory>
#include <string>

#include "decision/action_history.h"
#include "decision/episode_config.h"

namespace singulate::decision {

class Strategy {
 public:
  virtual ~Strategy() = default;
  /// The config name: "grasp-only", "fixed" or "adaptive".
  virtual std::string name() const = 0;
  /// True when the target should be grasped now, false when it should be pushed.
  virtual bool confidentOfSingulation(const TargetState& target) const = 0;
  /// Whether the last target may be tested again at all (ContinueTestingLastTarget).
  /// False means SelectTarget always returns the smallest unit.
  virtual bool continuesTesting() const { return true; }
  /// Whether the strategy grasps on accumulated evidence (the adaptive one), so that a target
  /// that never reaches it may be grasped once at the push cap (grasp_at_push_cap).
  virtual bool decidesOnEvidence() const { return false; }
};

/// Strategy 1: always grasp, always the smallest unit.
class GraspOnlyStrategy final : public Strategy {
 public:
  std::string name() const override { return "grasp-only"; }
  bool confidentOfSingulation(const TargetState&) const override { return true; }
  bool continuesTesting() const override { return false; }
};

/// Strategy 2: K pushes on a new target before its first grasp; after a grasp that
/// counted nothing (the target is still there), one more push before the next grasp.
class FixedPushingStrategy final : public Strategy {
 public:
  explicit FixedPushingStrategy(int pushes_before_grasp);
  std::string name() const override { return "fixed"; }
  bool confidentOfSingulation(const TargetState& target) const override;
  int pushesBeforeGrasp() const { return pushes_before_grasp_; }

 private:
  int pushes_before_grasp_;
};

/// Strategy 3: grasp when the last action on the target was a push, the target has
/// had at least min_pushes pushes, and its accumulated likelihood ratio is at least r.
class AdaptiveStrategy final : public Strategy {
 public:
  AdaptiveStrategy(double ratio_threshold, int min_pushes);
  std::string name() const override { return "adaptive"; }
  bool confidentOfSingulation(const TargetState& target) const override;
  bool decidesOnEvidence() const override { return true; }
  double ratioThreshold() const { return ratio_threshold_; }

 private:
  double ratio_threshold_;
  double log_threshold_;
  int min_pushes_;
};

/// The strategy the config names. Throws InputError naming `strategy` for an unknown name.
std::unique_ptr<Strategy> makeStrategy(const InteractionConfig& config);

}  // namespace singulate::decision
