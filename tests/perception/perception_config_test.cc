// Tests for perception/perception_config: one YAML file for the whole module.
#include "perception/perception_config.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace singulate::perception {
namespace {

TEST(PerceptionConfig, DefaultsValidate) {
  Problems p;
  PerceptionConfig{}.validate(&p, "f");
  EXPECT_TRUE(p.empty());
  const PerceptionConfig empty = parsePerceptionConfig("", "mem");
  EXPECT_EQ(empty.segmentation.cluster_tolerance, SegmentationConfig{}.cluster_tolerance);
}

TEST(PerceptionConfig, ReadsEverySection) {
  const PerceptionConfig c = parsePerceptionConfig(R"(
segmentation:
  workspace_min_B: [0.3, -0.5, 0.7]
  cluster_tolerance: 0.015
push_evaluation:
  sparse: {max_corners: 50}
  matching: {stationary_distance: 0.004}
  shape: {num_perturbations: 3, yaw_candidates: 12}
likelihood_model: /tmp/model.yaml
)",
                                                   "mem");
  EXPECT_EQ(c.segmentation.workspace_min_B, Eigen::Vector3d(0.3, -0.5, 0.7));
  EXPECT_EQ(c.segmentation.cluster_tolerance, 0.015);
  EXPECT_EQ(c.push_evaluation.sparse.max_corners, 50);
  EXPECT_EQ(c.push_evaluation.matching.stationary_distance, 0.004);
  EXPECT_EQ(c.push_evaluation.shape.num_perturbations, 3);
  EXPECT_EQ(c.push_evaluation.shape.yaw_candidates, 12);
  EXPECT_EQ(c.likelihood_model, "/tmp/model.yaml");
}

TEST(PerceptionConfig, InvalidValueNamesFileAndField) {
  try {
    parsePerceptionConfig("push_evaluation:\n  dense:\n    match_radius: -0.01\n", "perception.yaml");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    ASSERT_EQ(e.problems().size(), 1u);
    EXPECT_EQ(e.problems()[0].file, "perception.yaml");
    EXPECT_EQ(e.problems()[0].field, "push_evaluation.dense.match_radius");
    EXPECT_NE(e.problems()[0].message.find("-0.01"), std::string::npos);
  }
}

TEST(PerceptionConfig, UnknownKeysAndWrongTypesAreErrors) {
  try {
    parsePerceptionConfig("segmentation:\n  cluster_tolerence: 0.01\n  min_cluster_points: many\n", "p.yaml");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    ASSERT_EQ(e.problems().size(), 2u);
    EXPECT_EQ(e.problems()[0].field, "segmentation.min_cluster_points");
    EXPECT_EQ(e.problems()[1].field, "segmentation.cluster_tolerence");
  }
  EXPECT_THROW(parsePerceptionConfig("segmentation: [1, 2]\n", "p.yaml"), InputError);
  EXPECT_THROW(parsePerceptionConfig("segmentation: {clustering: kmeans}\n", "p.yaml"), InputError);
}

TEST(PerceptionConfig, RelativeModelPathResolvesAgainstTheConfigFolder) {
  const auto dir = std::filesystem::temp_directory_path() / "singulate_perception_config_test";
  std::filesystem::create_directories(dir);
  {
    std::ofstream out(dir / "perception.yaml");
    out << "likelihood_model: models/m.yaml\n";
  }
  const PerceptionConfig c = loadPerceptionConfig((dir / "perception.yaml").string());
  EXPECT_EQ(c.likelihood_model, (dir / "models/m.yaml").string());
  EXPECT_THROW(loadPerceptionConfig((dir / "missing.yaml").string()), InputError);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace singulate::perception
