// Batch report: aggregation of a hand-made results set into Table II with
// intervals and paired differences.
#include "metrics/report.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/error.h"
#include "metrics/report_output.h"
#include "support/batch_folder.h"

namespace singulate::metrics {
namespace {

namespace fs = std::filesystem;
using testing::EpisodeCounts;

// Hand computations carry 6 significant digits.
constexpr double kTol = 1e-5;

// The hand-made set, scenario paper_b, 10 items per pile. Columns: actual, counted,
// attempts, pushes, single, lucky, cluttered, multiple, empty single, empty multiple,
// lost, robot time [s].
//   adaptive  ep0: 10  9 10 40  8 1 0 0 1 0 0 1080 (18 min)
//             ep1: 10 10 10 50 10 0 0 0 0 0 0 1200 (20 min)
//             ep2: 10  8  9 30  7 1 0 0 0 1 1  960 (16 min)
//   fixed(K=2) ep0: 10 8 11 22  6 2 0 0 0 3 0  900 (15 min)
//             ep1: 10  9 10 20  8 1 0 0 0 1 0  840 (14 min)
//             ep2: failed, "time limit 900 s exceeded"
//   grasp-only ep0: 10 7 15  0  4 2 0 1 0 8 1  600 (10 min)
//             ep1: 10  0  3  0  0 0 0 0 1 2 0  120 (2 min; nothing counted)
//             ep2: 10  8 12  0  6 1 0 1 0 4 0  720 (12 min)
std::vector<EpisodeResultLine> handMadeSet() {
  const auto done = [](const std::string& strategy, int episode, EpisodeCounts c) {
    EpisodeResultLine l;
    l.key = {"paper_b", strategy, episode};
    l.seed = 1000 + episode;
    l.summary = testing::summaryJson(c, 2);
    return l;
  };
  std::vector<EpisodeResultLine> lines = {
      done("adaptive", 0, {10, 9, 10, 40, 8, 1, 0, 0, 1, 0, 0, 1080}),
      done("adaptive", 1, {10, 10, 10, 50, 10, 0, 0, 0, 0, 0, 0, 1200}),
      done("adaptive", 2, {10, 8, 9, 30, 7, 1, 0, 0, 0, 1, 1, 960}),
      done("fixed", 0, {10, 8, 11, 22, 6, 2, 0, 0, 0, 3, 0, 900}),
      done("fixed", 1, {10, 9, 10, 20, 8, 1, 0, 0, 0, 1, 0, 840}),
      done("grasp-only", 0, {10, 7, 15, 0, 4, 2, 0, 1, 0, 8, 1, 600}),
      done("grasp-only", 1, {10, 0, 3, 0, 0, 0, 0, 0, 1, 2, 0, 120}),
      done("grasp-only", 2, {10, 8, 12, 0, 6, 1, 0, 1, 0, 4, 0, 720}),
  };
  EpisodeResultLine failed;
  failed.key = {"paper_b", "fixed", 2};
  failed.failed = true;
  failed.failure = "time limit 900 s exceeded";
  lines.push_back(failed);
  return lines;
}

const std::vector<std::string> kStrategies = {"grasp-only", "fixed", "adaptive"};

const StrategyReport& row(const BatchReport& r, const std::string& strategy) {
  for (const StrategyReport& s : r.rows)
    if (s.strategy == strategy) return s;
  throw std::runtime_error("no row " + strategy);
}

const PairedDifference& difference(const BatchReport& r, const std::string& minuend, const std::string& subtrahend,
                                   const std::string& metric) {
  for (const PairedDifference& d : r.differences)
    if (d.minuend == minuend && d.subtrahend == subtrahend && d.metric == metric) return d;
  throw std::runtime_error("no difference " + minuend + " - " + subtrahend + " " + metric);
}

TEST(Report, RowsFollowTheGivenOrderAndCountEpisodes) {
  const BatchReport r = aggregate(handMadeSet(), {"paper_b"}, kStrategies);
  ASSERT_EQ(r.rows.size(), 3u);
  EXPECT_EQ(r.rows[0].strategy, "grasp-only");
  EXPECT_EQ(r.rows[2].strategy, "adaptive");
  const StrategyReport& fixed = row(r, "fixed");
  EXPECT_EQ(fixed.episodes_done, 2);
  EXPECT_EQ(fixed.episodes_failed, 1);
  ASSERT_EQ(fixed.failures.size(), 1u);
  EXPECT_EQ(fixed.failures[0], "episode 2: time limit 900 s exceeded");
  EXPECT_EQ(row(r, "adaptive").episodes_done, 3);
  EXPECT_EQ(row(r, "adaptive").episodes_incomplete, 0);
}

TEST(Report, PooledRatesHaveWilsonIntervals) {
  const BatchReport r = aggregate(handMadeSet(), {"paper_b"}, kStrategies);
  const StrategyReport& a = row(r, "adaptive");
  // Count accuracy 27/30 = 0.9: denom = 1 + 3.841459/30 = 1.128049; centre =
  // (0.9 + 0.064024)/1.128049 = 0.854597; half = 1.737482 * sqrt(0.003 + 0.001067) = 0.110806
  // -> [0.743789, 0.965400].
  EXPECT_EQ(a.count_accuracy.successes, 27);
  EXPECT_EQ(a.count_accuracy.trials, 30);
  EXPECT_NEAR(a.count_accuracy.rate, 0.9, 1e-12);
  EXPECT_NEAR(a.count_accuracy.lo, 0.743789, kTol);
  EXPECT_NEAR(a.count_accuracy.hi, 0.965400, kTol);
  // Single / attempts 25/29 -> [0.694410, 0.945026]; (single + lucky) 27/29 -> [0.780354, 0.980879].
  EXPECT_EQ(a.single_per_attempt.successes, 25);
  EXPECT_EQ(a.single_per_attempt.trials, 29);
  EXPECT_NEAR(a.single_per_attempt.lo, 0.694410, kTol);
  EXPECT_NEAR(a.single_per_attempt.hi, 0.945026, kTol);
  EXPECT_EQ(a.single_plus_lucky_per_attempt.successes, 27);
  EXPECT_NEAR(a.single_plus_lucky_per_attempt.lo, 0.780354, kTol);
  EXPECT_NEAR(a.single_plus_lucky_per_attempt.hi, 0.980879, kTol);
  // Grasp errors: (0+1+0) + 0 + (0+0+1) = 2 of 29 -> [0.019121, 0.219646].
  EXPECT_EQ(a.grasp_errors_per_attempt.successes, 2);
  EXPECT_NEAR(a.grasp_errors_per_attempt.lo, 0.019121, kTol);
  EXPECT_NEAR(a.grasp_errors_per_attempt.hi, 0.219646, kTol);
  // Grasp-only errors: (1+0+8) + (0+1+2) + (1+0+4) = 17 of 30 -> [0.391973, 0.726225].
  const StrategyReport& g = row(r, "grasp-only");
  EXPECT_EQ(g.grasp_errors_per_attempt.successes, 17);
  EXPECT_EQ(g.grasp_errors_per_attempt.trials, 30);
  EXPECT_NEAR(g.grasp_errors_per_attempt.lo, 0.391973, kTol);
  EXPECT_NEAR(g.grasp_errors_per_attempt.hi, 0.726225, kTol);
  // The failed fixed episode is not in the sums: 17 counted of 20 -> [0.639581, 0.947631].
  const StrategyReport& f = row(r, "fixed");
  EXPECT_EQ(f.count_accuracy.trials, 20);
  EXPECT_NEAR(f.count_accuracy.lo, 0.639581, kTol);
  EXPECT_NEAR(f.count_accuracy.hi, 0.947631, kTol);
}

TEST(Report, PooledRatiosHaveLinearisedIntervals) {
  const BatchReport r = aggregate(handMadeSet(), {"paper_b"}, kStrategies);
  const StrategyReport& a = row(r, "adaptive");
  // Pushes per counted: R = 120/27 = 4.444444; d = {40 - 40, 50 - 44.4444, 30 - 35.5556}
  // = {0, 5.5556, -5.5556}; sum d^2 = 61.7284; se = sqrt(61.7284/2/3)/9 = 0.356389;
  // half = 4.302653 * 0.356389 = 1.533418 -> [2.911026, 5.977863].
  EXPECT_NEAR(a.pushes_per_counted.ratio, 4.444444, kTol);
  EXPECT_NEAR(a.pushes_per_counted.lo, 2.911026, kTol);
  EXPECT_NEAR(a.pushes_per_counted.hi, 5.977863, kTol);
  // Grasps per counted: R = 29/27 = 1.074074, d = {0.3333, -0.7407, 0.4074}, se = 0.041221
  // -> [0.896715, 1.251433].
  EXPECT_NEAR(a.grasps_per_counted.ratio, 1.074074, kTol);
  EXPECT_NEAR(a.grasps_per_counted.lo, 0.896715, kTol);
  EXPECT_NEAR(a.grasps_per_counted.hi, 1.251433, kTol);
  // Minutes per counted: 54 min / 27 = 2 exactly in every episode -> [2, 2].
  EXPECT_NEAR(a.minutes_per_counted.ratio, 2.0, 1e-12);
  EXPECT_NEAR(a.minutes_per_counted.lo, 2.0, 1e-9);
  EXPECT_NEAR(a.minutes_per_counted.hi, 2.0, 1e-9);
  // Grasp-only includes its episode with nothing counted in the sums: 24 min / 15 = 1.6,
  // d = {10 - 11.2, 2 - 0, 12 - 12.8} = {-1.2, 2, -0.8}, se = sqrt(6.08/2/3)/5 = 0.201329
  // -> [0.733752, 2.466248].
  const StrategyReport& g = row(r, "grasp-only");
  EXPECT_NEAR(g.minutes_per_counted.ratio, 1.6, 1e-12);
  EXPECT_NEAR(g.minutes_per_counted.lo, 0.733752, kTol);
  EXPECT_NEAR(g.minutes_per_counted.hi, 2.466248, kTol);
  EXPECT_DOUBLE_EQ(g.pushes_per_counted.ratio, 0.0);
}

TEST(Report, PerEpisodeMeansHaveTIntervals) {
  const BatchReport r = aggregate(handMadeSet(), {"paper_b"}, kStrategies);
  const StrategyReport& a = row(r, "adaptive");
  // Counted {9, 10, 8}: mean 9, s = 1, se = 0.577350, t(0.975, 2) = 4.302653 -> [6.515862, 11.484138].
  EXPECT_EQ(a.means.at("counted").n, 3);
  EXPECT_NEAR(a.means.at("counted").mean, 9.0, 1e-12);
  EXPECT_NEAR(a.means.at("counted").lo, 6.515862, kTol);
  EXPECT_NEAR(a.means.at("counted").hi, 11.484138, kTol);
  // Count accuracy {0.9, 1.0, 0.8}: the same / 10 -> [0.651586, 1.148414] (a t interval may pass 1).
  EXPECT_NEAR(a.means.at("count_accuracy").lo, 0.651586, kTol);
  EXPECT_NEAR(a.means.at("count_accuracy").hi, 1.148414, kTol);
  // Pushes per counted {4.444444, 5, 3.75}: mean 4.398148, s = 0.626285 -> [2.842371, 5.953926].
  EXPECT_NEAR(a.means.at("pushes_per_counted").mean, 4.398148, kTol);
  EXPECT_NEAR(a.means.at("pushes_per_counted").lo, 2.842371, kTol);
  EXPECT_NEAR(a.means.at("pushes_per_counted").hi, 5.953926, kTol);
  // Grasp errors per attempt {0.1, 0, 1/9}: mean 0.070370 -> [-0.081647, 0.222388].
  EXPECT_NEAR(a.means.at("grasp_errors_per_attempt").mean, 0.070370, kTol);
  EXPECT_NEAR(a.means.at("grasp_errors_per_attempt").lo, -0.081647, kTol);
  // Grasp-only minutes per counted leaves out episode 1 (nothing counted): {10/7, 12/8} =
  // {1.428571, 1.5}: mean 1.464286, s = 0.050508, t(0.975, 1) = 12.706205 -> [1.010493, 1.918079].
  const StrategyReport& g = row(r, "grasp-only");
  EXPECT_EQ(g.means.at("minutes_per_counted").n, 2);
  EXPECT_NEAR(g.means.at("minutes_per_counted").mean, 1.464286, kTol);
  EXPECT_NEAR(g.means.at("minutes_per_counted").lo, 1.010493, kTol);
  EXPECT_NEAR(g.means.at("minutes_per_counted").hi, 1.918079, kTol);
  EXPECT_EQ(g.means.at("counted").n, 3);
  EXPECT_NEAR(g.means.at("lost").mean, 1.0 / 3.0, 1e-12);
}

TEST(Report, PairedDifferencesUseTheSameEpisodes) {
  const BatchReport r = aggregate(handMadeSet(), {"paper_b"}, kStrategies);
  // Pairs in the order adaptive - fixed, adaptive - grasp-only, fixed - grasp-only, 4 metrics each.
  ASSERT_EQ(r.differences.size(), 12u);
  EXPECT_EQ(r.differences[0].minuend, "adaptive");
  EXPECT_EQ(r.differences[0].subtrahend, "fixed");
  EXPECT_EQ(r.differences[4].subtrahend, "grasp-only");
  EXPECT_EQ(r.differences[8].minuend, "fixed");
  // adaptive - fixed, grasp errors per attempt, episodes 0 and 1 (fixed 2 failed):
  // {0.1 - 3/11, 0 - 0.1} = {-0.172727, -0.1}: mean -0.136364, s = 0.051426, se = 0.036364,
  // t(0.975, 1) = 12.706205 -> [-0.598407, 0.325680].
  const PairedDifference& e = difference(r, "adaptive", "fixed", "grasp_errors_per_attempt");
  EXPECT_EQ(e.difference.n, 2);
  EXPECT_NEAR(e.difference.mean, -0.136364, kTol);
  EXPECT_NEAR(e.difference.lo, -0.598407, kTol);
  EXPECT_NEAR(e.difference.hi, 0.325680, kTol);
  EXPECT_NEAR(e.mean_minuend, 0.05, 1e-12);
  EXPECT_NEAR(e.mean_subtrahend, (3.0 / 11 + 0.1) / 2, 1e-12);
  // adaptive - grasp-only, counted / actual: {0.9 - 0.7, 1 - 0, 0.8 - 0.8} = {0.2, 1, 0}: mean 0.4,
  // s^2 = (0.04 + 0.36 + 0.16)/2 = 0.28, se = 0.305505, half = 1.314482 -> [-0.914482, 1.714482].
  const PairedDifference& s = difference(r, "adaptive", "grasp-only", "count_accuracy");
  EXPECT_EQ(s.difference.n, 3);
  EXPECT_NEAR(s.difference.mean, 0.4, 1e-12);
  EXPECT_NEAR(s.difference.lo, -0.914482, kTol);
  EXPECT_NEAR(s.difference.hi, 1.714482, kTol);
  // adaptive - grasp-only, pushes per counted: grasp-only episode 1 is undefined, pairs 0 and 2:
  // {4.444444 - 0, 3.75 - 0}: mean 4.097222, se = 0.347222 -> [-0.314655, 8.509099].
  const PairedDifference& p = difference(r, "adaptive", "grasp-only", "pushes_per_counted");
  EXPECT_EQ(p.difference.n, 2);
  EXPECT_NEAR(p.difference.mean, 4.097222, kTol);
  EXPECT_NEAR(p.difference.lo, -0.314655, kTol);
  EXPECT_NEAR(p.difference.hi, 8.509099, kTol);
  // fixed - grasp-only, minutes per counted: only episode 0 pairs (1 undefined, 2 failed):
  // 15/8 - 10/7 = 0.446429, no interval from one pair.
  const PairedDifference& m = difference(r, "fixed", "grasp-only", "minutes_per_counted");
  EXPECT_EQ(m.difference.n, 1);
  EXPECT_NEAR(m.difference.mean, 0.446429, kTol);
  EXPECT_TRUE(std::isnan(m.difference.lo));
}

TEST(Report, PaperColumnsFollowScenarioAndStrategy) {
  std::vector<EpisodeResultLine> lines = handMadeSet();
  // A second scenario that is not one of the paper's piles, fixed with 5 pushes before a grasp.
  EpisodeResultLine extra;
  extra.key = {"green_items", "fixed", 0};
  extra.summary = testing::summaryJson({4, 4, 4, 20, 4, 0, 0, 0, 0, 0, 0, 240}, 5);
  lines.push_back(extra);
  const BatchReport r = aggregate(lines, {"paper_b", "green_items"}, kStrategies);
  ASSERT_EQ(r.rows.size(), 6u);
  EXPECT_EQ(r.rows[0].paper_pile, "b");
  EXPECT_EQ(r.rows[0].paper_strategy, "grasp_only");
  EXPECT_EQ(r.rows[1].paper_strategy, "fixed2");
  EXPECT_EQ(r.rows[1].pushes_before_grasp, 2);
  EXPECT_EQ(r.rows[2].paper_strategy, "adaptive");
  EXPECT_EQ(r.rows[4].scenario, "green_items");
  EXPECT_EQ(r.rows[4].pushes_before_grasp, 5);
  EXPECT_FALSE(r.rows[4].paper_pile.has_value());
  // A strategy with no line still gets an (empty) row.
  EXPECT_EQ(r.rows[3].episodes_done + r.rows[3].episodes_failed, 0);
  EXPECT_TRUE(std::isnan(r.rows[3].count_accuracy.rate));
}

TEST(Report, FixedWithFivePushesIsThePapersFollowUpColumn) {
  EpisodeResultLine l;
  l.key = {"paper_b", "fixed", 0};
  l.summary = testing::summaryJson({12, 9, 12, 60, 7, 1, 0, 2, 0, 3, 1, 1800}, 5);
  const BatchReport r = aggregate({l}, {"paper_b"}, {"fixed"});
  EXPECT_EQ(r.rows[0].paper_strategy, "fixed5");
}

TEST(Report, DuplicateKeysAndBadSummariesAreErrors) {
  std::vector<EpisodeResultLine> lines = handMadeSet();
  lines.push_back(lines.front());
  EXPECT_THROW(aggregate(lines, {"paper_b"}, kStrategies), InputError);
  EpisodeResultLine bad;
  bad.key = {"paper_b", "adaptive", 7};
  bad.summary = nlohmann::ordered_json::parse(R"({"table2": {"actual": 10}})");
  try {
    aggregate({bad}, {"paper_b"}, kStrategies, "r.jsonl");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("summary.table2.counted"), std::string::npos) << e.what();
  }
}

TEST(Report, EpisodeValueIsUndefinedForAZeroDenominator) {
  Table2Row row;
  row.actual = 10;
  row.grasp_attempts = 3;
  row.empty_multiple = 2;
  row.empty_single = 1;
  EXPECT_FALSE(episodeValue(row, "pushes_per_counted").has_value());
  EXPECT_FALSE(episodeValue(row, "minutes_per_counted").has_value());
  EXPECT_DOUBLE_EQ(*episodeValue(row, "grasp_errors_per_attempt"), 1.0);
  EXPECT_DOUBLE_EQ(*episodeValue(row, "count_accuracy"), 0.0);
  EXPECT_THROW(episodeValue(row, "nonsense"), std::invalid_argument);
}

}  // namespace
}  // namespace singulate::metrics
