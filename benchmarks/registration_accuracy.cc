// Registration accuracy of the push evaluation against ground truth, as a Markdown table:
// per shipped item type, alone and beside a still box, on ideal and on noisy Kinect frames,
// the translation error (mm, at the item's seen centroid) and rotation error (deg) of
// evaluatePush's best motion over seeded random planar motions (1-5 cm, within 20 deg), with
// the core's default config and the shipped model. Trials whose item the segmentation does
// not find are counted as unseen and left out of n; a trial without a motion counts as an
// infinite error ("inf"). --list-misses lists every trial outside 3 mm/3 deg (ideal frames)
// or 5 mm/5 deg (noisy) below the table. Not a Google Benchmark: a plain run that prints it.
//
//   registration_accuracy [--seeds N] [--seed S] [--types a,b,...] [--noise off|on|both] [--list-misses]
#include "sim/training/registration_accuracy.h"

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "decision/episode_config.h"

namespace singulate::sim {
namespace {

std::string number(double x, int decimals) {
  return std::isinf(x) ? "inf" : fmt::format("{:.{}f}", x, decimals);
}

// One line about a trial outside the tolerance: what was applied, what was estimated, or why nothing was.
std::string miss(const RegistrationOutcome& o) {
  const std::string what =
      fmt::format("{} {} noise {} seed {}", o.spec.item_type, o.spec.with_neighbour ? "neighbour" : "alone",
                  o.spec.noise ? "on" : "off", o.spec.seed);
  if (!o.has_motion) {
    return fmt::format("- {}: {}: {} (the item shows in {} before units)", what, perception::toString(o.outcome),
                       o.reason, o.item_units_before);
  }
  return fmt::format(
      "- {}: off by {:.2f} mm {:.2f} deg; applied {:.1f} mm {:.1f} deg, estimated {:.1f} mm {:.1f} deg ({})", what,
      o.error.translation_m * 1000, o.error.rotation_deg, o.applied_translation_m * 1000, o.applied_yaw_deg,
      o.estimated_translation_m * 1000, o.estimated_rotation_deg, o.registration_used);
}

// One table row: a label and the statistics of its outcomes.
std::string row(const std::string& type, const std::string& setting, const std::string& noise,
                const std::vector<RegistrationOutcome>& outcomes) {
  const RegistrationAccuracy a = summarizeRegistration(outcomes);
  return fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {:.2f} | {:.2f} |", type, setting, noise,
                     a.n, a.unusable, number(a.median_translation_mm, 2), number(a.p90_translation_mm, 2),
                     number(a.p95_translation_mm, 2), number(a.median_rotation_deg, 2), number(a.p90_rotation_deg, 2),
                     number(a.p95_rotation_deg, 2), a.within_3mm_3deg, a.within_5mm_5deg);
}

int run(int argc, char** argv) {
  CLI::App app{"Registration accuracy of the push evaluation against simulator ground truth (Markdown table)"};
  int seeds = 10;
  std::uint64_t seed = 7;
  std::vector<std::string> types;
  std::string noise = "both";
  bool list_misses = false;
  app.add_option("--seeds", seeds, "trials per item type and setting")->check(CLI::PositiveNumber);
  app.add_option("--seed", seed, "run seed (the test uses 7)");
  app.add_option("--types", types, "item types (default: every shipped type)")->delimiter(',');
  app.add_option("--noise", noise, "frames: off (ideal), on (Kinect noise) or both")
      ->check(CLI::IsMember({"off", "on", "both"}));
  std::string config_file;
  app.add_option("--config", config_file, "perception config YAML (perception_config.h; default: the core's defaults)");
  app.add_flag("--list-misses", list_misses,
               "list every trial outside 3 mm/3 deg (ideal) or 5 mm/5 deg (noisy) below the table");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help exits 0; a bad flag or value exits 2 after CLI11 has named it.
    return app.exit(e) == 0 ? 0 : 2;
  }

  ItemLibrary& library = ItemLibrary::shipped();
  if (types.empty()) types = library.names();
  decision::InteractionConfig config;
  if (!config_file.empty()) config.perception = perception::loadPerceptionConfig(config_file);
  const perception::LikelihoodModel model =
      perception::LikelihoodModel::load(decision::likelihoodModelPath(config).string());
  std::vector<bool> noise_settings;
  if (noise != "on") noise_settings.push_back(false);
  if (noise != "off") noise_settings.push_back(true);

  // A row per type, setting and noise; pooled rows per noise setting last.
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::string> rows, misses;
  std::vector<std::vector<RegistrationOutcome>> pooled(noise_settings.size());
  for (const std::string& type : types) {
    for (std::size_t k = 0; k < noise_settings.size(); ++k) {
      for (bool with_neighbour : {false, true}) {
        const std::vector<RegistrationOutcome> outcomes = runRegistrationTrials(
            defaultScenario(), type, with_neighbour, noise_settings[k], seeds, seed, config.perception, model, library);
        rows.push_back(row(type, with_neighbour ? "neighbour" : "alone", noise_settings[k] ? "on" : "off", outcomes));
        for (const RegistrationOutcome& o : outcomes) {
          const double max_t = noise_settings[k] ? 0.005 : 0.003, max_r = noise_settings[k] ? 5.0 : 3.0;
          if (o.trial_status == RegistrationTrialStatus::kOk && !o.within(max_t, max_r)) misses.push_back(miss(o));
        }
        pooled[k].insert(pooled[k].end(), outcomes.begin(), outcomes.end());
      }
    }
  }
  for (std::size_t k = 0; k < noise_settings.size(); ++k) {
    rows.push_back(row("**all**", "both", noise_settings[k] ? "on" : "off", pooled[k]));
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  std::printf(
      "| item type | setting | noise | n | unseen | t median mm | t p90 mm | t p95 mm | r median deg | r p90 deg | "
      "r p95 deg | within 3 mm/3 deg | within 5 mm/5 deg |\n");
  std::printf("|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const std::string& r : rows) std::printf("%s\n", r.c_str());
  if (list_misses) {
    std::printf("\nTrials outside the tolerance:\n\n");
    for (const std::string& m : misses) std::printf("%s\n", m.c_str());
  }
  std::size_t trials = 0;
  for (const auto& p : pooled) trials += p.size();
  std::printf("\n%zu trials (%d per type and setting, run seed %llu) in %.1f s wall.\n", trials, seeds,
              static_cast<unsigned long long>(seed), wall_s);
  return 0;
}

}  // namespace
}  // namespace singulate::sim

int main(int argc, char** argv) {
  try {
    return singulate::sim::run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "registration_accuracy: %s\n", e.what());
    return 1;
  }
}
