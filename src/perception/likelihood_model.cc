#include "perception/likelihood_model.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numeric>
#include <optional>

#include "common/file_io.h"
#include "common/yaml_fields.h"

namespace singulate::perception {
namespace {

constexpr const char* kMotionKey[2] = {"small_motion", "large_motion"};
constexpr const char* kLabelKey[2] = {"single", "multiple"};

std::string formatCounts(const std::vector<double>& c) {
  std::string out = "[";
  for (std::size_t i = 0; i < c.size(); ++i) out += fmt::format("{}{}", i ? ", " : "", c[i]);
  return out + "]";
}

// Smoothed probability of entry k of a histogram with `entries` entries (counts may be shorter: zeros).
double smoothedProbability(const std::vector<double>& counts, std::size_t k, std::size_t entries, double smoothing) {
  const double total = std::accumulate(counts.begin(), counts.end(), 0.0);
  return ((k < counts.size() ? counts[k] : 0.0) + smoothing) / (total + smoothing * static_cast<double>(entries));
}

// Throws InputError naming `field` unless `counts` has `size` entries (`size_name` says why), none negative.
// Counts are numbers of training pushes: a billion is far beyond any training set, and
// sums of counts near the double range would lose the smoothing and give ratios of 0.
constexpr double kMaxCount = 1e9;
constexpr double kMinSmoothing = 1e-6;

void checkCounts(const std::vector<double>& counts, std::size_t size, const std::string& size_name,
                 const std::string& field) {
  if (counts.size() != size) {
    throw InputError("<memory>", field, fmt::format("expected {} counts ({}), got {}", size, size_name, counts.size()));
  }
  for (double c : counts) {
    if (!(c >= 0 && c <= kMaxCount)) {
      throw InputError("<memory>", field, fmt::format("counts must be in [0, {}], got {}", kMaxCount, c));
    }
  }
}

// One histogram `key` of `parent`: present, `size` long, none negative; otherwise a problem and nullopt.
std::optional<std::vector<double>> readCounts(YamlFields& parent, const char* key, std::size_t size,
                                              const std::string& size_name, Problems* problems, const std::string& source) {
  const std::string field = parent.fieldPath(key);
  if (!parent.has(key)) {
    problems->add(source, field, "missing histogram counts");
    return std::nullopt;
  }
  std::vector<double> c;
  parent.read(key, &c);
  if (c.size() != size) {
    problems->add(source, field, fmt::format("expected {} counts ({}), got {}", size, size_name, c.size()));
    return std::nullopt;
  }
  if (std::any_of(c.begin(), c.end(), [](double v) { return !(v >= 0 && v <= kMaxCount); })) {
    problems->add(source, field, fmt::format("counts must be in [0, {}], got {}", kMaxCount, c));
    return std::nullopt;
  }
  return c;
}

// The section: its edges and one count list per label (zeros where nothing was counted).
std::string edgeHistogramYaml(const EdgeHistogram& h) {
  std::string out = fmt::format("{}:\n  {}: {}\n", h.name(), h.edgesKey(), formatCounts(h.edges));
  for (int l = 0; l < 2; ++l) {
    std::vector<double> c = h.counts(static_cast<PileLabel>(l));
    c.resize(h.edges.size() + 1, 0.0);
    out += fmt::format("  {}: {}\n", kLabelKey[l], formatCounts(c));
  }
  return out;
}

void readEdgeHistogram(YamlFields& parent, EdgeHistogram* h, Problems* problems, const std::string& source) {
  if (!parent.has(h->name().c_str())) return;
  YamlFields section = parent.child(h->name().c_str());
  section.read(h->edgesKey().c_str(), &h->edges);
  for (int l = 0; l < 2; ++l) {
    if (auto c = readCounts(section, kLabelKey[l], h->edges.size() + 1, h->edgesKey() + " + 1", problems, source)) {
      h->setCounts(static_cast<PileLabel>(l), std::move(*c));
    }
  }
  section.finish();
}

}  // namespace

LikelihoodModel::LikelihoodModel(int bins) : bins_(std::max(bins, 1)) {
  for (auto& m : counts_)
    for (auto& l : m) l.assign(static_cast<std::size_t>(bins_), 0.0);
}

int LikelihoodModel::bin(double score) const {
  const int b = static_cast<int>(std::floor(std::clamp(score, 0.0, 1.0) * bins_));
  return std::min(b, bins_ - 1);
}

double LikelihoodModel::featureValue(const PushScores& scores) const {
  switch (feature) {
    case EvidenceFeature::kDenseScore:
      return scores.dense_score;
    case EvidenceFeature::kTightScore:
      return scores.tight_score;
    case EvidenceFeature::kSingleMotion:
      break;
  }
  const double unexplained = std::clamp(1.0 - scores.dense_score + scores.split_gain, 0.0, 1.0);
  return 1.0 - std::min(unexplained / unexplained_scale, 1.0);
}

MotionClass LikelihoodModel::classify(double translation_m, double rotation_deg) const {
  return translation_m >= split_translation_m || rotation_deg >= split_rotation_deg ? MotionClass::kLarge
                                                                                     : MotionClass::kSmall;
}

const std::vector<double>& LikelihoodModel::counts(MotionClass motion, PileLabel label) const {
  return counts_[static_cast<std::size_t>(motion)][static_cast<std::size_t>(label)];
}

void LikelihoodModel::setCounts(MotionClass motion, PileLabel label, std::vector<double> counts) {
  checkCounts(counts, static_cast<std::size_t>(bins_), "score_bins",
              fmt::format("{}.{}", kMotionKey[static_cast<int>(motion)], kLabelKey[static_cast<int>(label)]));
  counts_[static_cast<std::size_t>(motion)][static_cast<std::size_t>(label)] = std::move(counts);
}

void LikelihoodModel::addExample(double score, MotionClass motion, PileLabel label) {
  counts_[static_cast<std::size_t>(motion)][static_cast<std::size_t>(label)][static_cast<std::size_t>(bin(score))] += 1.0;
}

double LikelihoodModel::probability(double score, MotionClass motion, PileLabel label) const {
  return smoothedProbability(counts(motion, label), static_cast<std::size_t>(bin(score)), static_cast<std::size_t>(bins_),
                             smoothing);
}

double LikelihoodModel::ratio(double score, MotionClass motion) const {
  return probability(score, motion, PileLabel::kSingle) / probability(score, motion, PileLabel::kMultiple);
}

EdgeHistogram::EdgeHistogram(std::string name, std::string edges_key, std::string unit)
    : name_(std::move(name)), edges_key_(std::move(edges_key)), unit_(std::move(unit)) {}

int EdgeHistogram::classOf(double value) const {
  return static_cast<int>(std::upper_bound(edges.begin(), edges.end(), value) - edges.begin());
}

const std::vector<double>& EdgeHistogram::counts(PileLabel label) const {
  return counts_[static_cast<std::size_t>(label)];
}

void EdgeHistogram::setCounts(PileLabel label, std::vector<double> counts) {
  checkCounts(counts, edges.size() + 1, edges_key_ + " + 1",
              fmt::format("{}.{}", name_, kLabelKey[static_cast<int>(label)]));
  counts_[static_cast<std::size_t>(label)] = std::move(counts);
}

void EdgeHistogram::add(double value, PileLabel label) {
  std::vector<double>& c = counts_[static_cast<std::size_t>(label)];
  c.resize(edges.size() + 1, 0.0);
  c[static_cast<std::size_t>(classOf(value))] += 1.0;
}

double EdgeHistogram::ratio(double value, double smoothing) const {
  if (edges.empty()) return 1.0;
  const std::size_t classes = edges.size() + 1;
  const auto k = static_cast<std::size_t>(classOf(value));
  return smoothedProbability(counts(PileLabel::kSingle), k, classes, smoothing) /
         smoothedProbability(counts(PileLabel::kMultiple), k, classes, smoothing);
}

void EdgeHistogram::checkEdges(Problems* p, const std::string& file, const std::string& field) const {
  p->check(edges.size() <= 20, file, field, fmt::format("at most 20 edges, got {}", edges.size()));
  for (std::size_t i = 0; i < edges.size(); ++i) {
    const double e = edges[i];
    if (!(e > 0 && e <= 1 && (i == 0 || e > edges[i - 1]))) {
      p->add(file, field, fmt::format("must be ascending in (0, 1]{}, got {}", unit_, edges));
      return;
    }
  }
}

double LikelihoodModel::pushRatio(const PushScores& scores, MotionClass motion) const {
  return ratio(featureValue(scores), motion) * splitGainRatio(scores.split_gain);
}

void LikelihoodModel::validate(Problems* p, const std::string& file) const {
  p->check(split_translation_m > 0 && split_translation_m <= 1, file, "motion_split.translation_m",
           fmt::format("must be in (0, 1] m, got {}", split_translation_m));
  p->check(split_rotation_deg > 0 && split_rotation_deg <= 180, file, "motion_split.rotation_deg",
           fmt::format("must be in (0, 180] degrees, got {}", split_rotation_deg));
  // At least 1e-6 of a push per bin: with counts up to kMaxCount every histogram's ratio stays
  // within 1e18 either way (1e12 pushes at most in 1000 bins), so a push's product of ratios is finite.
  p->check(smoothing >= kMinSmoothing && smoothing <= kMaxCount, file, "smoothing",
           fmt::format("must be in [{}, {}] (a zero count would give a zero or infinite ratio), got {}", kMinSmoothing,
                       kMaxCount, smoothing));
  p->check(unexplained_scale > 0 && unexplained_scale <= 1, file, "unexplained_scale",
           fmt::format("must be in (0, 1], got {}", unexplained_scale));
  for (const EdgeHistogram* h : {&levels, &split_gain}) h->checkEdges(p, file, h->name() + "." + h->edgesKey());
}

std::string LikelihoodModel::toYaml(const std::string& header) const {
  std::string out;
  if (!header.empty()) {
    std::size_t start = 0;
    while (start <= header.size()) {
      const std::size_t end = header.find('\n', start);
      const std::string line = header.substr(start, end == std::string::npos ? std::string::npos : end - start);
      out += line.empty() ? "#\n" : "# " + line + "\n";
      if (end == std::string::npos) break;
      start = end + 1;
    }
  }
  if (feature == EvidenceFeature::kSingleMotion) {
    out += fmt::format("feature: {}\nunexplained_scale: {}\n", toString(feature), unexplained_scale);
  } else if (feature != EvidenceFeature::kDenseScore) {
    out += fmt::format("feature: {}\n", toString(feature));
  }
  out += fmt::format("score_bins: {}\nsmoothing: {}\nmotion_split:\n  translation_m: {}\n  rotation_deg: {}\n", bins_,
                     smoothing, split_translation_m, split_rotation_deg);
  for (int m = 0; m < 2; ++m) {
    out += fmt::format("{}:\n", kMotionKey[m]);
    for (int l = 0; l < 2; ++l) {
      out += fmt::format("  {}: {}\n", kLabelKey[l], formatCounts(counts_[static_cast<std::size_t>(m)][static_cast<std::size_t>(l)]));
    }
  }
  for (const EdgeHistogram* h : {&levels, &split_gain}) {
    if (!h->empty()) out += edgeHistogramYaml(*h);
  }
  return out;
}

LikelihoodModel LikelihoodModel::fromYaml(const std::string& text, const std::string& source) {
  const YAML::Node root = parseYaml(text, source);
  Problems problems;
  YamlFields y(root, source, "", &problems);
  int bins = 10;
  y.read("score_bins", &bins);
  if (bins < 1 || bins > 1000) {
    problems.add(source, "score_bins", fmt::format("must be in [1, 1000], got {}", bins));
    bins = 10;
  }
  LikelihoodModel model(bins);
  std::string feature;
  y.read("feature", &feature);
  if (!feature.empty()) {
    if (const auto f = parseEvidenceFeature(feature)) {
      model.feature = *f;
    } else {
      problems.add(source, "feature",
                   fmt::format("expected 'dense_score', 'tight_score' or 'single_motion', got '{}'", feature));
    }
  }
  y.read("unexplained_scale", &model.unexplained_scale);
  y.read("smoothing", &model.smoothing);
  YamlFields split = y.child("motion_split");
  split.read("translation_m", &model.split_translation_m);
  split.read("rotation_deg", &model.split_rotation_deg);
  split.finish();
  for (int m = 0; m < 2; ++m) {
    YamlFields motion = y.child(kMotionKey[m]);
    for (int l = 0; l < 2; ++l) {
      if (auto c = readCounts(motion, kLabelKey[l], static_cast<std::size_t>(bins), "score_bins", &problems, source)) {
        model.counts_[static_cast<std::size_t>(m)][static_cast<std::size_t>(l)] = std::move(*c);
      }
    }
    motion.finish();
  }
  readEdgeHistogram(y, &model.levels, &problems, source);
  readEdgeHistogram(y, &model.split_gain, &problems, source);
  y.finish();
  model.validate(&problems, source);
  problems.throwIfAny();
  return model;
}

LikelihoodModel LikelihoodModel::load(const std::string& path) {
  return fromYaml(readInputFile(path, "likelihood model file"), path);
}

void LikelihoodModel::save(const std::string& path, const std::string& header) const {
  std::ofstream out(path, std::ios::binary);
  out << toYaml(header);
  if (!out) throw InputError(path, "", "cannot write likelihood model file");
}

void LikelihoodAccumulator::add(double ratio) {
  if (!(ratio > 0) || !std::isfinite(ratio)) {
    throw InputError("<memory>", "ratio", fmt::format("a likelihood ratio must be positive and finite, got {}", ratio));
  }
  log_sum_ += std::log(ratio);
  ++num_pushes_;
}

void LikelihoodAccumulator::reset() {
  log_sum_ = 0.0;
  num_pushes_ = 0;
}

double LikelihoodAccumulator::ratio() const { return std::exp(log_sum_); }

std::string toString(MotionClass motion) { return motion == MotionClass::kSmall ? "small" : "large"; }

std::string toString(EvidenceFeature feature) {
  switch (feature) {
    case EvidenceFeature::kDenseScore:
      return "dense_score";
    case EvidenceFeature::kTightScore:
      return "tight_score";
    case EvidenceFeature::kSingleMotion:
      break;
  }
  return "single_motion";
}

std::optional<EvidenceFeature> parseEvidenceFeature(const std::string& text) {
  if (text == "dense_score") return EvidenceFeature::kDenseScore;
  if (text == "tight_score") return EvidenceFeature::kTightScore;
  if (text == "single_motion") return EvidenceFeature::kSingleMotion;
  return std::nullopt;
}

}  // namespace singulate::perception
