#include "perception/roc.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/error.h"

namespace singulate::perception {
namespace {

// Positives {4, 3, 1}, negatives {3, 2, 0} (a tie at 3). By hand, positive iff score >= t:
//   t = +inf: TP 0, FP 0 -> (0, 0)
//   t = 4:    TP 1, FP 0 -> tpr 1/3, fpr 0
//   t = 3:    TP 2, FP 1 -> tpr 2/3, fpr 1/3
//   t = 2:    TP 2, FP 2 -> tpr 2/3, fpr 2/3
//   t = 1:    TP 3, FP 2 -> tpr 1,   fpr 2/3
//   t = 0:    TP 3, FP 3 -> tpr 1,   fpr 1
// AUC by pairs: (4 beats all 3) 3 + (3 ties 3, beats 2 and 0) 2.5 + (1 beats 0) 1 = 6.5 of 9.
const std::vector<double> kPositives = {1.0, 4.0, 3.0};
const std::vector<double> kNegatives = {0.0, 3.0, 2.0};

TEST(Roc, CurveMatchesHandComputedPoints) {
  const std::vector<RocPoint> c = rocCurve(kPositives, kNegatives);
  ASSERT_EQ(c.size(), 6u);
  EXPECT_TRUE(std::isinf(c[0].threshold));
  const double third = 1.0 / 3.0;
  const double expected[6][3] = {{0, 0, 0},        {4, third, 0},       {3, 2 * third, third},
                                 {2, 2 * third, 2 * third}, {1, 1, 2 * third}, {0, 1, 1}};
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (i > 0) {
      EXPECT_DOUBLE_EQ(c[i].threshold, expected[i][0]) << i;
    }
    EXPECT_DOUBLE_EQ(c[i].tpr, expected[i][1]) << i;
    EXPECT_DOUBLE_EQ(c[i].fpr, expected[i][2]) << i;
  }
}

TEST(Roc, AucIsTheMannWhitneyProbabilityWithHalfTies) {
  EXPECT_DOUBLE_EQ(rocAuc(kPositives, kNegatives), 6.5 / 9.0);
}

TEST(Roc, PerfectAndInvertedAndTiedClassifiers) {
  EXPECT_DOUBLE_EQ(rocAuc({5, 6}, {1, 2, 3}), 1.0);
  EXPECT_DOUBLE_EQ(rocAuc({1, 2}, {5, 6}), 0.0);
  EXPECT_DOUBLE_EQ(rocAuc({2, 2}, {2}), 0.5);
}

TEST(Roc, PointAtAThresholdBetweenScores) {
  const RocPoint p = rocPoint(kPositives, kNegatives, 2.5);
  EXPECT_DOUBLE_EQ(p.threshold, 2.5);
  EXPECT_DOUBLE_EQ(p.tpr, 2.0 / 3.0);  // 4 and 3
  EXPECT_DOUBLE_EQ(p.fpr, 1.0 / 3.0);  // 3
  const RocPoint high = rocPoint(kPositives, kNegatives, 10.0);
  EXPECT_DOUBLE_EQ(high.tpr, 0.0);
  EXPECT_DOUBLE_EQ(high.fpr, 0.0);
}

TEST(Roc, EmptyClassOrNanIsAnInputError) {
  EXPECT_THROW(rocCurve({}, {1.0}), InputError);
  EXPECT_THROW(rocAuc({1.0}, {}), InputError);
  EXPECT_THROW(rocPoint({std::nan("")}, {1.0}, 0.0), InputError);
}

}  // namespace
}  // namespace singulate::perception
