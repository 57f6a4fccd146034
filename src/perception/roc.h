#pragma once
// ROC analysis of a scalar classifier "positive iff score >= threshold" (paper Sec. V-E,
// Fig. 7): the curve over every threshold, the operating point of one threshold, and the
// area under the curve. Scores are any real numbers (the training pipeline uses the log
// of the accumulated likelihood ratio, whose ROC is that of the ratio itself).

#include <vector>

namespace singulate::perception {

/// One point of an ROC curve.
struct RocPoint {
  double threshold = 0.0;  ///< classify positive iff score >= threshold (+inf: nothing is positive)
  double tpr = 0.0;        ///< true positive rate: positives with score >= threshold / positives
  double fpr = 0.0;        ///< false positive rate: negatives with score >= threshold / negatives
};

/// The full ROC curve: a first point at threshold +inf (0, 0), then one point per distinct
/// score in decreasing order, the last at the smallest score (1, 1). Throws InputError
/// when either class is empty or a score is NaN.
std::vector<RocPoint> rocCurve(const std::vector<double>& positives, const std::vector<double>& negatives);

/// The operating point of one threshold. Same contracts as rocCurve.
RocPoint rocPoint(const std::vector<double>& positives, const std::vector<double>& negatives, double threshold);

/// Area under the ROC curve by the trapezoid rule over rocCurve, which equals the
/// probability that a random positive scores above a random negative, ties counting
/// one half (Mann-Whitney). Same contracts as rocCurve.
double rocAuc(const std::vector<double>& positives, const std::vector<double>& negatives);

}  // namespace singulate::perception
