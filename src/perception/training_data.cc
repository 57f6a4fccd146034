#include "perception/training_data.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "common/error.h"
#include "common/file_io.h"

namespace singulate::perception {
namespace {

constexpr std::array<const char*, 16> kColumns = {
    "sequence",   "segment",    "label",        "items",        "item_types", "push",
    "outcome",    "perceived",  "true_units",   "translation_m", "rotation_deg", "score",
    "motion_class", "tight_score", "split_gain", "levels_step_m"};
// Headers of files written before the last columns existed: their first columns.
constexpr std::array<std::size_t, 2> kOldColumnCounts = {13, 15};

const std::vector<std::string>& outcomeNames() {
  static const std::vector<std::string> names = {"evaluated", "topology_change", "no_motion", "no_transform"};
  return names;
}

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return fields;
}

// Parses one field of a row; errors name the file, the line and the column.
class RowReader {
 public:
  RowReader(const std::string& source, int line, const std::vector<std::string>& fields)
      : source_(source), line_(line), fields_(fields) {}

  [[noreturn]] void fail(std::size_t column, const std::string& message) const {
    throw InputError(source_, fmt::format("line {}, column {}", line_, kColumns[column]), message);
  }
  const std::string& text(std::size_t column) const { return fields_[column]; }
  int integer(std::size_t column, int min) const {
    const std::string& s = fields_[column];
    int v = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || end != s.data() + s.size()) fail(column, fmt::format("expected an integer, got '{}'", s));
    if (v < min) fail(column, fmt::format("must be at least {}, got {}", min, v));
    return v;
  }
  double number(std::size_t column) const {
    const std::string& s = fields_[column];
    double v = 0.0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || end != s.data() + s.size() || !std::isfinite(v)) {
      fail(column, fmt::format("expected a finite number, got '{}'", s));
    }
    return v;
  }
  std::string oneOf(std::size_t column, const std::vector<std::string>& allowed) const {
    const std::string& s = fields_[column];
    for (const std::string& a : allowed) {
      if (s == a) return s;
    }
    fail(column, fmt::format("expected {}, got '{}'", fmt::join(allowed, " | "), s));
  }

 private:
  const std::string& source_;
  int line_;
  const std::vector<std::string>& fields_;
};

}  // namespace

std::string toString(PileLabel label) { return label == PileLabel::kSingle ? "single" : "multiple"; }

std::string trainingCsvHeader() {
  return fmt::format("{}", fmt::join(kColumns, ","));
}

namespace {
std::string headerOf(std::size_t columns) {
  return fmt::format("{}", fmt::join(kColumns.begin(), kColumns.begin() + static_cast<std::ptrdiff_t>(columns), ","));
}
}  // namespace

std::string toCsvLine(const TrainingPush& p) {
  return fmt::format("{},{},{},{},{},{},{},{},{},{:.6f},{:.4f},{:.6f},{},{:.6f},{:.6f},{:.4f}", p.sequence, p.segment,
                     toString(p.label), p.items, p.item_types, p.push, p.outcome, p.perceived, p.true_units,
                     p.translation_m, p.rotation_deg, p.score, p.motion_class, p.tight_score, p.split_gain,
                     p.levels_step_m);
}

std::vector<TrainingPush> parseTrainingCsv(const std::string& text, const std::string& source) {
  std::istringstream in(text);
  std::string line;
  int number = 0;
  std::vector<TrainingPush> rows;
  bool header_seen = false;
  std::size_t columns = kColumns.size();
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (!header_seen) {
      const auto old = std::find_if(kOldColumnCounts.begin(), kOldColumnCounts.end(),
                                    [&](std::size_t n) { return line == headerOf(n); });
      if (old != kOldColumnCounts.end()) {
        columns = *old;
      } else if (line != trainingCsvHeader()) {
        throw InputError(source, fmt::format("line {}", number),
                         fmt::format("expected the header '{}', got '{}'", trainingCsvHeader(), line));
      }
      header_seen = true;
      continue;
    }
    const std::vector<std::string> fields = splitCsv(line);
    if (fields.size() != columns) {
      throw InputError(source, fmt::format("line {}", number),
                       fmt::format("expected {} columns, got {}", columns, fields.size()));
    }
    const RowReader r(source, number, fields);
    TrainingPush p;
    p.sequence = r.integer(0, 0);
    p.segment = r.integer(1, 0);
    p.label = r.oneOf(2, {"single", "multiple"}) == "single" ? PileLabel::kSingle : PileLabel::kMultiple;
    p.items = r.integer(3, 1);
    p.item_types = r.text(4);
    p.push = r.integer(5, 1);
    p.outcome = r.oneOf(6, outcomeNames());
    p.perceived = r.oneOf(7, outcomeNames());
    p.true_units = r.integer(8, 0);
    p.translation_m = r.number(9);
    p.rotation_deg = r.number(10);
    p.score = r.number(11);
    if (p.score < 0.0 || p.score > 1.0) r.fail(11, fmt::format("must be in [0, 1], got {}", p.score));
    p.motion_class = r.oneOf(12, {"small", "large"});
    if (columns >= 15) {
      p.tight_score = r.number(13);
      if (p.tight_score < 0.0 || p.tight_score > 1.0) r.fail(13, fmt::format("must be in [0, 1], got {}", p.tight_score));
      p.split_gain = r.number(14);
      if (p.split_gain < 0.0 || p.split_gain > 1.0) r.fail(14, fmt::format("must be in [0, 1], got {}", p.split_gain));
    }
    if (columns >= 16) {
      p.levels_step_m = r.number(15);
      if (p.levels_step_m < 0.0 || p.levels_step_m > 1.0) {
        r.fail(15, fmt::format("must be in [0, 1] m, got {}", p.levels_step_m));
      }
    }
    if (p.label == PileLabel::kSingle && p.items != 1) r.fail(3, fmt::format("a single pile has 1 item, got {}", p.items));
    if (p.label == PileLabel::kMultiple && p.items < 2) {
      r.fail(3, fmt::format("a multiple pile has at least 2 items, got {}", p.items));
    }
    rows.push_back(std::move(p));
  }
  if (!header_seen) throw InputError(source, "", "empty file: expected the header '" + trainingCsvHeader() + "'");
  return rows;
}

std::vector<TrainingPush> loadTrainingCsv(const std::string& path) {
  return parseTrainingCsv(readInputFile(path, "training pushes file"), path);
}

LikelihoodModel fitLikelihood(const std::vector<TrainingPush>& pushes, const LikelihoodModel& prototype,
                              FitCounts* counts) {
  LikelihoodModel model(prototype.bins());
  model.feature = prototype.feature;
  model.unexplained_scale = prototype.unexplained_scale;
  model.split_translation_m = prototype.split_translation_m;
  model.split_rotation_deg = prototype.split_rotation_deg;
  model.smoothing = prototype.smoothing;
  model.levels.edges = prototype.levels.edges;
  model.split_gain.edges = prototype.split_gain.edges;
  FitCounts c;
  std::set<std::pair<int, int>> segments_seen;
  for (const TrainingPush& p : pushes) {
    if (p.outcome == "topology_change") ++c.topology_change;
    if (p.outcome == "no_motion") ++c.no_motion;
    if (p.outcome == "no_transform") ++c.no_transform;
    if (!p.evaluated()) continue;
    if (!model.levels.empty() && segments_seen.insert({p.sequence, p.segment}).second) {
      model.levels.add(p.levels_step_m, p.label);
      ++c.levels_used[static_cast<std::size_t>(p.label)];
    }
    // The class comes from the model's own split, as at run time (evaluatePush).
    const MotionClass motion = model.classify(p.translation_m, p.rotation_deg);
    model.addExample(model.featureValue(p.scores()), motion, p.label);
    if (!model.split_gain.empty()) model.split_gain.add(p.split_gain, p.label);
    ++c.used[static_cast<std::size_t>(motion)][static_cast<std::size_t>(p.label)];
  }
  if (counts) *counts = c;
  return model;
}

double meanLogLikelihood(const std::vector<TrainingPush>& pushes, const LikelihoodModel& model) {
  double sum = 0.0;
  int n = 0;
  for (const TrainingPush& p : pushes) {
    if (!p.evaluated()) continue;
    const MotionClass motion = model.classify(p.translation_m, p.rotation_deg);
    sum += std::log(model.probability(model.featureValue(p.scores()), motion, p.label) * model.bins());
    ++n;
  }
  return n == 0 ? std::numeric_limits<double>::quiet_NaN() : sum / n;
}

double PushEvidenceRates::fractionAboveOne(PileLabel label) const {
  const auto i = static_cast<std::size_t>(label);
  return evaluated[i] == 0 ? std::numeric_limits<double>::quiet_NaN()
                           : static_cast<double>(ratio_above_one[i]) / evaluated[i];
}

PushEvidenceRates pushEvidenceRates(const std::vector<TrainingPush>& pushes, const LikelihoodModel& model) {
  PushEvidenceRates rates;
  for (const TrainingPush& p : pushes) {
    if (!p.evaluated()) continue;
    const auto i = static_cast<std::size_t>(p.label);
    ++rates.evaluated[i];
    if (model.pushRatio(p.scores(), model.classify(p.translation_m, p.rotation_deg)) > 1.0) ++rates.ratio_above_one[i];
  }
  return rates;
}

std::vector<SequenceEvidence> accumulateSequences(const std::vector<TrainingPush>& pushes,
                                                  const LikelihoodModel& model) {
  std::vector<SequenceEvidence> out;
  std::map<std::pair<int, int>, std::size_t> index;  // (sequence, segment) -> position in out
  std::vector<LikelihoodAccumulator> accumulators;
  for (const TrainingPush& p : pushes) {
    auto [it, fresh] = index.try_emplace({p.sequence, p.segment}, out.size());
    if (fresh) {
      out.push_back({p.sequence, p.segment, p.label, {}});
      accumulators.emplace_back();
    }
    SequenceEvidence& s = out[it->second];
    if (s.label != p.label) {
      throw InputError("<training data>", fmt::format("sequence {} segment {}", p.sequence, p.segment),
                       fmt::format("rows disagree on the label ({} and {})", toString(s.label), toString(p.label)));
    }
    if (!p.evaluated()) continue;
    LikelihoodAccumulator& acc = accumulators[it->second];
    const double levels = acc.numPushes() == 0 ? model.levelsRatio(p.levels_step_m) : 1.0;
    acc.add(levels * model.pushRatio(p.scores(), model.classify(p.translation_m, p.rotation_deg)));
    s.log_ratio_after.push_back(acc.logRatio());
  }
  return out;
}

}  // namespace singulate::perception
