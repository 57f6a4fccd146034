// Tests for perception/likelihood_model: histograms, YAML I/O and accumulation.
#include "perception/likelihood_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "common/paths.h"

namespace singulate::perception {
namespace {

LikelihoodModel sampleModel() {
  LikelihoodModel m(5);
  m.smoothing = 0.5;
  m.split_translation_m = 0.015;
  m.setCounts(MotionClass::kSmall, PileLabel::kSingle, {1, 1, 2, 3, 3});
  m.setCounts(MotionClass::kSmall, PileLabel::kMultiple, {1, 2, 2, 3, 2});
  m.setCounts(MotionClass::kLarge, PileLabel::kSingle, {0, 0, 1, 4, 10});
  m.setCounts(MotionClass::kLarge, PileLabel::kMultiple, {3, 6, 4, 2, 0.5});
  return m;
}

TEST(LikelihoodModel, ProbabilitiesAreSmoothedAndNormalised) {
  const LikelihoodModel m = sampleModel();
  for (MotionClass c : {MotionClass::kSmall, MotionClass::kLarge}) {
    for (PileLabel l : {PileLabel::kSingle, PileLabel::kMultiple}) {
      double sum = 0;
      for (int b = 0; b < m.bins(); ++b) sum += m.probability((b + 0.5) / m.bins(), c, l);
      EXPECT_NEAR(sum, 1.0, 1e-12);
    }
  }
  // Empty bin 0 of large/single still has mass: (0 + 0.5) / (15 + 2.5).
  EXPECT_DOUBLE_EQ(m.probability(0.05, MotionClass::kLarge, PileLabel::kSingle), 0.5 / 17.5);
  EXPECT_GT(m.ratio(0.95, MotionClass::kLarge), 1.0);
  EXPECT_LT(m.ratio(0.1, MotionClass::kLarge), 1.0);
}

TEST(LikelihoodModel, BinsAndMotionClasses) {
  const LikelihoodModel m = sampleModel();
  EXPECT_EQ(m.bin(-1), 0);
  EXPECT_EQ(m.bin(0.0), 0);
  EXPECT_EQ(m.bin(0.2), 1);
  EXPECT_EQ(m.bin(1.0), 4);
  EXPECT_EQ(m.bin(7), 4);
  EXPECT_EQ(m.classify(0.01, 2), MotionClass::kSmall);
  EXPECT_EQ(m.classify(0.015, 2), MotionClass::kLarge);
  EXPECT_EQ(m.classify(0.0, 10), MotionClass::kLarge);
}

TEST(LikelihoodModel, YamlRoundTripIsExact) {
  const LikelihoodModel m = sampleModel();
  const std::string text = m.toYaml("a test model\n\nsecond line");
  EXPECT_EQ(text.rfind("# a test model\n#\n# second line\n", 0), 0u) << text;
  const LikelihoodModel back = LikelihoodModel::fromYaml(text, "mem");
  EXPECT_EQ(back.toYaml("a test model\n\nsecond line"), text);
  EXPECT_EQ(back.bins(), 5);
  EXPECT_EQ(back.smoothing, 0.5);
  EXPECT_EQ(back.split_translation_m, 0.015);
  EXPECT_EQ(back.counts(MotionClass::kLarge, PileLabel::kMultiple), (std::vector<double>{3, 6, 4, 2, 0.5}));
  // Through a file as well.
  const auto path = std::filesystem::temp_directory_path() / "singulate_likelihood_roundtrip.yaml";
  m.save(path.string());
  EXPECT_EQ(LikelihoodModel::load(path.string()).toYaml(), m.toYaml());
  std::filesystem::remove(path);
}

TEST(LikelihoodModel, TheSingleMotionFeatureSpreadsWhatOneMotionLeavesUnexplained) {
  LikelihoodModel m(10);
  EXPECT_EQ(m.feature, EvidenceFeature::kDenseScore);  // the paper's, and a file without the key
  EXPECT_EQ(m.featureValue({.dense_score = 0.93, .tight_score = 0.6, .split_gain = 0.2}), 0.93);
  m.feature = EvidenceFeature::kSingleMotion;
  m.unexplained_scale = 0.1;
  EXPECT_DOUBLE_EQ(m.featureValue({.dense_score = 1.0}), 1.0);
  EXPECT_NEAR(m.featureValue({.dense_score = 0.97}), 0.7, 1e-12);                      // 3 % unexplained
  EXPECT_NEAR(m.featureValue({.dense_score = 0.97, .split_gain = 0.02}), 0.5, 1e-12);  // and 2 % a second motion explains
  EXPECT_EQ(m.featureValue({.dense_score = 0.5}), 0.0);                                // beyond the scale
  m.addExample(0.97, MotionClass::kLarge, PileLabel::kSingle);
  const LikelihoodModel back = LikelihoodModel::fromYaml(m.toYaml(), "mem");
  EXPECT_EQ(back.feature, EvidenceFeature::kSingleMotion);
  EXPECT_EQ(back.unexplained_scale, 0.1);
  EXPECT_EQ(back.toYaml(), m.toYaml());
  EXPECT_NE(m.toYaml().find("feature: single_motion\n"), std::string::npos);
  EXPECT_EQ(LikelihoodModel(10).toYaml().find("feature:"), std::string::npos);  // dense-score files stay as they were
}

TEST(LikelihoodModel, TheTightScoreFeatureCountsTheTightRadiusScore) {
  LikelihoodModel m(20);
  m.feature = EvidenceFeature::kTightScore;
  EXPECT_EQ(m.featureValue({.dense_score = 0.97, .tight_score = 0.61, .split_gain = 0.1}), 0.61);
  m.addExample(0.61, MotionClass::kLarge, PileLabel::kSingle);
  EXPECT_EQ(m.counts(MotionClass::kLarge, PileLabel::kSingle)[12], 1.0);
  const std::string yaml = m.toYaml();
  EXPECT_NE(yaml.find("feature: tight_score\n"), std::string::npos);
  EXPECT_EQ(yaml.find("unexplained_scale"), std::string::npos);  // only the single-motion score has a scale
  const LikelihoodModel back = LikelihoodModel::fromYaml(yaml, "mem");
  EXPECT_EQ(back.feature, EvidenceFeature::kTightScore);
  EXPECT_EQ(back.toYaml(), yaml);
  EXPECT_EQ(parseEvidenceFeature("tight_score"), EvidenceFeature::kTightScore);
  EXPECT_EQ(toString(EvidenceFeature::kTightScore), "tight_score");
}

TEST(LikelihoodModel, TheLevelsHistogramsRoundTripAndAModelWithoutThemGivesRatioOne) {
  LikelihoodModel m(10);
  EXPECT_EQ(m.levelsRatio(0.05), 1.0);  // no levels section: no such evidence
  EXPECT_EQ(m.toYaml().find("levels:"), std::string::npos);
  m.levels.edges = {0.005, 0.02};
  EXPECT_EQ(m.levels.classOf(0.0), 0);
  EXPECT_EQ(m.levels.classOf(0.005), 1);  // an edge belongs to the class above it
  EXPECT_EQ(m.levels.classOf(0.05), 2);
  m.levels.setCounts(PileLabel::kSingle, {97, 2, 1});
  m.levels.setCounts(PileLabel::kMultiple, {30, 30, 40});
  // Smoothing 1 over 3 classes: (97+1)/103 against (30+1)/103.
  EXPECT_NEAR(m.levelsRatio(0.001), 98.0 / 31.0, 1e-12);
  EXPECT_NEAR(m.levelsRatio(0.03), 2.0 / 41.0, 1e-12);
  const std::string yaml = m.toYaml();
  EXPECT_NE(yaml.find("levels:\n  step_edges_m: [0.005, 0.02]\n  single: [97, 2, 1]\n  multiple: [30, 30, 40]\n"),
            std::string::npos)
      << yaml;
  const LikelihoodModel back = LikelihoodModel::fromYaml(yaml, "mem");
  EXPECT_EQ(back.toYaml(), yaml);
  EXPECT_EQ(back.levelsRatio(0.03), m.levelsRatio(0.03));
  EXPECT_THROW(m.levels.setCounts(PileLabel::kSingle, {1, 2}), InputError);

  std::string short_counts = yaml;
  short_counts.replace(short_counts.find("single: [97, 2, 1]"), 18, "single: [97, 2]");
  try {
    LikelihoodModel::fromYaml(short_counts, "m.yaml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("levels.single"), std::string::npos) << e.what();
  }
  std::string descending = yaml;
  descending.replace(descending.find("[0.005, 0.02]"), 13, "[0.02, 0.005]");
  EXPECT_THROW(LikelihoodModel::fromYaml(descending, "m.yaml"), InputError);
}

TEST(LikelihoodModel, TheSplitGainHistogramsMultiplyIntoEveryPushsRatioAndRoundTrip) {
  LikelihoodModel m = sampleModel();
  m.smoothing = 1.0;
  const PushScores scores{0.95, 0.9, 0.02};
  EXPECT_EQ(m.splitGainRatio(0.5), 1.0);  // no split_gain section: no such evidence
  EXPECT_EQ(m.pushRatio(scores, MotionClass::kLarge), m.ratio(0.95, MotionClass::kLarge));
  EXPECT_EQ(m.toYaml().find("split_gain:"), std::string::npos);

  m.split_gain.edges = {0.001, 0.01};
  EXPECT_EQ(m.split_gain.classOf(0.0), 0);
  EXPECT_EQ(m.split_gain.classOf(0.001), 1);  // an edge belongs to the class above it
  EXPECT_EQ(m.split_gain.classOf(0.02), 2);
  m.split_gain.setCounts(PileLabel::kSingle, {80, 15, 5});
  m.split_gain.setCounts(PileLabel::kMultiple, {10, 20, 70});
  // Smoothing 1 over 3 classes: (80+1)/103 against (10+1)/103.
  EXPECT_NEAR(m.splitGainRatio(0.0), 81.0 / 11.0, 1e-12);
  EXPECT_NEAR(m.splitGainRatio(0.02), 6.0 / 71.0, 1e-12);
  EXPECT_NEAR(m.pushRatio(scores, MotionClass::kLarge), m.ratio(0.95, MotionClass::kLarge) * 6.0 / 71.0, 1e-12);
  EXPECT_NEAR(m.pushRatio({0.95, 0.9, 0.0}, MotionClass::kLarge), m.ratio(0.95, MotionClass::kLarge) * 81.0 / 11.0,
              1e-12);

  const std::string yaml = m.toYaml();
  EXPECT_NE(yaml.find("split_gain:\n  edges: [0.001, 0.01]\n  single: [80, 15, 5]\n  multiple: [10, 20, 70]\n"),
            std::string::npos)
      << yaml;
  const LikelihoodModel back = LikelihoodModel::fromYaml(yaml, "mem");
  EXPECT_EQ(back.toYaml(), yaml);
  EXPECT_EQ(back.splitGainRatio(0.02), m.splitGainRatio(0.02));
  EXPECT_THROW(m.split_gain.setCounts(PileLabel::kMultiple, {1, 2}), InputError);

  std::string long_counts = yaml;
  long_counts.replace(long_counts.find("multiple: [10, 20, 70]"), 22, "multiple: [10, 20, 70, 1]");
  try {
    LikelihoodModel::fromYaml(long_counts, "m.yaml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("split_gain.multiple"), std::string::npos) << e.what();
  }
  std::string out_of_range = yaml;
  out_of_range.replace(out_of_range.find("[0.001, 0.01]"), 13, "[0.001, 1.5]");
  try {
    LikelihoodModel::fromYaml(out_of_range, "m.yaml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("split_gain.edges"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("1.5"), std::string::npos) << e.what();
  }
}

TEST(LikelihoodModel, BadYamlNamesTheField) {
  const std::string good = sampleModel().toYaml();
  auto expectProblem = [](const std::string& text, const std::string& field) {
    try {
      LikelihoodModel::fromYaml(text, "model.yaml");
      ADD_FAILURE() << "expected InputError for " << field;
    } catch (const InputError& e) {
      bool found = false;
      for (const Problem& p : e.problems()) found |= p.field == field;
      EXPECT_TRUE(found) << e.what();
    }
  };
  expectProblem("score_bins: 3\n" + good.substr(good.find("smoothing")), "small_motion.single");
  expectProblem(good + "extra: 1\n", "extra");
  std::string negative = good;
  negative.replace(negative.find("smoothing: 0.5"), 14, "smoothing: -1");
  expectProblem(negative, "smoothing");
  std::string vanishing = good;  // a pseudo-count this small would let one push's ratio overflow
  vanishing.replace(vanishing.find("smoothing: 0.5"), 14, "smoothing: 1e-300");
  expectProblem(vanishing, "smoothing");
  expectProblem("score_bins: 5\n", "large_motion.multiple");
  expectProblem("feature: magic\n" + good, "feature");
  expectProblem("unexplained_scale: 0\n" + good, "unexplained_scale");
  EXPECT_THROW(LikelihoodModel::load("/nonexistent/model.yaml"), InputError);
}

TEST(LikelihoodModel, ShippedDefaultModelLoads) {
  const LikelihoodModel m = LikelihoodModel::load(dataPath("assets/models/likelihood_default.yaml").string());
  // Large motions with a high score favour a single item, low scores favour several.
  EXPECT_GT(m.ratio(0.95, MotionClass::kLarge), 3.0);
  EXPECT_LT(m.ratio(0.4, MotionClass::kLarge), 0.5);
  // Small motions say little either way.
  for (double s : {0.1, 0.5, 0.95}) {
    EXPECT_GT(m.ratio(s, MotionClass::kSmall), 0.5);
    EXPECT_LT(m.ratio(s, MotionClass::kSmall), 2.0);
  }
}

TEST(LikelihoodModel, SetCountsChecksSize) {
  LikelihoodModel m(4);
  EXPECT_THROW(m.setCounts(MotionClass::kSmall, PileLabel::kSingle, {1, 2}), InputError);
  EXPECT_THROW(m.setCounts(MotionClass::kSmall, PileLabel::kSingle, {1, 2, -1, 0}), InputError);
  m.addExample(0.9, MotionClass::kSmall, PileLabel::kSingle);
  EXPECT_EQ(m.counts(MotionClass::kSmall, PileLabel::kSingle), (std::vector<double>{0, 0, 0, 1}));
  // An empty model gives no evidence.
  EXPECT_DOUBLE_EQ(LikelihoodModel(4).ratio(0.3, MotionClass::kLarge), 1.0);
}

TEST(LikelihoodAccumulator, AccumulatesTheProductOfRatios) {
  const LikelihoodModel m = sampleModel();
  LikelihoodAccumulator acc;
  EXPECT_EQ(acc.ratio(), 1.0);
  double product = 1.0;
  for (double s : {0.95, 0.85, 0.99, 0.7}) {
    const double r = m.ratio(s, MotionClass::kLarge);
    product *= r;
    acc.add(r);
  }
  EXPECT_EQ(acc.numPushes(), 4);
  EXPECT_NEAR(acc.ratio(), product, 1e-12 * product);
  EXPECT_NEAR(acc.logRatio(), std::log(product), 1e-12);
}

TEST(LikelihoodAccumulator, ResetForgetsTheTarget) {
  LikelihoodAccumulator acc;
  acc.add(6.0);
  acc.add(2.0);
  acc.reset();
  EXPECT_EQ(acc.ratio(), 1.0);
  EXPECT_EQ(acc.numPushes(), 0);
  acc.add(3.0);
  EXPECT_DOUBLE_EQ(acc.ratio(), 3.0);
}

TEST(LikelihoodAccumulator, RejectsNonPositiveRatios) {
  LikelihoodAccumulator acc;
  EXPECT_THROW(acc.add(0.0), InputError);
  EXPECT_THROW(acc.add(-1.0), InputError);
  EXPECT_THROW(acc.add(std::nan("")), InputError);
  EXPECT_EQ(acc.numPushes(), 0);
}

}  // namespace
}  // namespace singulate::perception
