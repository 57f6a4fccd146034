#pragma once
// Grasps on single-item units per item type, from the episode logs of a batch.
//
// Every executed grasp whose target unit held exactly one item (ground truth:
// truth.target_item_ids of the episode.jsonl line) is attributed to that item's
// type (truth.target_item_types) with its Table I outcome, which for a single-item
// target is single, cluttered or empty_single. Per (scenario, strategy, type) the
// empty_single rate has a Wilson 95 % interval (metrics/statistics.h); like the
// report's other pooled rates it treats grasps as independent.
//
// Only done episodes are read, as everywhere in the report. Logs written before the
// truth record carried item types still load: their single-item grasps are listed
// under kUnknownItemType and a note says so. Grasps on units of no item (Table I
// counts them in its single column) have no type and are only counted in a note.
// This is evaluation code: the types are ground truth, which no decision ever sees.

#include <filesystem>
#include <string>
#include <vector>

#include "metrics/report.h"
#include "metrics/statistics.h"

namespace singulate::metrics {

/// Type of the single-item grasps of logs without truth.target_item_types.
inline constexpr const char* kUnknownItemType = "unknown";

/// Single-item grasps of one item type, counted by Table I outcome.
struct TypeGraspCounts {
  int grasps = 0;        ///< executed grasps on single-item units (= single + cluttered + empty_single)
  int single = 0;        ///< (i)   the item alone was lifted
  int cluttered = 0;     ///< (iii) a neighbour came along
  int empty_single = 0;  ///< (v)   nothing was lifted
};

/// What one episode log says about its single-item grasps.
struct EpisodeGraspTypes {
  /// (type, counts) in order of the type's first grasp.
  std::vector<std::pair<std::string, TypeGraspCounts>> by_type;
  /// False when a single-item grasp's truth has no target_item_types (a log written
  /// before the field existed); such grasps are under kUnknownItemType.
  bool types_known = true;
  int no_item_grasps = 0;  ///< executed grasps on units that held no item
};

/// Reads one episode.jsonl (one JSON object per line, each with a "truth" object).
/// Throws InputError naming `file`, the line and the field when the file cannot be
/// read, a line is not JSON or has no truth object, truth.outcome is not a Table I
/// key, truth.target_item_ids is not an array of integers, truth.target_item_types
/// (when present) is not an array of strings as long as target_item_ids, or a
/// single-item grasp has an outcome of the multiple column (lucky, multiple, empty_multiple).
EpisodeGraspTypes readEpisodeGraspTypes(const std::filesystem::path& file);

/// One row of grasps_by_type.csv.
struct TypeGraspRow {
  std::string scenario;
  std::string strategy;
  std::string type;  ///< item type, or kUnknownItemType
  TypeGraspCounts counts;
  RateEstimate empty_single_rate;  ///< empty_single / grasps, Wilson interval
};

/// The per-type table of a batch.
struct GraspsByType {
  /// Scenarios and strategies in the batch's order, types alphabetical with
  /// kUnknownItemType last; only types with at least one single-item grasp.
  std::vector<TypeGraspRow> rows;
  int episodes_read = 0;           ///< done episodes whose log was read
  int episodes_without_log = 0;    ///< done episodes with no episode.jsonl (left out)
  int episodes_without_types = 0;  ///< logs whose single-item grasps carry no types
  int no_item_grasps = 0;          ///< grasps on units of no item (no type)
  /// Sentences for the reader about what the table leaves out or cannot tell.
  std::vector<std::string> notes;
};

/// Reads <folder>/episodes/<scenario>/<strategy>/<NNNN>/episode.jsonl of every done
/// line of the batch and sums its single-item grasps per (scenario, strategy, type).
/// A missing log is a note, not an error. Throws InputError as readEpisodeGraspTypes.
GraspsByType graspsByType(const MergedBatch& batch);

}  // namespace singulate::metrics
