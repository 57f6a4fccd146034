// Physics benchmarks: one 240 Hz step of a settled paper_a pile with the
// PR2, and generating + settling a 12-item pile.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>

#include "common/paths.h"
#include "sim/robot/arm_kinematics.h"
#include "sim/robot/robot_model.h"
#include "sim/world/scene.h"

namespace singulate::sim {
namespace {

// Args: solver iterations, pile seed. The pile is settled and has been left 2.5 s more, so
// its items are asleep, as between actions in an episode.
void BM_PhysicsStepSettledPaperA(benchmark::State& state) {
  ScenarioSpec spec = loadScenario(dataPath("scenarios/paper_a.yaml"));
  spec.physics.solver_iterations = static_cast<int>(state.range(0));
  auto scene = Scene::build(spec, static_cast<std::uint64_t>(state.range(1)), ItemLibrary::shipped());
  scene->world().step(600);
  int sleeping = 0;
  for (const auto& s : scene->world().items()) sleeping += s.sleeping;
  for (auto _ : state) scene->world().step();
  state.SetLabel(std::to_string(sleeping) + " of 12 items asleep" +
                 (scene->world().robotInContact() ? ", robot touching something" : ""));
}
BENCHMARK(BM_PhysicsStepSettledPaperA)->ArgsProduct({{10}, {1, 2, 3, 4}})->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);

// Arg: physics.box_shapes (0: convex hulls, the default; 1: box hulls as boxes).
void BM_PhysicsStepWokenPaperA(benchmark::State& state) {
  // Every item awake: the cost while the arm is pushing into the pile.
  ScenarioSpec spec = loadScenario(dataPath("scenarios/paper_a.yaml"));
  spec.physics.box_shapes = state.range(0) != 0;
  auto scene = Scene::build(spec, 1, ItemLibrary::shipped());
  World& world = scene->world();
  for (auto _ : state) {
    state.PauseTiming();
    for (int id = 1; id <= world.itemCount(); ++id) world.setItemPose(id, world.item(id).X_BM);
    state.ResumeTiming();
    world.step();
  }
  state.SetLabel(std::string("240 Hz step, PR2 + 12 awake items") + (spec.physics.box_shapes ? ", box shapes" : ""));
}
BENCHMARK(BM_PhysicsStepWokenPaperA)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

void BM_GenerateAndSettlePile12(benchmark::State& state) {
  const ScenarioSpec spec = loadScenario(dataPath("scenarios/paper_a.yaml"));
  std::uint64_t seed = 1;
  for (auto _ : state) {
    auto scene = Scene::build(spec, seed++, ItemLibrary::shipped());
    benchmark::DoNotOptimize(scene);
  }
  state.SetLabel("paper_a, new seed each iteration");
}
BENCHMARK(BM_GenerateAndSettlePile12)->Unit(benchmark::kMillisecond)->Iterations(10)->Repetitions(3)->ReportAggregatesOnly(true);

// The PR2's right arm chain, as SimulatedPr2 solves it. Poses are in torso_lift_link, whose
// axes are the base frame's (the torso only lifts).
const ArmKinematics& pr2Arm() {
  static const RobotModel model = RobotModel::fromFile(dataPath("assets/pr2/pr2.urdf"));
  static const ArmKinematics arm(model, kPr2ArmBaseLink, kPr2ToolLink);
  return arm;
}

Eigen::Isometry3d topDownInTorso(const Eigen::Vector3d& p_T, double closing_yaw_rad) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = topDownToolRotation(closing_yaw_rad);
  X.translation() = p_T;
  return X;
}

// One Cartesian waypoint of a move: the pose ~4 mm on from the last solution, warm-started from
// it, along a line from a start configuration, as SimulatedPr2::moveLinear solves them.
// Arg 0: a 20 cm line over the middle of the pile region.
// Arg 1: a 36 cm move recorded in a paper_b episode, along which the shoulder lift sits on its
// lower limit (-0.52 rad), as it does for many of an episode's waypoints.
void BM_IkWaypoint4mm(benchmark::State& state) {
  const ArmKinematics& arm = pr2Arm();
  Eigen::VectorXd q(arm.dof());
  Eigen::Isometry3d X_start = Eigen::Isometry3d::Identity();
  Eigen::Vector3d p_end;
  if (state.range(0) == 0) {
    X_start = topDownInTorso({0.55, -0.15, 0.05}, 0.3);
    p_end = X_start.translation() + 0.2 * Eigen::Vector3d(1, 0.5, -0.3).normalized();
    const IkResult first = arm.inverse(X_start, Eigen::VectorXd::Zero(arm.dof()));
    if (!first.ok) {
      state.SkipWithError(("start pose: " + first.reason).c_str());
      return;
    }
    q = first.q;
  } else {
    X_start.matrix().topRows<3>() << 0.000116, 0.128187, -0.991750, 0.716767,  //
        0.000027, -0.991750, -0.128187, -0.097235,                            //
        -1.000000, -0.000012, -0.000118, -0.040805;
    p_end = {0.500469, -0.383261, -0.040805};
    q << -0.130111, -0.522371, -2.336285, -0.936616, -0.689649, -1.381458, 0.374146;
  }
  const Eigen::Vector3d p_start = X_start.translation();
  const Eigen::VectorXd q_start = q;
  const int n = static_cast<int>(std::ceil((p_end - p_start).norm() / 0.004));
  int k = 0, failed = 0, at_limit = 0;
  for (auto _ : state) {
    const int step = k++ % n;  // the move again and again, from its start configuration
    if (step == 0) q = q_start;
    const double a = static_cast<double>(step + 1) / n;
    Eigen::Isometry3d X = X_start;
    X.translation() = (1 - a) * p_start + a * p_end;
    const IkResult ik = arm.inverse(X, q);
    if (ik.ok) q = ik.q; else ++failed;
    at_limit += std::abs(q[1] - arm.lowerLimits()[1]) < 1e-6;
  }
  state.SetLabel(std::to_string(failed) + " failed, " + std::to_string(100 * at_limit / std::max(1, k)) +
                 " % with the shoulder lift on its limit");
}
BENCHMARK(BM_IkWaypoint4mm)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);

// A pose beyond the top-down reach: every seed runs until the solver gives up. The planners'
// reach checks pay this for each push or grasp they reject.
void BM_IkUnreachable(benchmark::State& state) {
  const ArmKinematics& arm = pr2Arm();
  const Eigen::VectorXd seed = Eigen::VectorXd::Zero(arm.dof());
  int solved = 0;
  for (auto _ : state) solved += arm.inverse(topDownInTorso(Eigen::Vector3d(0.95, -0.15, -0.03), 0.3), seed).ok;
  state.SetLabel(std::to_string(solved) + " solved (expected 0)");
}
BENCHMARK(BM_IkUnreachable)->Unit(benchmark::kMillisecond)->Repetitions(3)->ReportAggregatesOnly(true);

}  // namespace
}  // namespace singulate::sim

BENCHMARK_MAIN();
