// Manipulation benchmarks: wall time of one push and one grasp primitive (physics, IK,
// motor tracking) on a settled 12-item pile, the ratio of simulated robot time to wall
// time, and the grasp planner's time; grasp benchmarks take the planner's method as
// their argument (0 footprint, 1 seen_points).
#include <benchmark/benchmark.h>

#include <chrono>

#include "common/paths.h"
#include "common/random.h"
#include "perception/segmentation.h"
#include "planning/grasp_planner.h"
#include "planning/push_planner.h"
#include "sim/pr2/simulated_pr2.h"

namespace singulate::sim {
namespace {

struct Setup {
  std::unique_ptr<Scene> scene;
  std::unique_ptr<SimulatedPr2> robot;
  perception::SceneState units;
};

Setup prepare(std::uint64_t seed) {
  Setup s;
  s.scene = Scene::build(loadScenario(dataPath("scenarios/paper_a.yaml")), seed, ItemLibrary::shipped());
  s.robot = std::make_unique<SimulatedPr2>(*s.scene, ManipulationConfig{}, seed);
  RandomGenerator rng(seed);
  s.units = perception::segmentScene(s.robot->observe(), perception::SegmentationConfig{}, rng).scene;
  return s;
}

int smallest(const perception::SceneState& scene) {
  int best = 1;
  for (const auto& u : scene.units)
    if (u.footprint_area_m2 < scene.find(best)->footprint_area_m2) best = u.id;
  return best;
}

void BM_PushPrimitivePaperA(benchmark::State& state) {
  std::uint64_t seed = 1;
  double robot_s = 0.0, wall_s = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    Setup s = prepare(seed++);
    const auto plan = planning::planPush(s.units, smallest(s.units), planning::PushPlannerConfig{});
    const double clock0 = s.robot->clockSeconds();
    const auto t0 = std::chrono::steady_clock::now();
    state.ResumeTiming();
    if (plan.status == planning::PlanStatus::kOk) benchmark::DoNotOptimize(s.robot->push(plan.plan));
    state.PauseTiming();
    wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    robot_s += s.robot->clockSeconds() - clock0;
    state.ResumeTiming();
  }
  state.counters["sim_to_wall"] = robot_s / std::max(wall_s, 1e-9);
}
BENCHMARK(BM_PushPrimitivePaperA)->Unit(benchmark::kMillisecond)->Iterations(8)->Repetitions(3)->ReportAggregatesOnly(true);

// The grasp planner's method by benchmark argument: 0 footprint, 1 seen_points (the default).
planning::GraspPlannerConfig plannerOf(const benchmark::State& state) {
  planning::GraspPlannerConfig c;
  c.method = state.range(0) == 0 ? "footprint" : "seen_points";
  return c;
}

void BM_GraspPrimitivePaperA(benchmark::State& state) {
  std::uint64_t seed = 1;
  double robot_s = 0.0, wall_s = 0.0;
  const planning::GraspPlannerConfig planner = plannerOf(state);
  for (auto _ : state) {
    state.PauseTiming();
    Setup s = prepare(seed++);
    const GraspPlan plan = planning::planGrasp(s.units, smallest(s.units), planner, 0.09);
    const double clock0 = s.robot->clockSeconds();
    const auto t0 = std::chrono::steady_clock::now();
    state.ResumeTiming();
    benchmark::DoNotOptimize(s.robot->grasp(plan));
    state.PauseTiming();
    wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    robot_s += s.robot->clockSeconds() - clock0;
    state.ResumeTiming();
  }
  state.counters["sim_to_wall"] = robot_s / std::max(wall_s, 1e-9);
}
BENCHMARK(BM_GraspPrimitivePaperA)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(8)->Repetitions(3)->ReportAggregatesOnly(true);

// Planning alone: one grasp plan for every unit of a segmented paper_a frame.
void BM_PlanGraspsPaperA(benchmark::State& state) {
  const Setup s = prepare(1);
  const planning::GraspPlannerConfig planner = plannerOf(state);
  for (auto _ : state) {
    for (const auto& u : s.units.units) benchmark::DoNotOptimize(planning::planGrasp(s.units, u.id, planner, 0.09));
  }
  state.counters["units"] = static_cast<double>(s.units.units.size());
}
BENCHMARK(BM_PlanGraspsPaperA)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);

}  // namespace
}  // namespace singulate::sim

BENCHMARK_MAIN();
