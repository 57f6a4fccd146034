#include "perception/split_evidence.h"

#include <fmt/format.h>

#include "common/yaml_fields.h"

namespace singulate::perception {
namespace {

// The before points with mask 0, as a unit (points and colours; no pixels).
SpatialUnit unmatchedPart(const SpatialUnit& unit, const std::vector<std::uint8_t>& matched) {
  SpatialUnit part;
  int n = 0;
  for (std::uint8_t m : matched) n += m == 0;
  part.points_B.resize(n, 3);
  part.colors_rgb.resize(n, 3);
  int k = 0;
  for (int i = 0; i < unit.size(); ++i) {
    if (matched[static_cast<std::size_t>(i)]) continue;
    part.points_B.row(k) = unit.points_B.row(i);
    part.colors_rgb.row(k) = unit.colors_rgb.row(i);
    ++k;
  }
  if (n > 0) part.centroid_B = part.points_B.colwise().mean().transpose();
  return part;
}

// Fraction of all before points matched by `motion` among those `best_matched` misses.
double gainOf(const DenseChecker& checker, const Eigen::Isometry3d& motion, const std::vector<std::uint8_t>& best_matched) {
  const std::vector<std::uint8_t> m = checker.matched(motion);
  int gain = 0;
  for (std::size_t i = 0; i < m.size(); ++i) gain += m[i] && !best_matched[i];
  return m.empty() ? 0.0 : static_cast<double>(gain) / static_cast<double>(m.size());
}

}  // namespace

void SplitEvidenceConfig::validate(Problems* p, const std::string& file, const std::string& path) const {
  ProblemScope s(p, file, path);
  s.check(tight_radius > 0 && tight_radius <= 0.1, "tight_radius",
          fmt::format("must be in (0, 0.1], got {}", tight_radius));
  s.check(min_residual_points >= 3 && min_residual_points <= 1000000, "min_residual_points",
          fmt::format("must be in [3, 1000000], got {}", min_residual_points));
}

SplitEvidence splitEvidence(const SpatialUnit& before, const SpatialUnit& after, const DenseChecker& checker,
                            const Eigen::Isometry3d& best, const std::vector<RigidCandidate>& others,
                            const MotionRefinementConfig& refinement, const SplitEvidenceConfig& config) {
  SplitEvidence e;
  e.second_motion_B = best;
  e.tight_score = checker.score(best, config.tight_radius);
  const std::vector<std::uint8_t> best_matched = checker.matched(best);
  for (std::uint8_t m : best_matched) e.residual_points += m == 0;
  if (e.residual_points < config.min_residual_points) return e;
  for (const RigidCandidate& c : others) {
    const double gain = gainOf(checker, c.motion_B, best_matched);
    if (gain > e.split_gain) {
      e.split_gain = gain;
      e.second_motion_B = c.motion_B;
    }
  }
  // ICP of what the best motion misses, from the best motion: a part that moved a little
  // differently lies within ICP's reach of where the best motion puts it.
  const MotionRefiner residual(unmatchedPart(before, best_matched), after, refinement);
  const Eigen::Isometry3d second = residual.refine(best);
  const double gain = gainOf(checker, second, best_matched);
  if (gain > e.split_gain) {
    e.split_gain = gain;
    e.second_motion_B = second;
  }
  return e;
}

}  // namespace singulate::perception
