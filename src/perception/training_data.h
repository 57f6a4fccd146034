#pragma once
// Labelled training pushes for the likelihood model (paper Sec. V-D, V-E): the rows of a
// training set's pushes.csv, fitting the histogram model from them, and the accumulated
// likelihood ratio of each sequence after its first 1, 2, ... evaluated pushes (for ROC
// curves). The simulator's sequence generator (sim/training/) writes the rows; nothing
// here knows how they were made.
//
// pushes.csv, one row per executed push, columns in this order:
//   sequence      index of the sequence in the training set (0-based)
//   segment       0-based run of pushes on one target unit within the sequence: a
//                 topology change ends a run (the core resets its evidence there too)
//                 and the sequence goes on with the next segment on a unit left over
//   label         ground truth of the segment's target unit: single | multiple
//   items         number of items in the target unit when the segment began
//   item_types    the items' type names joined by '+'
//   push          1-based index of the push within the sequence
//   outcome       evaluated | topology_change | no_motion | no_transform. A multi-item pile
//                 that ground truth shows separated is topology_change whatever perception said.
//   perceived     the outcome perception reported (evaluatePush)
//   true_units    spatial units of the after frame that hold items of the pile (ground truth)
//   translation_m displacement of the target's centroid under the best transform, metres
//   rotation_deg  rotation angle of the best transform, degrees
//   score         dense score of the best transform in [0, 1]
//   motion_class  small | large (the generating model's split)
//   tight_score   the best transform's dense score at the tight radius (split_evidence.h)
//   split_gain    before points a second motion explains and the best does not, fraction
//   levels_step_m height step in the target's top surface before the push (surface_levels.h), m
// Files written before the last columns existed (13 or 15 columns) are read with them 0.
// Numbers are 0 when outcome has no transform. Only outcome == evaluated rows enter the
// histograms; topology changes are recorded but kept out.

#include <array>
#include <string>
#include <vector>

#include "perception/likelihood_model.h"

namespace singulate::perception {

struct TrainingPush {
  int sequence = 0;
  int segment = 0;
  PileLabel label = PileLabel::kSingle;
  int items = 1;
  std::string item_types;
  int push = 1;
  std::string outcome = "evaluated";
  std::string perceived = "evaluated";
  int true_units = 1;
  double translation_m = 0.0;
  double rotation_deg = 0.0;
  double score = 0.0;
  std::string motion_class = "small";
  double tight_score = 0.0;
  double split_gain = 0.0;
  double levels_step_m = 0.0;

  /// What the model's feature is computed from.
  PushScores scores() const { return {score, tight_score, split_gain}; }
  /// Whether the row enters the histograms and the accumulated ratios.
  bool evaluated() const { return outcome == "evaluated"; }
};

/// The CSV header line (no newline).
std::string trainingCsvHeader();
/// One CSV line (no newline); numbers with fixed precision so equal inputs give equal bytes.
std::string toCsvLine(const TrainingPush& push);
/// Parses pushes.csv text. Throws InputError naming `source`, the line and the field
/// (wrong header, missing or extra columns, a number or label that does not parse).
std::vector<TrainingPush> parseTrainingCsv(const std::string& text, const std::string& source);
/// Reads and parses a pushes.csv file; throws InputError when it cannot be read.
std::vector<TrainingPush> loadTrainingCsv(const std::string& path);

std::string toString(PileLabel label);

/// What went into a fitted model.
struct FitCounts {
  /// Examples per [motion class][label] (MotionClass, PileLabel order).
  std::array<std::array<int, 2>, 2> used{};
  std::array<int, 2> levels_used{};  ///< segments in the levels histograms, per PileLabel
  int topology_change = 0;  ///< rows kept out: topology change
  int no_motion = 0;        ///< rows kept out: nothing moved
  int no_transform = 0;     ///< rows kept out: no candidate motion
};

/// Fits the histogram model: every evaluated row adds its feature (the prototype's, from
/// the row's scores) to the histogram of its label and of the motion class the model's
/// split gives its translation and rotation. When the prototype has levels step edges, the
/// first evaluated row of each (sequence, segment) adds its levels step to the levels
/// histogram of its label: the loop takes that evidence once per target. When it has split-gain
/// edges, every evaluated row adds its split gain to the split-gain histogram of its label.
/// `prototype` supplies the feature, bins, split, smoothing, levels and split-gain edges (its
/// counts are ignored).
LikelihoodModel fitLikelihood(const std::vector<TrainingPush>& pushes, const LikelihoodModel& prototype,
                              FitCounts* counts = nullptr);

/// How well a model fits rows it was not fitted on (another seed's): the mean, over the evaluated
/// rows, of the log of the model's density at the row's score for its own label and motion class
/// (bin probability times the bin count, so models with different bins compare). Higher is better;
/// NaN when no row is evaluated.
double meanLogLikelihood(const std::vector<TrainingPush>& pushes, const LikelihoodModel& model);

/// How often one push's own evidence points the right way: per label, the evaluated pushes
/// and those whose per-push ratio under the model is above 1 (evidence for "single").
struct PushEvidenceRates {
  std::array<int, 2> evaluated{};       ///< per PileLabel
  std::array<int, 2> ratio_above_one{};  ///< per PileLabel
  /// ratio_above_one / evaluated of a label; NaN when it has no evaluated push.
  double fractionAboveOne(PileLabel label) const;
};
PushEvidenceRates pushEvidenceRates(const std::vector<TrainingPush>& pushes, const LikelihoodModel& model);

/// The evidence one segment (a run of pushes on one target) gives under a model.
struct SequenceEvidence {
  int sequence = 0;
  int segment = 0;
  PileLabel label = PileLabel::kSingle;
  /// log of the accumulated ratio after the first k + 1 evaluated pushes, in push order.
  std::vector<double> log_ratio_after;
};

/// One entry per (sequence, segment), in order of first appearance, with its accumulated
/// log ratios under `model`; the first evaluated push also brings in the levels ratio, as in
/// the loop (perception::accumulate). Throws InputError when a segment's rows disagree on the label.
std::vector<SequenceEvidence> accumulateSequences(const std::vector<TrainingPush>& pushes,
                                                  const LikelihoodModel& model);

}  // namespace singulate::perception
