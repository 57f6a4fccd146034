// Physics benchmarks (issue 2): one 240 Hz step of a settled paper_a pile with the
// PR2, and generating + settling a 12-item pile.
#include <benchmark/benchmark.h>

#include "common/paths.h"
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

void BM_PhysicsStepWokenPaperA(benchmark::State& state) {
  // Every item awake: the cost while the arm is pushing into the pile.
  const ScenarioSpec spec = loadScenario(dataPath("scenarios/paper_a.yaml"));
  auto scene = Scene::build(spec, 1, ItemLibrary::shipped());
  World& world = scene->world();
  for (auto _ : state) {
    state.PauseTiming();
    for (int id = 1; id <= world.itemCount(); ++id) world.setItemPose(id, world.item(id).X_BM);
    state.ResumeTiming();
    world.step();
  }
  state.SetLabel("240 Hz step, PR2 + 12 awake items");
}
BENCHMARK(BM_PhysicsStepWokenPaperA)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);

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

}  // namespace
}  // namespace singulate::sim

BENCHMARK_MAIN();
