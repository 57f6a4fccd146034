#pragma once
// Singulation evidence from one push (paper Sec. V-D): the likelihood ratio
//   P(feature | motion class, single item) / P(feature | motion class, multiple items)
// from smoothed histograms of a feature in [0, 1], one pair per motion class (small or
// large motion of the best transform), and its accumulation over the pushes of one
// target as a sum of logs. The feature is the paper's dense score of the best motion,
// the same score at the tight radius (EvidenceFeature::kTightScore), or the single-motion
// score (EvidenceFeature::kSingleMotion), which also counts what a second motion explains
// (split_evidence.h) and spreads the few per cent a single item leaves unexplained over
// the bins. Two optional histograms add evidence beside the feature: the target's top-surface
// step, once per target (levels), and the split gain, with every push (split_gain).

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "common/error.h"

namespace singulate::perception {

enum class MotionClass { kSmall, kLarge };
/// What the histograms count (YAML key `feature`).
enum class EvidenceFeature {
  kDenseScore,    ///< `dense_score`: the best motion's dense score (paper Sec. V-D)
  /// `single_motion`: 1 - min(u / unexplained_scale, 1), where u = (1 - dense score) + split
  /// gain is the fraction of the unit one rigid motion leaves unexplained. Single items'
  /// dense scores sit in [0.94, 1]: on the dense score one bin of ten holds most of both labels.
  kSingleMotion,
  /// `tight_score`: the best motion's dense score at the tight radius (3 mm, split_evidence.h).
  /// A single item's surface comes back within the sensor's noise; one compromise motion over
  /// parts that moved a few millimetres apart leaves them outside 3 mm but inside the 6 mm of
  /// the dense score, so the two labels spread over several bins instead of sharing the top one.
  kTightScore,
};

/// What one push's evaluation gives the feature (PushEvaluation's best motion).
struct PushScores {
  double dense_score = 0.0;  ///< at the dense check's match radius
  double tight_score = 0.0;  ///< at the split evidence's tight radius
  double split_gain = 0.0;   ///< before points a second motion explains and the best does not
};
/// Histogram counts per label.
enum class PileLabel { kSingle, kMultiple };

class LikelihoodModel {
 public:
  /// An empty model (all counts zero: every ratio is 1) with `bins` bins on [0, 1].
  explicit LikelihoodModel(int bins = 10);

  double split_translation_m = 0.02;  ///< motions with translation at or above this are large
  double split_rotation_deg = 10.0;   ///< ... or with rotation at or above this
  double smoothing = 1.0;             ///< additive (Laplace) pseudo-count per bin
  /// The feature; a file without the key holds the paper's dense-score histograms.
  EvidenceFeature feature = EvidenceFeature::kDenseScore;
  double unexplained_scale = 0.1;     ///< kSingleMotion: the unexplained fraction that maps to 0

  /// The feature of one push.
  double featureValue(const PushScores& scores) const;

  int bins() const { return bins_; }
  /// Bin of a dense score in [0, 1] (clamped).
  int bin(double score) const;
  MotionClass classify(double translation_m, double rotation_deg) const;

  /// Counts of one histogram, (bins) entries.
  const std::vector<double>& counts(MotionClass motion, PileLabel label) const;
  /// Replaces one histogram; throws InputError when the size is not bins() or a count is negative.
  void setCounts(MotionClass motion, PileLabel label, std::vector<double> counts);
  /// Adds one training example.
  void addExample(double score, MotionClass motion, PileLabel label);

  /// Smoothed P(score bin | motion, label); sums to 1 over the bins.
  double probability(double score, MotionClass motion, PileLabel label) const;
  /// The per-push likelihood ratio single / multiple.
  double ratio(double score, MotionClass motion) const;

  /// Evidence beyond motion, taken once per target (surface_levels.h): the height step in
  /// the target's top surface, in classes split at these edges (ascending, metres). Empty:
  /// no such evidence (files without a `levels` section), every levels ratio is 1.
  std::vector<double> levels_step_edges_m;
  /// Class of a step: the number of edges at or below it.
  int levelsClass(double step_m) const;
  /// Counts of the levels histogram of one label, (edges + 1) entries.
  const std::vector<double>& levelsCounts(PileLabel label) const;
  /// Replaces one levels histogram; throws InputError when the size is not edges + 1 or a count is negative.
  void setLevelsCounts(PileLabel label, std::vector<double> counts);
  /// Adds one target's step to the levels histogram of its label (sized to the edges first).
  void addLevelsExample(double step_m, PileLabel label);
  /// Smoothed P(step class | single) / P(step class | multiple); 1 without edges.
  double levelsRatio(double step_m) const;

  /// Evidence from inside the unit, taken with every evaluated push: the split gain
  /// (split_evidence.h), the fraction of the unit's before points that a second rigid motion
  /// explains and the best one does not, in classes split at these edges (ascending). A single
  /// item leaves nothing for a second motion; parts that moved a few millimetres apart do.
  /// Empty: no such evidence (files without a `split_gain` section), every split ratio is 1.
  std::vector<double> split_gain_edges;
  /// Class of a split gain: the number of edges at or below it.
  int splitGainClass(double split_gain) const;
  /// Counts of the split-gain histogram of one label, (edges + 1) entries.
  const std::vector<double>& splitGainCounts(PileLabel label) const;
  /// Replaces one split-gain histogram; throws InputError when the size is not edges + 1 or a count is negative.
  void setSplitGainCounts(PileLabel label, std::vector<double> counts);
  /// Adds one push's split gain to the histogram of its label (sized to the edges first).
  void addSplitGainExample(double split_gain, PileLabel label);
  /// Smoothed P(split class | single) / P(split class | multiple); 1 without edges.
  double splitGainRatio(double split_gain) const;

  /// One evaluated push's evidence: ratio(featureValue(scores), motion) times splitGainRatio.
  double pushRatio(const PushScores& scores, MotionClass motion) const;

  /// Appends a problem for each invalid field.
  void validate(Problems* problems, const std::string& file) const;
  /// YAML text of the model; byte-identical for identical models. `header` is written as leading comments.
  std::string toYaml(const std::string& header = "") const;
  /// Parses a model (strict keys); throws InputError naming `source` and the field.
  static LikelihoodModel fromYaml(const std::string& text, const std::string& source);
  static LikelihoodModel load(const std::string& path);
  /// Writes toYaml() to path; throws InputError when it cannot.
  void save(const std::string& path, const std::string& header = "") const;

 private:
  int bins_;
  // [motion][label] -> counts
  std::array<std::array<std::vector<double>, 2>, 2> counts_;
  // [label] -> counts per step class
  std::array<std::vector<double>, 2> levels_counts_;
  // [label] -> counts per split-gain class
  std::array<std::vector<double>, 2> split_gain_counts_;
};

/// Evidence accumulated for one target: the product of per-push ratios (the first one with
/// the target's levels ratio), kept as a sum of logs so long sequences neither overflow nor
/// underflow.
class LikelihoodAccumulator {
 public:
  /// Multiplies in one push's ratio; throws InputError when ratio is not positive and finite.
  void add(double ratio);
  /// Forgets the target (after a topology change or a new target).
  void reset();
  double logRatio() const { return log_sum_; }
  double ratio() const;
  int numPushes() const { return num_pushes_; }

 private:
  double log_sum_ = 0.0;
  int num_pushes_ = 0;
};

std::string toString(MotionClass motion);
std::string toString(EvidenceFeature feature);
/// Parses `dense_score`, `tight_score` or `single_motion`; nullopt for anything else.
std::optional<EvidenceFeature> parseEvidenceFeature(const std::string& text);

}  // namespace singulate::perception
