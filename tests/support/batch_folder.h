#pragma once
// Test support: hand-made batch result folders (format in src/metrics/batch_results.h):
// a manifest.json, results.jsonl lines and episode.jsonl lines written as raw text,
// so that report tests do not depend on the writer's code.

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace singulate::testing {

/// The Table II counts of one episode (what summary.table2 holds).
struct EpisodeCounts {
  int actual = 0;
  int counted = 0;
  int grasp_attempts = 0;
  int pushes = 0;
  int single = 0;
  int lucky = 0;
  int cluttered = 0;
  int multiple = 0;
  int empty_single = 0;
  int empty_multiple = 0;
  int lost = 0;
  double robot_time_s = 0.0;
};

/// An episode summary with a table2 object (ratios as table2.cc computes them), status and config.
inline nlohmann::ordered_json summaryJson(const EpisodeCounts& c, int pushes_before_grasp = 2,
                                          const std::string& status = "complete") {
  const auto ratio = [](double x, double y) { return y == 0.0 ? 0.0 : x / y; };
  nlohmann::ordered_json t;
  t["actual"] = c.actual;
  t["counted"] = c.counted;
  t["count_accuracy"] = ratio(c.counted, c.actual);
  t["grasp_attempts"] = c.grasp_attempts;
  t["pushes"] = c.pushes;
  t["single"] = c.single;
  t["lucky"] = c.lucky;
  t["cluttered"] = c.cluttered;
  t["multiple"] = c.multiple;
  t["empty_single"] = c.empty_single;
  t["empty_multiple"] = c.empty_multiple;
  t["lost"] = c.lost;
  t["single_per_attempt"] = ratio(c.single, c.grasp_attempts);
  t["single_plus_lucky_per_attempt"] = ratio(c.single + c.lucky, c.grasp_attempts);
  t["grasps_per_counted"] = ratio(c.grasp_attempts, c.counted);
  t["pushes_per_counted"] = ratio(c.pushes, c.counted);
  t["minutes_per_counted"] = ratio(c.robot_time_s / 60.0, c.counted);
  t["robot_time_s"] = c.robot_time_s;
  nlohmann::ordered_json s;
  s["status"] = status;
  s["table2"] = t;
  s["config"] = {{"pushes_before_grasp", pushes_before_grasp}};
  return s;
}

/// One done results.jsonl line, with its '\n'.
inline std::string doneLine(const std::string& scenario, const std::string& strategy, int episode,
                            const EpisodeCounts& c, int pushes_before_grasp = 2) {
  return fmt::format(
      R"({{"scenario": "{}", "strategy": "{}", "episode": {}, "seed": {}, "status": "done", "wall_s": 1.5, "summary": {}}})"
      "\n",
      scenario, strategy, episode, 1000 + episode, summaryJson(c, pushes_before_grasp).dump());
}

/// One failed results.jsonl line, with its '\n'.
inline std::string failedLine(const std::string& scenario, const std::string& strategy, int episode,
                              const std::string& reason) {
  return fmt::format(
      R"({{"scenario": "{}", "strategy": "{}", "episode": {}, "seed": {}, "status": "failed", "failure": "{}", "wall_s": 900.0}})"
      "\n",
      scenario, strategy, episode, 1000 + episode, reason);
}

/// A manifest of a batch of `episodes` episodes over the given scenarios and strategies.
inline std::string manifestText(int episodes, int shard_index, int shard_count,
                                const std::vector<std::string>& scenarios = {"paper_b"},
                                const std::vector<std::string>& strategies = {"grasp-only", "fixed", "adaptive"}) {
  nlohmann::ordered_json m;
  m["format"] = "singulate-batch-1";
  nlohmann::ordered_json sc = nlohmann::ordered_json::array();
  for (const std::string& s : scenarios)
    sc.push_back({{"name", s}, {"file", "scenarios/" + s + ".yaml"}, {"sha256", "abc"}});
  m["batch"] = {{"scenarios", sc},
                {"strategies", strategies},
                {"episodes", episodes},
                {"config_file", ""},
                {"overrides", nlohmann::ordered_json::array()},
                {"time_limit_s", 900}};
  m["shard"] = {{"index", shard_index}, {"count", shard_count}};
  m["build"] = {{"software_version", "0.1.0"}, {"git_commit", ""}, {"dependencies", {{"bullet", "3.24"}}}};
  return m.dump(2) + "\n";
}

/// One episode.jsonl line with the fields the report reads (step, kind, truth), with
/// its '\n'. `outcome` empty: no executed grasp (a push). `types` empty: a line as
/// written before the truth record carried target_item_types.
inline std::string episodeLogLine(int step, const std::vector<int>& target_ids, const std::vector<std::string>& types,
                                  const std::string& outcome) {
  nlohmann::ordered_json truth;
  truth["target_item_ids"] = target_ids;
  if (!types.empty()) truth["target_item_types"] = types;
  truth["target_item_count"] = target_ids.size();
  if (!outcome.empty()) truth["outcome"] = outcome;
  nlohmann::ordered_json line;
  line["step"] = step;
  line["kind"] = outcome.empty() ? "push" : "grasp";
  line["truth"] = truth;
  return line.dump() + "\n";
}

/// Where `singulate batch` puts an episode's log in batch folder `dir`.
inline std::filesystem::path episodeLogPath(const std::filesystem::path& dir, const std::string& scenario,
                                            const std::string& strategy, int episode) {
  return dir / "episodes" / scenario / strategy / fmt::format("{:04d}", episode) / "episode.jsonl";
}

inline void writeFile(const std::filesystem::path& p, const std::string& text) {
  std::filesystem::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

/// A fresh empty folder under the temp dir, unique per process and name.
inline std::filesystem::path freshDir(const std::string& name) {
  const std::filesystem::path d =
      std::filesystem::temp_directory_path() / fmt::format("singulate_{}_{}", ::getpid(), name);
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

}  // namespace singulate::testing
