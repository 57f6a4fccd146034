// Grasp trials against ground truth, as a Markdown table: per shipped item type and
// neighbour layout, over seeded trials (sim/pr2/grasp_trial.h), how often the core's
// grasp planner and the simulated PR2 lift the item alone ("counted"), close on nothing
// ("empty"), lift more than the item, or land a finger on a neighbour. Gaps to the
// neighbours run from 1 to 2 cm with the seed, one-sided neighbours alternate sides
// (graspTrialSpecForSeed, as in tests/sim/pr2/grasp_trial_test.cc).
// Not a Google Benchmark: a plain run that prints the table, and the misses on request.
//
// With --piles, grasps in piles instead: per pile file and seed, each of --picks trials
// grasps a different unit that shows exactly one item (a fresh build each), and the table
// is per item type over all piles, with how many plans had both pads clear and how many of
// those counted. --multi grasps units of several items instead (for the landings).
//
//   grasp_trials [--seeds N] [--types a,b,...] [--layouts alone,...] [--noise on|off]
//                [--planner FILE] [--perception FILE] [--piles a.yaml,... --picks K] [--list-misses]
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "common/config_fields.h"
#include "common/paths.h"
#include "common/yaml_fields.h"
#include "perception/perception_config.h"
#include "sim/pr2/grasp_trial.h"

namespace singulate::sim {
namespace {

const std::vector<GraspTrialLayout> kLayouts = {GraspTrialLayout::kAlone, GraspTrialLayout::kAcrossNarrow,
                                                GraspTrialLayout::kAlongLong, GraspTrialLayout::kBothNarrow,
                                                GraspTrialLayout::kTouchingPair};

// Tallies of trials on one item type (or one layout of it).
struct Tally {
  int n = 0, counted = 0, empty = 0, more = 0, over = 0, failed = 0, unseen = 0;
  int clear = 0, clear_counted = 0;  // plans with both pads clear of seen points
  void add(const GraspTrial& t) {
    if (t.status != GraspTrialStatus::kOk) {
      ++unseen;
      return;
    }
    ++n;
    counted += t.counted();
    failed += t.report.status != ActionStatus::kDone;
    empty += t.report.status == ActionStatus::kDone && !t.report.holding;
    more += t.lifted_item_ids.size() > 1;
    over += t.landed_on_neighbour;
    clear += t.plan.why_not_clear.empty();
    clear_counted += t.plan.why_not_clear.empty() && t.counted();
  }
};

std::string miss(const GraspTrial& t, const std::string& what) {
  return fmt::format("- {}{}: {}; plan yaw {:.0f} deg width {:.1f} mm at ({:.3f}, {:.3f}, {:.3f})", what, t.plan.why_not_clear.empty() ? " (clear plan)" : "", t.reason,
                     t.plan.closing_yaw_rad * 180 / M_PI, 1000 * t.plan.unit_width_m, t.plan.grasp_B.x(),
                     t.plan.grasp_B.y(), t.plan.grasp_B.z());
}

int runPiles(const std::vector<std::string>& piles, int first_seed, int seeds, int picks, bool multi,
             const perception::SegmentationConfig& segmentation, const planning::GraspPlannerConfig& planner,
             bool list_misses) {
  ItemLibrary& library = ItemLibrary::shipped();
  std::map<std::string, Tally> by_type;
  Tally all;
  std::vector<std::string> misses;
  const auto start = std::chrono::steady_clock::now();
  for (const std::string& file : piles) {
    const ScenarioSpec pile = loadScenario(file);
    for (int s = first_seed; s < first_seed + seeds; ++s) {
      for (int k = 0; k < picks; ++k) {
        GraspTrial t;
        try {
          t = runPileGraspTrial(pile, static_cast<std::uint64_t>(s), k,
                                multi ? PileTarget::kMultiItemUnit : PileTarget::kSingleItemUnit, segmentation,
                                planner, library);
        } catch (const SimulationError& e) {
          t.reason = std::string("simulation error: ") + e.what();
          t.status = GraspTrialStatus::kSegmentationFailed;
        }
        const std::string what = fmt::format("{} seed {} pick {} {}", pile.name, s, k, t.spec.item_type);
        if (t.status == GraspTrialStatus::kItemNotSeen) break;  // no more single-item units
        if (t.status != GraspTrialStatus::kOk) {
          misses.push_back(fmt::format("- {}: {}", what, t.reason));
          all.add(t);
          continue;
        }
        by_type[t.spec.item_type].add(t);
        all.add(t);
        if (!t.counted()) misses.push_back(miss(t, what));
      }
      std::fprintf(stderr, "\r%s seed %d: %d trials, %d counted", pile.name.c_str(), s, all.n, all.counted);
    }
  }
  std::fprintf(stderr, "\n");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("| type | n | counted | empty | failed | more than the item | landed on a neighbour | clear plans: "
              "counted / n |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  auto line = [](const std::string& name, const Tally& t) {
    std::printf("| %s | %d | %d | %d (%.1f %%) | %d | %d | %d | %d / %d |\n", name.c_str(), t.n, t.counted, t.empty,
                t.n ? 100.0 * t.empty / t.n : 0.0, t.failed, t.more, t.over, t.clear_counted, t.clear);
  };
  for (const auto& [type, t] : by_type) line(type, t);
  line("all", all);
  std::printf("\n%d trials, %d without a single-item unit; %.1f s wall, %.0f ms per trial\n", all.n, all.unseen,
              seconds, all.n > 0 ? 1000 * seconds / all.n : 0.0);
  if (list_misses) {
    std::printf("\n");
    for (const std::string& m : misses) std::printf("%s\n", m.c_str());
  }
  return 0;
}

int run(int argc, char** argv) {
  CLI::App app{"Grasp trials of the core's grasp planner against simulator ground truth (Markdown table)"};
  int seeds = 20;
  std::vector<std::string> types, layouts;
  std::string noise = "on", planner_file;
  bool list_misses = false, verbose = false;
  int first_seed = 1;
  app.add_option("--seeds", seeds, "trials per item type and layout (seeds 1..N)")->check(CLI::Range(1, 1000));
  app.add_option("--first-seed", first_seed, "first trial seed (default 1)")->check(CLI::Range(1, 1000000));
  app.add_option("--types", types, "item types (default: every shipped type)")->delimiter(',');
  app.add_option("--layouts", layouts, "alone, across_narrow, along_long, both_narrow, touching_pair (default: all)")->delimiter(',');
  app.add_option("--noise", noise, "Kinect noise on or off")->check(CLI::IsMember({"on", "off"}));
  app.add_option("--planner", planner_file, "YAML file with a grasp planner config (GraspPlannerConfig's keys)")
      ->check(CLI::ExistingFile);
  std::string perception_file;
  app.add_option("--perception", perception_file, "perception config YAML (perception_config.h)")
      ->check(CLI::ExistingFile);
  std::vector<std::string> piles;
  int picks = 3;
  app.add_option("--piles", piles, "scenario files: grasp in these piles (seeds as --seeds/--first-seed)")
      ->delimiter(',');
  app.add_option("--picks", picks, "grasps per pile and seed, each on another single-item unit")
      ->check(CLI::Range(1, 50));
  bool multi = false;
  app.add_flag("--multi", multi, "with --piles: grasp units of several items (counted: never; see landings)");
  app.add_flag("--verbose", verbose, "log the planners' and the robot's debug messages");
  app.add_flag("--list-misses", list_misses, "list every trial that did not count the item, below the table");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help exits 0; a bad flag or value exits 2 after CLI11 has named it.
    return app.exit(e) == 0 ? 0 : 2;
  }
  spdlog::set_level(verbose ? spdlog::level::debug : spdlog::level::warn);  // pile rebuilds log at info

  ItemLibrary& library = ItemLibrary::shipped();
  if (types.empty()) types = library.names();
  std::vector<GraspTrialLayout> chosen;
  for (GraspTrialLayout l : kLayouts)
    if (layouts.empty() || std::find(layouts.begin(), layouts.end(), toString(l)) != layouts.end()) chosen.push_back(l);
  if (chosen.empty()) {
    std::fprintf(stderr, "error: --layouts: none of the given names is a layout (alone, across_narrow, along_long, both_narrow, touching_pair)\n");
    return 2;
  }
  planning::GraspPlannerConfig planner;
  if (!planner_file.empty()) {
    Problems problems;
    YamlFields fields(loadYamlFile(planner_file), planner_file, "", &problems);
    readConfig(fields, &planner);
    fields.finish();
    planner.validate(&problems, planner_file, "");
    problems.throwIfAny();
  }
  const ScenarioSpec base = loadScenario(dataPath("scenarios/single_item.yaml"));
  perception::SegmentationConfig segmentation;
  if (!perception_file.empty()) segmentation = perception::loadPerceptionConfig(perception_file).segmentation;
  if (!piles.empty()) return runPiles(piles, first_seed, seeds, picks, multi, segmentation, planner, list_misses);

  std::printf("| type | layout | n | counted | empty | more than the item | landed on a neighbour | not seen |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  std::vector<std::string> misses;
  int total = 0, total_counted = 0;
  const auto start = std::chrono::steady_clock::now();
  for (const std::string& type : types) {
    for (GraspTrialLayout layout : chosen) {
      int n = 0, counted = 0, empty = 0, more = 0, over = 0, unseen = 0;
      for (int s = first_seed; s < first_seed + seeds; ++s) {
        GraspTrialSpec spec = graspTrialSpecForSeed(type, layout, s);
        spec.noise = noise == "on";
        GraspTrial t;
        try {
          t = runGraspTrial(base, spec, segmentation, planner, library);
        } catch (const SimulationError& e) {
          t.spec = spec;
          t.reason = std::string("simulation error: ") + e.what();
        }
        if (t.status != GraspTrialStatus::kOk) {
          ++unseen;
          misses.push_back(fmt::format("- {} {} seed {}: {}", type, toString(layout), s, t.reason));
          continue;
        }
        ++n;
        counted += t.counted();
        empty += !t.report.holding;
        more += t.lifted_item_ids.size() > 1;
        over += t.landed_on_neighbour;
        if (!t.counted()) {
          misses.push_back(fmt::format("- {} {} seed {} gap {:.0f} mm: {}; plan yaw {:.0f} deg width {:.1f} mm at ({:.3f}, {:.3f}, {:.3f})",
                                       type, toString(layout), s, 1000 * spec.neighbour_gap_m, t.reason,
                                       t.plan.closing_yaw_rad * 180 / M_PI, 1000 * t.plan.unit_width_m,
                                       t.plan.grasp_B.x(), t.plan.grasp_B.y(), t.plan.grasp_B.z()));
        }
      }
      total += n;
      total_counted += counted;
      std::printf("| %s | %s | %d | %d | %d | %d | %d | %d |\n", type.c_str(), toString(layout).c_str(), n, counted, empty,
                  more, over, unseen);
      std::fflush(stdout);
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("\n%d of %d trials counted the item; %.1f s wall, %.0f ms per trial\n", total_counted, total, seconds,
              total > 0 ? 1000 * seconds / total : 0.0);
  if (list_misses) {
    std::printf("\n");
    for (const std::string& m : misses) std::printf("%s\n", m.c_str());
  }
  return 0;
}

}  // namespace
}  // namespace singulate::sim

int main(int argc, char** argv) {
  try {
    return singulate::sim::run(argc, argv);
  } catch (const singulate::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
}
