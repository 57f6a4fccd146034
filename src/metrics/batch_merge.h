#pragma once
// Merging the result folders of one batch (its shards, perhaps run on several machines)
// into one list of results lines, with the episodes that have none yet.

#include <cstddef>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "metrics/batch_results.h"

namespace singulate::metrics {

/// The most episode indices a batch may have (`singulate batch --episodes`), and the most
/// (scenario, strategy) pairs a report reads: bounds on the work of merging a batch.
inline constexpr int kMaxBatchEpisodes = 100000;
/// The most missing episodes a merged batch lists (all are counted).
inline constexpr std::size_t kMaxListedMissing = 100000;

/// An episode of a batch that has no result line.
struct MissingEpisode {
  EpisodeKey key;
  int shard = 0;              ///< the shard it belongs to (episode index mod shard count)
  std::filesystem::path dir;  ///< that shard's folder; empty when it was not given
};

/// The result folders of one batch, merged.
struct MergedBatch {
  std::vector<std::filesystem::path> dirs;  ///< in the order given
  nlohmann::ordered_json manifest;          ///< the first folder's manifest
  std::vector<std::string> scenarios;       ///< batch.scenarios[].name, in manifest order
  std::vector<std::string> strategies;      ///< batch.strategies, in manifest order
  int episodes = 0;                         ///< batch.episodes (per scenario and strategy)
  int shard_count = 1;                      ///< shard.count, equal in every folder
  std::vector<int> shards;                  ///< shard.index of each folder, in dirs' order
  std::vector<EpisodeResultLine> lines;     ///< every valid line of every folder, sorted by key
  /// Where each line came from (the folder), parallel to `lines`.
  std::vector<std::filesystem::path> line_dirs;
  /// How many episodes of the batch have no result line: not run yet, interrupted, or in
  /// a shard whose folder was not given.
  std::size_t missing_count = 0;
  /// Those episodes, sorted by key; at most kMaxListedMissing of them, the first in the
  /// manifest's order (scenario, strategy, episode index).
  std::vector<MissingEpisode> missing;
  /// Things the reader should know that do not stop the report: a truncated last
  /// line (dropped, not counted), shards not given, and which episodes of which shard
  /// have no result yet (so that a shard that failed for good is named, not averaged away).
  std::vector<std::string> warnings;
};

/// Reads DIR/manifest.json and DIR/results.jsonl of every folder and merges them.
/// Throws InputError (naming the file, and the field or line) when: a manifest is
/// missing or malformed; two manifests differ anywhere but "shard" (the message
/// names the differing field); shard.count differs, or one shard index appears in
/// two folders; a line is malformed before the last; a line's scenario or strategy
/// is not in the batch, its episode index is out of range or not in the folder's
/// shard; the same (scenario, strategy, episode) appears twice (across or within folders).
MergedBatch loadBatch(const std::vector<std::filesystem::path>& dirs);

/// "(scenario, strategy, episode N)", for messages.
std::string describeEpisode(const EpisodeKey& key);

/// Missing episodes (sorted by key) by (scenario, strategy): "paper_b/fixed episodes 1,
/// 3; paper_b/adaptive episode 3". Long lists end in "and N more". "" when there are none.
std::string missingEpisodesText(const std::vector<MissingEpisode>& missing);

}  // namespace singulate::metrics
