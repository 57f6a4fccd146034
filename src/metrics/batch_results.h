#pragma once
// Results of a Monte Carlo batch: the manifest and results.jsonl of a
// batch folder, format "singulate-batch-1" (for users: README.md, "Batches and sweeps").
//
// A batch folder OUT holds OUT/manifest.json (the batch definition, shard and
// build, written once), OUT/results.jsonl (one JSON line per finished episode,
// done or failed) and OUT/episodes/<scenario>/<strategy>/<NNNN>/ (each episode's
// own output). `singulate batch` writes them; `singulate report` and `singulate
// sweep` read them through this header. Core library: nlohmann-json only.
//
// Crash safety: a line is appended with one write(2) of the whole line including
// its '\n', followed by fsync, so a kill -9 can leave at most a partial LAST line.
// Readers ignore such a line (and say so); a bad line anywhere else is an error.

#include <compare>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace singulate::metrics {

/// The manifest's "format" value this code writes and accepts.
inline constexpr const char* kBatchFormat = "singulate-batch-1";

/// Identifies one episode of a batch; unique within results.jsonl.
struct EpisodeKey {
  std::string scenario;  ///< scenario name (ScenarioSpec name), e.g. "paper_b"
  std::string strategy;  ///< "grasp-only", "fixed" or "adaptive"
  int episode = 0;       ///< episode index, 0-based
  auto operator<=>(const EpisodeKey&) const = default;
};

/// One line of results.jsonl.
struct EpisodeResultLine {
  EpisodeKey key;
  std::uint64_t seed = 0;          ///< episode seed, from (scenario seed, episode index) only
  bool failed = false;             ///< status "failed" (true) or "done" (false)
  std::string failure;             ///< reason when failed (exception text, "time limit 900 s exceeded",
                                   ///< "exit signal 11"); empty when done
  double wall_s = 0.0;             ///< wall-clock time of the episode, seconds (not deterministic)
  nlohmann::ordered_json summary;  ///< the episode's summary.json object; null when failed
};

/// Where a batch folder keeps one episode's own output: DIR/episodes/<scenario>/<strategy>/<NNNN>.
std::filesystem::path episodeDir(const std::filesystem::path& batch_dir, const EpisodeKey& key);

/// The line as JSON, keys in the fixed order scenario, strategy, episode, seed,
/// status, [failure], wall_s, [summary]. "failure" only when failed, "summary" only
/// when done (and not null).
nlohmann::ordered_json toJson(const EpisodeResultLine& line);

/// Parses one line's JSON. `file` and `line_no` (1-based) name the place in
/// InputError when a field is missing or has the wrong type, or status is unknown.
EpisodeResultLine resultFromJson(const nlohmann::json& j, const std::string& file, int line_no);
/// The same for an ordered_json, keeping the summary's key order (readResultsFile uses this).
EpisodeResultLine resultFromJson(const nlohmann::ordered_json& j, const std::string& file, int line_no);

/// Every valid line of a results.jsonl.
struct ResultsFile {
  std::vector<EpisodeResultLine> lines;  ///< in file order
  bool truncated_last_line = false;      ///< the last line lacked '\n' or did not parse; it was dropped
  std::uintmax_t valid_bytes = 0;        ///< length of the file up to the end of the last valid line
                                         ///< (a writer truncates to it before appending again)
};

/// Reads results.jsonl. A missing file reads as empty. An invalid last line (no
/// trailing '\n', or not parsing) is dropped and flagged in truncated_last_line;
/// an invalid line before it throws InputError(file, "line N", reason). Empty
/// lines in the middle are invalid too. Duplicate keys are kept as they are (the
/// caller decides; `batch` never writes them).
ResultsFile readResultsFile(const std::filesystem::path& results_jsonl);

/// Appends toJson(line).dump() + '\n' with a single write(2) (O_APPEND) and
/// fsync. Throws std::runtime_error naming the file when any step fails.
void appendResultLine(const std::filesystem::path& results_jsonl, const EpisodeResultLine& line);

/// Reads dir/manifest.json. Throws InputError naming the file (and the field)
/// when it is missing, does not parse, is not an object, lacks "format", "batch",
/// "shard" or "build", or has another format than kBatchFormat.
nlohmann::ordered_json readManifest(const std::filesystem::path& dir);

/// Writes dir/manifest.json atomically (temp file in dir, fsync, rename). Throws
/// std::runtime_error naming the file on failure.
void writeManifest(const std::filesystem::path& dir, const nlohmann::ordered_json& manifest);

/// Compares two manifests: "" when they describe the same batch and build,
/// otherwise a message naming every differing field as a dotted path with both
/// values (a's first), joined by "; " in key order, e.g. "batch.episodes: 10 vs 20".
/// With ignore_shard the "shard" member is not compared (shards of one batch
/// differ only there). Works on any two JSON values (used for sweep.json too).
std::string manifestMismatch(const nlohmann::json& a, const nlohmann::json& b, bool ignore_shard);

}  // namespace singulate::metrics
