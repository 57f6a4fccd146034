// Tests for decision/episode_config: defaults, strict YAML, command-line overrides, hash.
#include "decision/episode_config.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <functional>

#include "common/paths.h"

namespace singulate::decision {
namespace {

std::vector<std::string> fields(const InputError& e) {
  std::vector<std::string> out;
  for (const Problem& p : e.problems()) out.push_back(p.field);
  return out;
}

TEST(InteractionConfig, DefaultsValidateAndMatchThePaper) {
  const InteractionConfig c;
  Problems p;
  c.validate(&p, "defaults");
  EXPECT_TRUE(p.empty()) << (p.empty() ? "" : p.list()[0].str());
  EXPECT_EQ(c.strategy, "adaptive");
  EXPECT_EQ(c.pushes_before_grasp, 2);
  EXPECT_EQ(c.ratio_threshold, 12.0);
  EXPECT_EQ(c.min_pushes_adaptive, 2);
  EXPECT_EQ(c.max_pushes_per_target, 10);
  EXPECT_EQ(c.max_actions, 400);
  EXPECT_NO_THROW(loadInteractionConfig(""));
}

TEST(InteractionConfig, ShippedLikelihoodModelPathExists) {
  EXPECT_TRUE(std::filesystem::exists(likelihoodModelPath(InteractionConfig{})));
}

TEST(InteractionConfig, YamlLoadsNestedSectionsAndKeepsDefaults) {
  const InteractionConfig c = parseInteractionConfig(R"(
strategy: fixed
pushes_before_grasp: 5
push_planner: {max_push_length_m: 0.03}
grasp_planner: {pregrasp_height_m: 0.12}
perception:
  segmentation: {cluster_tolerance: 0.012}
  push_evaluation: {registration: shape, ransac: {iterations: 50}}
)",
                                                     "mem.yaml");
  EXPECT_EQ(c.strategy, "fixed");
  EXPECT_EQ(c.pushes_before_grasp, 5);
  EXPECT_EQ(c.ratio_threshold, 12.0);
  EXPECT_EQ(c.push.max_push_length_m, 0.03);
  EXPECT_EQ(c.grasp.pregrasp_height_m, 0.12);
  EXPECT_EQ(c.perception.segmentation.cluster_tolerance, 0.012);
  EXPECT_EQ(c.perception.push_evaluation.registration, perception::RegistrationMethod::kShape);
  EXPECT_EQ(c.perception.push_evaluation.ransac.iterations, 50);
}

TEST(InteractionConfig, UnknownKeysAndBadValuesAreNamed) {
  try {
    parseInteractionConfig("strategy: fixed\nratio_treshold: 3\nperception: {segmentation: {tolerance: 1}}\n",
                           "mem.yaml");
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_EQ(fields(e), (std::vector<std::string>{"perception.segmentation.tolerance", "ratio_treshold"}));
    EXPECT_EQ(e.problems()[0].file, "mem.yaml");
  }
  try {
    parseInteractionConfig("strategy: greedy\nmax_actions: 0\nratio_threshold: -1\n", "mem.yaml");
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_EQ(fields(e), (std::vector<std::string>{"strategy", "ratio_threshold", "max_actions"}));
  }
}

TEST(InteractionConfig, StrategyThatCouldNeverGraspIsRejected) {
  try {
    parseInteractionConfig("strategy: fixed\npushes_before_grasp: 12\nmax_pushes_per_target: 10\n", "mem.yaml");
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_EQ(fields(e), (std::vector<std::string>{"pushes_before_grasp"}));
  }
  EXPECT_NO_THROW(parseInteractionConfig("pushes_before_grasp: 11\n", "mem.yaml"));
}

TEST(InteractionConfig, FailedSpotRuleIsReadAndChecked) {
  const InteractionConfig c =
      parseInteractionConfig("max_failed_actions_at_spot: 5\nfailed_spot_radius_m: 0.05\n", "mem.yaml");
  EXPECT_EQ(c.max_failed_actions_at_spot, 5);
  EXPECT_EQ(c.failed_spot_radius_m, 0.05);
  try {
    parseInteractionConfig("max_failed_actions_at_spot: 0\nfailed_spot_radius_m: -1\n", "mem.yaml");
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_EQ(fields(e), (std::vector<std::string>{"max_failed_actions_at_spot", "failed_spot_radius_m"}));
  }
}

TEST(InteractionConfig, CommandLineOverridesLoadOnTopOfTheFile) {
  const InteractionConfig c = parseInteractionConfig(
      "strategy: fixed\nratio_threshold: 3\n", "mem.yaml",
      {"strategy=adaptive", "ratio_threshold=4.5", "perception.segmentation.cluster_tolerance=0.02",
       "perception.segmentation.min_cluster_points=80", "max_actions=7", "max_actions=9"});
  EXPECT_EQ(c.strategy, "adaptive");
  EXPECT_EQ(c.ratio_threshold, 4.5);
  EXPECT_EQ(c.perception.segmentation.cluster_tolerance, 0.02);
  EXPECT_EQ(c.perception.segmentation.min_cluster_points, 80);
  EXPECT_EQ(c.max_actions, 9);  // the last repeat wins
}

TEST(InteractionConfig, BadOverridesNameCli) {
  InteractionConfig c;
  try {
    applyOverrides(&c, {"ratio_threshold", "max_actions=lots", "pushplanner.x=1"});
    FAIL() << "no throw";
  } catch (const InputError& e) {
    ASSERT_EQ(e.problems().size(), 1u);  // malformed ones are reported before loading
    EXPECT_EQ(e.problems()[0].file, "<cli>");
    EXPECT_EQ(e.problems()[0].field, "ratio_threshold");
  }
  try {
    applyOverrides(&c, {"max_actions=lots", "pushplanner.x=1", "strategy=greedy"});
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_EQ(fields(e), (std::vector<std::string>{"max_actions", "pushplanner"}));
    EXPECT_EQ(e.problems()[0].file, "<cli>");
  }
  try {
    applyOverrides(&c, {"strategy=greedy"});
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_EQ(fields(e), (std::vector<std::string>{"strategy"}));
  }
  EXPECT_THROW(applyOverrides(&c, {"a..b=1"}), InputError);
  EXPECT_THROW(applyOverrides(&c, {"max_actions="}), InputError);
  EXPECT_THROW(applyOverrides(&c, {"perception=1", "perception.segmentation.cluster_tolerance=0.02"}), InputError);
}

TEST(InteractionConfig, HashIsStableAndSeesEveryLevel) {
  const InteractionConfig a;
  EXPECT_EQ(configHash(a), configHash(InteractionConfig{}));
  EXPECT_EQ(configHash(a).size(), 16u);
  EXPECT_EQ(toJson(a).dump(1), toJson(parseInteractionConfig("strategy: adaptive\n", "mem.yaml")).dump(1));
  EXPECT_EQ(configHash(a), configHash(parseInteractionConfig("strategy: adaptive\n", "mem.yaml")));
  InteractionConfig b;
  b.ratio_threshold = 6.5;
  EXPECT_NE(configHash(a), configHash(b));
  InteractionConfig c;
  c.perception.push_evaluation.dense.match_radius = 0.007;
  EXPECT_NE(configHash(a), configHash(c));
  InteractionConfig d;
  d.push.repeat_penalty_m = 0.06;
  EXPECT_NE(configHash(a), configHash(d));
  InteractionConfig e;
  e.push.aim_offset_m = 0.015;
  EXPECT_NE(configHash(a), configHash(e));
  EXPECT_EQ(toJson(e)["push_planner"]["aim_offset_m"], 0.015);
}

TEST(InteractionConfig, JsonDumpIsCanonical) {
  const nlohmann::ordered_json j = toJson(InteractionConfig{});
  EXPECT_EQ(j.begin().key(), "strategy");
  EXPECT_EQ(j["perception"]["segmentation"]["clustering"], "organized");
  EXPECT_EQ(j["perception"]["push_evaluation"]["registration"], "sparse_then_shape");
  EXPECT_EQ(toJson(InteractionConfig{}).dump(), j.dump());
}

TEST(InteractionConfig, TheDumpReadBackAsAConfigFileIsTheSameConfig) {
  // Every key the dump writes is one the file reader accepts, and every field read is dumped
  // (so hashed): the fields once left out of the hand-written dump change the hash too.
  InteractionConfig changed;
  changed.strategy = "fixed";
  changed.push.clearance_margin_m = 0.004;
  changed.push.reach_keep_footprint_margin_m = 0.01;
  changed.grasp.max_reach_checks = 7;
  changed.grasp.seen_points.turn_cost = 0.25;
  changed.perception.segmentation.clustering = perception::ClusteringMethod::kEuclidean;
  changed.perception.push_evaluation.registration = perception::RegistrationMethod::kShape;
  const InteractionConfig back = parseInteractionConfig(toJson(changed).dump(), "dump.json");
  EXPECT_EQ(toJson(back).dump(), toJson(changed).dump());
  EXPECT_EQ(back.grasp.max_reach_checks, 7);
  for (auto change : std::vector<std::function<void(InteractionConfig&)>>{
           [](InteractionConfig& c) { c.push.clearance_margin_m = 0.004; },
           [](InteractionConfig& c) { c.push.reach_keep_footprint_margin_m = 0.01; },
           [](InteractionConfig& c) { c.grasp.max_reach_checks = 7; }}) {
    InteractionConfig c;
    change(c);
    EXPECT_NE(configHash(c), configHash(InteractionConfig{}));
  }
}

TEST(InteractionConfig, MissingFileThrowsNamingIt) {
  try {
    loadInteractionConfig("/nonexistent/interaction.yaml");
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_EQ(e.problems()[0].file, "/nonexistent/interaction.yaml");
  }
}

}  // namespace
}  // namespace singulate::decision
