#include "perception/training_data.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/error.h"

namespace singulate::perception {
namespace {

// The header of files written before tight_score and split_gain; such files still load.
const std::string kOldHeader =
    "sequence,segment,label,items,item_types,push,outcome,perceived,true_units,translation_m,rotation_deg,score,"
    "motion_class";

// A hand-made training set: two sequences, one push of each kept-out kind.
const std::string kCsv =
    kOldHeader +
    "\n"
    "0,0,single,1,toy_t,1,evaluated,evaluated,1,0.030000,5.0000,0.950000,large\n"     // large (t >= 2 cm), bin 9
    "0,0,single,1,toy_t,2,evaluated,evaluated,1,0.005000,2.0000,0.850000,small\n"     // small, bin 8
    "0,0,single,1,toy_t,3,no_motion,no_motion,1,0.000000,0.0000,0.000000,small\n"     // kept out
    "1,0,multiple,2,toy_t+box_flat,1,evaluated,evaluated,1,0.010000,12.0000,0.350000,large\n"  // large (r >= 10 deg), bin 3
    "1,0,multiple,2,toy_t+box_flat,2,evaluated,evaluated,1,0.025000,0.0000,0.310000,large\n"   // large, bin 3
    "1,0,multiple,2,toy_t+box_flat,3,topology_change,evaluated,2,0.040000,3.0000,0.900000,large\n";  // kept out

std::vector<double> oneAt(int bin, double count = 1.0) {
  std::vector<double> v(10, 0.0);
  v[static_cast<std::size_t>(bin)] = count;
  return v;
}

TEST(TrainingData, CsvLineRoundTrips) {
  TrainingPush p;
  p.sequence = 7;
  p.label = PileLabel::kMultiple;
  p.items = 3;
  p.item_types = "a+b+c";
  p.push = 4;
  p.outcome = "no_transform";
  p.perceived = "no_transform";
  p.true_units = 1;
  p.translation_m = 0.0123456;
  p.rotation_deg = 7.25;
  p.score = 0.5;
  p.motion_class = "large";
  p.tight_score = 0.25;
  p.split_gain = 0.125;
  p.levels_step_m = 0.0215;
  const std::vector<TrainingPush> rows = parseTrainingCsv(trainingCsvHeader() + "\n" + toCsvLine(p) + "\n", "<test>");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(toCsvLine(rows[0]), toCsvLine(p));
  EXPECT_EQ(rows[0].label, PileLabel::kMultiple);
  EXPECT_NEAR(rows[0].translation_m, 0.012346, 1e-12);  // 6 decimals written
  EXPECT_FALSE(rows[0].evaluated());
  EXPECT_EQ(rows[0].tight_score, 0.25);
  EXPECT_EQ(rows[0].split_gain, 0.125);
  EXPECT_EQ(rows[0].levels_step_m, 0.0215);
}

TEST(TrainingData, FilesWithoutTheLevelsColumnReadItAsZero) {
  const std::string header15 = kOldHeader + ",tight_score,split_gain";
  const std::vector<TrainingPush> rows =
      parseTrainingCsv(header15 + "\n0,0,single,1,toy_t,1,evaluated,evaluated,1,0.03,5.0,0.95,large,0.8,0.01\n", "<test>");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].tight_score, 0.8);
  EXPECT_EQ(rows[0].levels_step_m, 0.0);
}

TEST(TrainingData, TheLevelsStepCountsOncePerSegmentInTheFitAndTheAccumulation) {
  std::vector<TrainingPush> rows = parseTrainingCsv(kCsv, "<test>");
  for (TrainingPush& p : rows) p.levels_step_m = p.label == PileLabel::kSingle ? 0.0 : 0.02;
  LikelihoodModel prototype(10);
  prototype.levels.edges = {0.005};
  FitCounts c;
  const LikelihoodModel m = fitLikelihood(rows, prototype, &c);
  // One example per segment, not per push: the single segment has two evaluated pushes.
  EXPECT_EQ(m.levels.counts(PileLabel::kSingle), (std::vector<double>{1, 0}));
  EXPECT_EQ(m.levels.counts(PileLabel::kMultiple), (std::vector<double>{0, 1}));
  EXPECT_EQ(c.levels_used[0], 1);
  EXPECT_EQ(c.levels_used[1], 1);
  // Smoothing 1 over 2 classes: no step (1+1)/3 against 1/3, a step 1/3 against 2/3.
  EXPECT_NEAR(m.levelsRatio(0.001), 2.0, 1e-12);
  EXPECT_NEAR(m.levelsRatio(0.03), 0.5, 1e-12);
  const std::vector<SequenceEvidence> e = accumulateSequences(rows, m);
  const LikelihoodModel motion_only = fitLikelihood(rows, LikelihoodModel(10));
  const std::vector<SequenceEvidence> base = accumulateSequences(rows, motion_only);
  ASSERT_EQ(e.size(), 2u);
  for (std::size_t s = 0; s < 2; ++s) {
    const double levels = std::log(s == 0 ? 2.0 : 0.5);
    ASSERT_EQ(e[s].log_ratio_after.size(), 2u);
    EXPECT_NEAR(e[s].log_ratio_after[0], base[s].log_ratio_after[0] + levels, 1e-12);  // the first push brings it in
    EXPECT_NEAR(e[s].log_ratio_after[1], base[s].log_ratio_after[1] + levels, 1e-12);  // and only the first
  }
}

TEST(TrainingData, EveryEvaluatedPushAddsItsSplitGainAndBringsItsRatioIntoTheAccumulation) {
  std::vector<TrainingPush> rows = parseTrainingCsv(kCsv, "<test>");
  for (TrainingPush& p : rows) p.split_gain = p.label == PileLabel::kSingle ? 0.0 : 0.05;
  LikelihoodModel prototype(10);
  prototype.split_gain.edges = {0.001, 0.01};
  const LikelihoodModel m = fitLikelihood(rows, prototype);
  // Per push, not per segment: each sequence has two evaluated pushes; kept-out rows add nothing.
  EXPECT_EQ(m.split_gain.counts(PileLabel::kSingle), (std::vector<double>{2, 0, 0}));
  EXPECT_EQ(m.split_gain.counts(PileLabel::kMultiple), (std::vector<double>{0, 0, 2}));
  // Smoothing 1 over 3 classes: (2+1)/5 against 1/5, and the reverse.
  EXPECT_NEAR(m.splitGainRatio(0.0), 3.0, 1e-12);
  EXPECT_NEAR(m.splitGainRatio(0.05), 1.0 / 3.0, 1e-12);
  const std::vector<SequenceEvidence> e = accumulateSequences(rows, m);
  const std::vector<SequenceEvidence> base = accumulateSequences(rows, fitLikelihood(rows, LikelihoodModel(10)));
  ASSERT_EQ(e.size(), 2u);
  for (std::size_t s = 0; s < 2; ++s) {
    const double split = std::log(s == 0 ? 3.0 : 1.0 / 3.0);
    ASSERT_EQ(e[s].log_ratio_after.size(), 2u);
    EXPECT_NEAR(e[s].log_ratio_after[0], base[s].log_ratio_after[0] + split, 1e-12);
    EXPECT_NEAR(e[s].log_ratio_after[1], base[s].log_ratio_after[1] + 2 * split, 1e-12);  // with every push
  }
  const PushEvidenceRates rates = pushEvidenceRates(rows, m);
  EXPECT_EQ(rates.ratio_above_one[static_cast<std::size_t>(PileLabel::kSingle)], 2);
  EXPECT_EQ(rates.ratio_above_one[static_cast<std::size_t>(PileLabel::kMultiple)], 0);
}

TEST(TrainingData, FilesWithoutTheSplitColumnsReadThemAsZero) {
  const std::vector<TrainingPush> rows = parseTrainingCsv(kCsv, "<test>");
  ASSERT_EQ(rows.size(), 6u);
  EXPECT_EQ(rows[0].score, 0.95);
  EXPECT_EQ(rows[0].tight_score, 0.0);
  EXPECT_EQ(rows[0].split_gain, 0.0);
}

TEST(TrainingData, FitGivesHandComputedCounts) {
  FitCounts c;
  const LikelihoodModel m = fitLikelihood(parseTrainingCsv(kCsv, "<test>"), LikelihoodModel(10), &c);
  EXPECT_EQ(m.counts(MotionClass::kLarge, PileLabel::kSingle), oneAt(9));
  EXPECT_EQ(m.counts(MotionClass::kSmall, PileLabel::kSingle), oneAt(8));
  EXPECT_EQ(m.counts(MotionClass::kLarge, PileLabel::kMultiple), oneAt(3, 2.0));
  EXPECT_EQ(m.counts(MotionClass::kSmall, PileLabel::kMultiple), std::vector<double>(10, 0.0));
  EXPECT_EQ(c.used[0][0], 1);  // small single
  EXPECT_EQ(c.used[0][1], 0);  // small multiple
  EXPECT_EQ(c.used[1][0], 1);  // large single
  EXPECT_EQ(c.used[1][1], 2);  // large multiple
  EXPECT_EQ(c.topology_change, 1);
  EXPECT_EQ(c.no_motion, 1);
  EXPECT_EQ(c.no_transform, 0);
}

TEST(TrainingData, FitKeepsThePrototypesBinsAndSplit) {
  LikelihoodModel prototype(5);
  prototype.split_translation_m = 0.04;  // now the 3 cm push is small
  const LikelihoodModel m = fitLikelihood(parseTrainingCsv(kCsv, "<test>"), prototype);
  EXPECT_EQ(m.bins(), 5);
  EXPECT_EQ(m.counts(MotionClass::kSmall, PileLabel::kSingle), (std::vector<double>{0, 0, 0, 0, 2}));
}

TEST(TrainingData, AccumulatedRatiosMatchHandComputedProducts) {
  const std::vector<TrainingPush> rows = parseTrainingCsv(kCsv, "<test>");
  const LikelihoodModel m = fitLikelihood(rows, LikelihoodModel(10));
  // Smoothing 1 over 10 bins. Large single: (1+1)/(1+10); large multiple at bin 9: 1/(2+10)
  // -> 24/11. Small single at bin 8: 2/11; small multiple (empty): 1/10 -> 20/11.
  // Large at bin 3: single 1/11, multiple (2+1)/12 -> 4/11, twice.
  const std::vector<SequenceEvidence> e = accumulateSequences(rows, m);
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e[0].label, PileLabel::kSingle);
  ASSERT_EQ(e[0].log_ratio_after.size(), 2u);  // the no-motion push adds nothing
  EXPECT_NEAR(e[0].log_ratio_after[0], std::log(24.0 / 11.0), 1e-12);
  EXPECT_NEAR(e[0].log_ratio_after[1], std::log(24.0 / 11.0 * 20.0 / 11.0), 1e-12);
  EXPECT_EQ(e[1].label, PileLabel::kMultiple);
  ASSERT_EQ(e[1].log_ratio_after.size(), 2u);  // the topology change adds nothing
  EXPECT_NEAR(e[1].log_ratio_after[1], 2.0 * std::log(4.0 / 11.0), 1e-12);
}

TEST(TrainingData, MeanLogLikelihoodIsTheMeanLogDensityOfTheEvaluatedRows) {
  const std::vector<TrainingPush> rows = parseTrainingCsv(kCsv, "<test>");
  const LikelihoodModel m = fitLikelihood(rows, LikelihoodModel(10));
  // The four evaluated rows, densities (bin probability x 10 bins): large single at bin 9
  // (1+1)/(1+10) -> 20/11; small single at bin 8, 2/11 -> 20/11; large multiple at bin 3, twice,
  // (2+1)/(2+10) -> 5/2. The no-motion and topology-change rows are left out.
  EXPECT_NEAR(meanLogLikelihood(rows, m), (2 * std::log(20.0 / 11.0) + 2 * std::log(2.5)) / 4, 1e-12);
  // An empty model spreads every label evenly: density 1 everywhere, log 0.
  EXPECT_NEAR(meanLogLikelihood(rows, LikelihoodModel(10)), 0.0, 1e-12);
  EXPECT_TRUE(std::isnan(meanLogLikelihood({}, m)));
}

// Expects parseTrainingCsv to throw with every fragment in the message.
void expectParseError(const std::string& text, const std::vector<std::string>& fragments) {
  try {
    parseTrainingCsv(text, "set/pushes.csv");
    FAIL() << "no error for:\n" << text;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("set/pushes.csv"), std::string::npos) << what;
    for (const std::string& f : fragments) EXPECT_NE(what.find(f), std::string::npos) << f << " not in: " << what;
  }
}

TEST(TrainingData, MalformedCsvNamesFileLineAndColumn) {
  const std::string h = kOldHeader + "\n";
  const std::string h_new = trainingCsvHeader() + "\n";
  expectParseError(h_new + "0,0,single,1,a,1,evaluated,evaluated,1,0.1,2,0.5,small\n", {"line 2", "16 columns, got 13"});
  expectParseError(h_new + "0,0,single,1,a,1,evaluated,evaluated,1,0.1,2,0.5,small,1.2,0,0\n",
                   {"column tight_score", "[0, 1]"});
  expectParseError(h_new + "0,0,single,1,a,1,evaluated,evaluated,1,0.1,2,0.5,small,0.5,nan,0\n",
                   {"column split_gain", "'nan'"});
  expectParseError(h_new + "0,0,single,1,a,1,evaluated,evaluated,1,0.1,2,0.5,small,0.5,0,-0.01\n",
                   {"column levels_step_m", "[0, 1]"});
  expectParseError("", {"empty file"});
  expectParseError("sequence,label\n", {"line 1", "header"});
  expectParseError(h + "0,0,single,1,a,1,evaluated,evaluated,1,0.1,2,0.5\n", {"line 2", "13 columns, got 12"});
  expectParseError(h + "0,0,single,1,a,1,evaluated,evaluated,1,0.01,2,0.5,small\n0,0,single,1,a,2,evaluated,evaluated,1,x,2,0.5,small\n",
                   {"line 3", "translation_m", "'x'"});
  expectParseError(h + "0,0,sinlge,1,a,1,evaluated,evaluated,1,0.1,2,0.5,small\n", {"line 2", "label", "sinlge"});
  expectParseError(h + "0,0,single,1,a,1,moved,evaluated,1,0.1,2,0.5,small\n", {"column outcome", "moved"});
  expectParseError(h + "0,0,single,1,a,1,evaluated,evaluated,1,0.1,2,1.5,small\n", {"column score", "[0, 1]"});
  expectParseError(h + "0,0,single,2,a+b,1,evaluated,evaluated,1,0.1,2,0.5,small\n", {"column items", "single pile"});
  expectParseError(h + "-1,0,single,1,a,1,evaluated,evaluated,1,0.1,2,0.5,small\n", {"column sequence", "at least 0"});
}

TEST(TrainingData, EachSegmentAccumulatesFromOne) {
  // A topology change ends segment 0; segment 1 starts its own product.
  const std::string text = kOldHeader +
                           "\n0,0,multiple,2,a+b,1,evaluated,evaluated,1,0.03,2,0.9,large\n"
                           "0,0,multiple,2,a+b,2,topology_change,topology_change,2,0,0,0,small\n"
                           "0,1,single,1,a,3,evaluated,evaluated,1,0.03,2,0.9,large\n";
  const LikelihoodModel empty(10);  // every ratio is 1 -> log 0
  LikelihoodModel m(10);
  m.addExample(0.9, MotionClass::kLarge, PileLabel::kSingle);  // large bin 9: ratio (2/11) / (1/10) = 20/11
  const std::vector<SequenceEvidence> e = accumulateSequences(parseTrainingCsv(text, "<test>"), m);
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e[0].segment, 0);
  EXPECT_EQ(e[0].label, PileLabel::kMultiple);
  ASSERT_EQ(e[0].log_ratio_after.size(), 1u);
  EXPECT_EQ(e[1].segment, 1);
  EXPECT_EQ(e[1].label, PileLabel::kSingle);
  ASSERT_EQ(e[1].log_ratio_after.size(), 1u);
  EXPECT_NEAR(e[1].log_ratio_after[0], std::log(20.0 / 11.0), 1e-12);
  EXPECT_NEAR(accumulateSequences(parseTrainingCsv(text, "<test>"), empty)[1].log_ratio_after[0], 0.0, 1e-15);
}

TEST(TrainingData, SequenceWithTwoLabelsIsAnInputError) {
  const std::string text = kOldHeader +
                           "\n0,0,single,1,a,1,evaluated,evaluated,1,0.03,2,0.9,large\n"
                           "0,0,multiple,2,a+b,2,evaluated,evaluated,1,0.03,2,0.9,large\n";
  EXPECT_THROW(accumulateSequences(parseTrainingCsv(text, "<test>"), LikelihoodModel(10)), InputError);
}

}  // namespace
}  // namespace singulate::perception
