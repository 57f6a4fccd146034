#pragma once
// A fake robot for planner tests: its arm reaches every pose at x <= max_x (base frame) and
// none beyond; it counts the reach queries and answers nothing else.

#include <stdexcept>
#include <string>

#include "robot/robot_interface.h"

namespace singulate::planning::testing {

class ReachUpToX : public RobotInterface {
 public:
  explicit ReachUpToX(double max_x) : max_x_(max_x) {}
  Frame observe() override { throw std::logic_error("not used"); }
  ActionReport push(const PushPlan&) override { throw std::logic_error("not used"); }
  GraspReport grasp(const GraspPlan&) override { throw std::logic_error("not used"); }
  PlaceReport place() override { throw std::logic_error("not used"); }
  double clockSeconds() const override { return 0.0; }
  double maxGripperOpening() const override { return 0.09; }
  std::string whyUnreachable(const PushPlan& plan) const override {
    ++push_queries;
    const Eigen::Vector3d end = plan.start_B + (plan.approach_m + plan.length_m) * plan.direction_B;
    return std::max(plan.start_B.x(), end.x()) > max_x_ ? "push start or end beyond x = " + std::to_string(max_x_)
                                                        : std::string();
  }
  std::string whyUnreachable(const GraspPlan& plan) const override {
    ++grasp_queries;
    return plan.grasp_B.x() > max_x_ ? "grasp beyond x = " + std::to_string(max_x_) : std::string();
  }
  TableReach tableReach() const override { return table_reach; }
  mutable int push_queries = 0, grasp_queries = 0;
  TableReach table_reach;  ///< unbounded unless a test sets it

 private:
  double max_x_;
};

}  // namespace singulate::planning::testing
