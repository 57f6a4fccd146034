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
#include <utility>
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

/// Evidence beside the feature's histograms: counts per label of a quantity in classes split
/// at ascending edges. Without edges there is no such evidence and every ratio is 1.
class EdgeHistogram {
 public:
  /// `name` is the model file's section and `edges_key` the key of its edges; `unit` follows
  /// the range in messages (" m").
  EdgeHistogram(std::string name, std::string edges_key, std::string unit);

  std::vector<double> edges;  ///< ascending, in (0, 1]
  bool empty() const { return edges.empty(); }
  /// Class of a value: the number of edges at or below it.
  int classOf(double value) const;
  /// Counts of one label: (edges + 1) entries once set or added to, empty before.
  const std::vector<double>& counts(PileLabel label) const;
  /// Replaces one label's counts; throws InputError naming "<name>.<label>" when the size is
  /// not edges + 1 or a count is out of range.
  void setCounts(PileLabel label, std::vector<double> counts);
  /// Adds one example of its label (the counts sized to the edges first).
  void add(double value, PileLabel label);
  /// Smoothed P(class | single) / P(class | multiple); 1 without edges.
  double ratio(double value, double smoothing) const;
  /// Adds a problem naming `field` unless the edges are at most 20, ascending and in (0, 1].
  void checkEdges(Problems* problems, const std::string& file, const std::string& field) const;

  const std::string& name() const { return name_; }
  const std::string& edgesKey() const { return edges_key_; }
  const std::string& unit() const { return unit_; }

 private:
  std::string name_, edges_key_, unit_;
  std::array<std::vector<double>, 2> counts_;  // [label] -> counts per class
};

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
  /// the target's top surface, in classes split at `levels.edges` (metres). Without edges
  /// (files without a `levels` section) there is no such evidence.
  EdgeHistogram levels{"levels", "step_edges_m", " m"};
  /// Evidence from inside the unit, taken with every evaluated push: the split gain
  /// (split_evidence.h), the fraction of the unit's before points that a second rigid motion
  /// explains and the best one does not. A single item leaves nothing for a second motion;
  /// parts that moved a few millimetres apart do. Without edges (files without a `split_gain`
  /// section) there is no such evidence.
  EdgeHistogram split_gain{"split_gain", "edges", ""};
  /// levels.ratio at this model's smoothing; 1 without edges.
  double levelsRatio(double step_m) const { return levels.ratio(step_m, smoothing); }
  /// split_gain.ratio at this model's smoothing; 1 without edges.
  double splitGainRatio(double split_gain_fraction) const { return split_gain.ratio(split_gain_fraction, smoothing); }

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
