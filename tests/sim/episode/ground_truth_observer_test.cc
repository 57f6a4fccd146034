// Ground truth of an action on a hand-made observation: the target unit's true items
// come from the label image, their types from the world, and both reach the log's JSON.
#include "sim/episode/ground_truth_observer.h"

#include <gtest/gtest.h>

#include <numeric>

#include "sim/objects/item_type.h"

namespace singulate::sim {
namespace {

Eigen::Isometry3d at(double x, double y, double z) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

// A robot that does nothing: the observer only needs something to forward to.
class IdleRobot final : public RobotInterface {
 public:
  Frame observe() override { return {}; }
  ActionReport push(const PushPlan&) override { return {}; }
  GraspReport grasp(const GraspPlan&) override { return {}; }
  PlaceReport place() override { return {}; }
  double clockSeconds() const override { return 0.0; }
  double maxGripperOpening() const override { return 0.08; }
  std::string whyUnreachable(const PushPlan&) const override { return ""; }
  std::string whyUnreachable(const GraspPlan&) const override { return ""; }
};

// Items 1 (toy_l) and 2 (box_checker) on the table; a 10 x 10 label image whose upper
// half is item 2 and lower half item 1. Unit 1 covers the upper half, unit 2 the whole image.
class GroundTruthObserverTest : public ::testing::Test {
 protected:
  GroundTruthObserverTest() : world_(PhysicsConfig{}, TableSpec{}), robot_(idle_, world_, timer_) {
    world_.addItem(ItemLibrary::shipped().get("toy_l"), at(0.6, -0.2, 0.85));
    world_.addItem(ItemLibrary::shipped().get("box_checker"), at(0.6, 0.0, 0.85));
    frame_.labels = cv::Mat(10, 10, CV_16UC1, cv::Scalar(1));
    frame_.labels.rowRange(0, 5).setTo(cv::Scalar(2));
    perception::SpatialUnit upper;
    upper.id = 1;
    upper.pixel_indices.resize(50);
    std::iota(upper.pixel_indices.begin(), upper.pixel_indices.end(), 0);
    perception::SpatialUnit whole;
    whole.id = 2;
    whole.pixel_indices.resize(100);
    std::iota(whole.pixel_indices.begin(), whole.pixel_indices.end(), 0);
    segmentation_.scene.units = {upper, whole};
    segmentation_.scene.width = 10;
    segmentation_.scene.height = 10;
  }

  // The truth of one executed grasp on `unit`.
  ActionTruth graspOn(int unit) {
    GroundTruthObserver observer(world_, robot_, timer_, perception::UnitMatchingConfig{});
    observer.onObservation(0, frame_, segmentation_);
    decision::ActionRecord record;
    record.kind = decision::ActionKind::kGrasp;
    record.target_unit_id = unit;
    observer.onActionPlanned(record);
    robot_.grasp(GraspPlan{});
    record.observation_after = 1;
    observer.onAction(record);
    EXPECT_EQ(observer.actions().size(), 1u);
    return observer.actions().back();
  }

  IdleRobot idle_;
  WallTimer timer_;
  World world_;
  GroundTruthRobot robot_;
  Frame frame_;
  perception::SegmentationResult segmentation_;
};

TEST_F(GroundTruthObserverTest, TruthCarriesTheTypeOfEachTargetItemInIdOrder) {
  const ActionTruth two = graspOn(2);
  EXPECT_EQ(two.target_item_ids, (std::vector<int>{1, 2}));
  EXPECT_EQ(two.target_item_types, (std::vector<std::string>{"toy_l", "box_checker"}));
  const ActionTruth one = graspOn(1);
  EXPECT_EQ(one.target_item_ids, std::vector<int>{2});
  EXPECT_EQ(one.target_item_types, std::vector<std::string>{"box_checker"});
  // Nothing was lifted: an empty grasp on a single-item unit.
  ASSERT_TRUE(one.outcome.has_value());
  EXPECT_EQ(*one.outcome, metrics::GraspOutcome::kEmptySingle);
}

TEST_F(GroundTruthObserverTest, TheLogsTruthRecordHoldsTheTypesBesideTheIds) {
  const nlohmann::ordered_json j = toJson(graspOn(2));
  EXPECT_EQ(j["target_item_ids"], nlohmann::json::array({1, 2}));
  EXPECT_EQ(j["target_item_types"], nlohmann::json::array({"toy_l", "box_checker"}));
  EXPECT_EQ(j["outcome"], "empty_multiple");
}

TEST_F(GroundTruthObserverTest, AUnitOfNoItemHasNoTypes) {
  segmentation_.scene.units[0].id = 7;  // the planned unit 1 is not in the scene
  const ActionTruth none = graspOn(1);
  EXPECT_TRUE(none.target_item_ids.empty());
  EXPECT_TRUE(none.target_item_types.empty());
  EXPECT_EQ(toJson(none)["target_item_types"], nlohmann::json::array());
}

}  // namespace
}  // namespace singulate::sim
