#include "perception/roc.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/error.h"

namespace singulate::perception {
namespace {

void checkScores(const std::vector<double>& positives, const std::vector<double>& negatives) {
  Problems problems;
  problems.check(!positives.empty(), "<call>", "positives", "an ROC curve needs at least one positive example");
  problems.check(!negatives.empty(), "<call>", "negatives", "an ROC curve needs at least one negative example");
  for (const auto* scores : {&positives, &negatives}) {
    for (std::size_t i = 0; i < scores->size(); ++i) {
      if (std::isnan((*scores)[i])) {
        problems.add("<call>", fmt::format("{}[{}]", scores == &positives ? "positives" : "negatives", i),
                     "score is NaN");
      }
    }
  }
  problems.throwIfAny();
}

// Examples with score >= threshold.
std::size_t countAtLeast(const std::vector<double>& scores, double threshold) {
  return static_cast<std::size_t>(std::count_if(scores.begin(), scores.end(), [&](double s) { return s >= threshold; }));
}

}  // namespace

std::vector<RocPoint> rocCurve(const std::vector<double>& positives, const std::vector<double>& negatives) {
  checkScores(positives, negatives);
  // Every distinct score is a threshold, from the highest down.
  std::vector<double> thresholds = positives;
  thresholds.insert(thresholds.end(), negatives.begin(), negatives.end());
  std::sort(thresholds.begin(), thresholds.end(), std::greater<>());
  thresholds.erase(std::unique(thresholds.begin(), thresholds.end()), thresholds.end());

  // Walk down the merged sorted lists, counting what each threshold admits.
  std::vector<double> p = positives, n = negatives;
  std::sort(p.begin(), p.end(), std::greater<>());
  std::sort(n.begin(), n.end(), std::greater<>());
  const double np = static_cast<double>(p.size()), nn = static_cast<double>(n.size());
  std::vector<RocPoint> curve;
  curve.push_back({std::numeric_limits<double>::infinity(), 0.0, 0.0});
  std::size_t ip = 0, in = 0;
  for (double t : thresholds) {
    while (ip < p.size() && p[ip] >= t) ++ip;
    while (in < n.size() && n[in] >= t) ++in;
    curve.push_back({t, static_cast<double>(ip) / np, static_cast<double>(in) / nn});
  }
  return curve;
}

RocPoint rocPoint(const std::vector<double>& positives, const std::vector<double>& negatives, double threshold) {
  checkScores(positives, negatives);
  return {threshold, static_cast<double>(countAtLeast(positives, threshold)) / static_cast<double>(positives.size()),
          static_cast<double>(countAtLeast(negatives, threshold)) / static_cast<double>(negatives.size())};
}

double rocAuc(const std::vector<double>& positives, const std::vector<double>& negatives) {
  const std::vector<RocPoint> curve = rocCurve(positives, negatives);
  double area = 0.0;
  for (std::size_t i = 1; i < curve.size(); ++i) {
    area += (curve[i].fpr - curve[i - 1].fpr) * 0.5 * (curve[i].tpr + curve[i - 1].tpr);
  }
  return area;
}

}  // namespace singulate::perception
