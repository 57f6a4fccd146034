#include "sim/scenario/scenario.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/paths.h"
#include "common/yaml_fields.h"

namespace singulate::sim {
namespace {
namespace fs = std::filesystem;

std::vector<Problem> problemsOf(const std::string& yaml) {
  Problems p;
  parseScenario(parseYaml(yaml, "test.yaml"), "test.yaml", &p);
  return p.list();
}

bool mentions(const std::vector<Problem>& problems, const std::string& field) {
  for (const auto& p : problems)
    if (p.field == field) return true;
  return false;
}

const char* kMinimal = "items: [{type: box_checker, count: 2}]\n";

TEST(Scenario, DefaultsValidate) {
  EXPECT_TRUE(problemsOf(kMinimal).empty());
  const ScenarioSpec s = defaultScenario();
  EXPECT_EQ(s.name, "default");
  EXPECT_GT(s.itemCount(), 1);
}

TEST(Scenario, EveryShippedScenarioChecksClean) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(dataPath("scenarios"))) {
    if (entry.path().extension() != ".yaml") continue;
    ++count;
    const auto problems = checkScenarioFile(entry.path());
    EXPECT_TRUE(problems.empty()) << entry.path() << ": " << (problems.empty() ? "" : problems[0].str());
  }
  EXPECT_GE(count, 7);
}

TEST(Scenario, PaperPilesHaveThePapersItemCounts) {
  EXPECT_EQ(loadScenario(dataPath("scenarios/paper_a.yaml")).itemCount(), 12);
  EXPECT_EQ(loadScenario(dataPath("scenarios/paper_b.yaml")).itemCount(), 12);
  EXPECT_EQ(loadScenario(dataPath("scenarios/paper_c.yaml")).itemCount(), 10);
  EXPECT_EQ(loadScenario(dataPath("scenarios/paper_d.yaml")).itemCount(), 12);
  EXPECT_EQ(loadScenario(dataPath("scenarios/single_item.yaml")).itemCount(), 1);
}

TEST(Scenario, BadValuesAreNamedFieldByField) {
  const auto p = problemsOf(
      "items: [{type: box_checker, count: -1}]\n"
      "physics: {time_step: -0.01, sleep_linear_speed: -1}\n"
      "camera: {fx: 0, min_range: 5, max_range: 4}\n"
      "table: {size: [0.5, .nan]}\n");
  EXPECT_TRUE(mentions(p, "items[0].count"));
  EXPECT_TRUE(mentions(p, "physics.time_step"));
  EXPECT_TRUE(mentions(p, "physics.sleep_linear_speed"));
  EXPECT_TRUE(mentions(p, "camera.fx"));
  EXPECT_TRUE(mentions(p, "camera.max_range"));
  EXPECT_TRUE(mentions(p, "table.size[1]"));
}

TEST(Scenario, TheManipulationMapSetsHowThePr2Moves) {
  Problems p;
  const ScenarioSpec s = parseScenario(
      parseYaml(std::string(kMinimal) + "manipulation: {kinematic_free_moves: false, transfer_speed: 0.1}\n", "test.yaml"),
      "test.yaml", &p);
  EXPECT_TRUE(p.empty());
  EXPECT_FALSE(s.manipulation.kinematic_free_moves);
  EXPECT_DOUBLE_EQ(s.manipulation.transfer_speed, 0.1);
  EXPECT_TRUE(defaultScenario().manipulation.kinematic_free_moves);
  const auto bad = problemsOf(std::string(kMinimal) + "manipulation: {kinematic_clearance_m: -1, trasnfer_speed: 1}\n");
  EXPECT_TRUE(mentions(bad, "manipulation.kinematic_clearance_m"));
  EXPECT_TRUE(mentions(bad, "manipulation.trasnfer_speed"));
}

TEST(Scenario, TheManipulationMapSetsRetractJointsByNameAndChecksThem) {
  Problems p;
  const ScenarioSpec s = parseScenario(
      parseYaml(std::string(kMinimal) + "manipulation: {retract_joints: {r_elbow_flex_joint: -1.2}}\n", "test.yaml"),
      "test.yaml", &p);
  EXPECT_TRUE(p.empty());
  EXPECT_DOUBLE_EQ(s.manipulation.retract_joints.at("r_elbow_flex_joint"), -1.2);
  EXPECT_DOUBLE_EQ(s.manipulation.retract_joints.at("r_shoulder_pan_joint"), -1.6);  // the others keep theirs
  EXPECT_EQ(s.manipulation.retract_joints.size(), 7u);
  const auto bad = problemsOf(std::string(kMinimal) +
                              "manipulation: {retract_joints: {r_elbo_flex_joint: 0, r_wrist_flex_joint: 9}}\n");
  EXPECT_TRUE(mentions(bad, "manipulation.retract_joints.r_elbo_flex_joint"));
  EXPECT_TRUE(mentions(bad, "manipulation.retract_joints.r_wrist_flex_joint"));
  EXPECT_TRUE(mentions(problemsOf(std::string(kMinimal) + "manipulation: {retract_joints: [1, 2]}\n"),
                       "manipulation.retract_joints"));
}

TEST(Scenario, UnknownKeysAndPileOffTheTableAreProblems) {
  const auto p = problemsOf("items: [{type: box_checker}]\npile: {centre: [3.0, 0.0]}\ntabel: {}\n");
  EXPECT_TRUE(mentions(p, "pile.centre"));
  EXPECT_TRUE(mentions(p, "tabel"));
}

TEST(Scenario, CheckReportsUnknownItemTypesAndMissingFiles) {
  const auto path = fs::temp_directory_path() / "singulate_scenario_check.yaml";
  { std::ofstream(path) << "items: [{type: unicorn, count: 1}]\nrobot: {urdf: nowhere.urdf}\n"; }
  const auto problems = checkScenarioFile(path);
  EXPECT_TRUE(mentions(problems, "items[0].type"));
  EXPECT_TRUE(mentions(problems, "robot.urdf"));
  fs::remove(path);
  EXPECT_FALSE(checkScenarioFile("/nonexistent.yaml").empty());
}

TEST(Scenario, MalformedYamlIsAnInputError) {
  const auto path = fs::temp_directory_path() / "singulate_scenario_bad.yaml";
  { std::ofstream(path) << "items: [{type: box\n  : ]]"; }
  EXPECT_THROW(loadScenario(path), InputError);
  fs::remove(path);
  EXPECT_THROW(loadScenario("/nonexistent.yaml"), InputError);
}

TEST(Scenario, JointOverridesMergeWithTheTuck) {
  Problems p;
  const ScenarioSpec s =
      parseScenario(parseYaml("items: [{type: box_checker}]\nrobot: {joints: {r_elbow_flex_joint: -0.5}}\n", "t"), "t", &p);
  ASSERT_TRUE(p.empty());
  const auto q = s.robotJoints();
  EXPECT_EQ(q.at("r_elbow_flex_joint"), -0.5);
  EXPECT_EQ(q.at("l_elbow_flex_joint"), RobotPoseSpec{}.joints.at("l_elbow_flex_joint"));
  EXPECT_EQ(q.at("torso_lift_joint"), 0.2);
}

}  // namespace
}  // namespace singulate::sim
