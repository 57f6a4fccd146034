#include "metrics/episode_pushes.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <fstream>

#include "common/error.h"

namespace singulate::metrics {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

// Typed fields of one log line; each throws InputError naming the file, line and field.
class LineFields {
 public:
  LineFields(const std::string& file, const std::string& where) : file_(file), where_(where) {}

  const json& object(const json& parent, const std::string& path, const std::string& key) const {
    const json& v = at(parent, path, key);
    if (!v.is_object()) fail(path, key, "must be an object", v);
    return v;
  }
  double number(const json& parent, const std::string& path, const std::string& key) const {
    const json& v = at(parent, path, key);
    if (!v.is_number()) fail(path, key, "must be a number", v);
    return v.get<double>();
  }
  int integer(const json& parent, const std::string& path, const std::string& key) const {
    const json& v = at(parent, path, key);
    if (!v.is_number_integer()) fail(path, key, "must be an integer", v);
    return v.get<int>();
  }
  bool boolean(const json& parent, const std::string& path, const std::string& key) const {
    const json& v = at(parent, path, key);
    if (!v.is_boolean()) fail(path, key, "must be true or false", v);
    return v.get<bool>();
  }
  std::string text(const json& parent, const std::string& path, const std::string& key) const {
    const json& v = at(parent, path, key);
    if (!v.is_string()) fail(path, key, "must be a string", v);
    return v.get<std::string>();
  }
  std::vector<std::string> texts(const json& parent, const std::string& path, const std::string& key) const {
    const json& v = at(parent, path, key);
    if (!v.is_array()) fail(path, key, "must be an array of strings", v);
    std::vector<std::string> out;
    for (const json& e : v) {
      if (!e.is_string()) fail(path, key, "must be an array of strings", v);
      out.push_back(e.get<std::string>());
    }
    return out;
  }

 private:
  const json& at(const json& parent, const std::string& path, const std::string& key) const {
    if (!parent.contains(key)) throw InputError(file_, field(path, key), "missing");
    return parent[key];
  }
  std::string field(const std::string& path, const std::string& key) const {
    return where_ + ": " + joinFieldPath(path, key);
  }
  [[noreturn]] void fail(const std::string& path, const std::string& key, const std::string& what, const json& v) const {
    throw InputError(file_, field(path, key), fmt::format("{}, got {}", what, v.dump()));
  }

  std::string file_;
  std::string where_;
};

}  // namespace

std::vector<perception::TrainingPush> readEpisodePushes(const fs::path& file_path, int sequence) {
  const std::string file = file_path.string();
  std::ifstream in(file_path, std::ios::binary);
  if (!in) throw InputError(file, "", "cannot be read");
  std::vector<perception::TrainingPush> rows;
  int segment = -1;
  bool run_open = false;  // the loop still accumulates evidence on the last row's target
  int push_index = 0;
  std::string text;
  for (int number = 1; std::getline(in, text); ++number) {
    if (text.find_first_not_of(" \t\r") == std::string::npos) continue;
    const LineFields f(file, fmt::format("line {}", number));
    json line;
    try {
      line = json::parse(text);
    } catch (const json::parse_error& e) {
      throw InputError(file, fmt::format("line {}", number), fmt::format("not JSON: {}", e.what()));
    }
    if (!line.is_object()) throw InputError(file, fmt::format("line {}", number), "not a JSON object");
    // The loop's evidence on the target after this action: a run goes on while it is kept.
    const bool followed =
        line.contains("target_after") && f.integer(f.object(line, "", "target_after"), "target_after", "evaluated_pushes") > 0;
    const bool is_push = f.text(line, "", "kind") == "push";
    if (is_push) ++push_index;
    const bool inward = line.contains("inward_push") && f.boolean(line, "", "inward_push");
    if (!is_push || inward || !line.contains("push_evaluation") || line["push_evaluation"].is_null()) {
      run_open = run_open && followed;
      continue;
    }
    const json& truth = f.object(line, "", "truth");
    const json& pe = f.object(line, "", "push_evaluation");
    const int items = f.integer(truth, "truth", "target_item_count");
    if (items < 1) {
      run_open = false;
      continue;
    }
    perception::TrainingPush row;
    row.sequence = sequence;
    row.label = items == 1 ? perception::PileLabel::kSingle : perception::PileLabel::kMultiple;
    row.items = items;
    row.item_types = fmt::format("{}", fmt::join(f.texts(truth, "truth", "target_item_types"), "+"));
    row.push = push_index;
    row.outcome = f.text(pe, "push_evaluation", "outcome");
    row.perceived = row.outcome;
    row.true_units = 0;
    if (f.integer(pe, "push_evaluation", "best_candidate") >= 0) {
      row.translation_m = f.number(pe, "push_evaluation", "translation_m");
      row.rotation_deg = f.number(pe, "push_evaluation", "rotation_deg");
      row.score = f.number(pe, "push_evaluation", "best_score");
      row.tight_score = f.number(pe, "push_evaluation", "tight_score");
      row.split_gain = f.number(pe, "push_evaluation", "split_gain");
      row.motion_class = f.text(pe, "push_evaluation", "motion_class");
    }
    if (pe.contains("target_levels")) {
      row.levels_step_m = f.number(f.object(pe, "push_evaluation", "target_levels"), "push_evaluation.target_levels", "step_m");
    }
    const bool same_run = run_open && !rows.empty() && rows.back().label == row.label;
    if (!same_run) ++segment;
    row.segment = segment;
    rows.push_back(std::move(row));
    run_open = followed;
  }
  return rows;
}

BatchPushes batchPushes(const MergedBatch& batch) {
  BatchPushes out;
  int sequence = 0;
  for (std::size_t i = 0; i < batch.lines.size(); ++i) {
    const EpisodeResultLine& line = batch.lines[i];
    if (line.failed) continue;
    const fs::path log = episodeDir(batch.line_dirs[i], line.key) / "episode.jsonl";
    if (!fs::exists(log)) {
      ++out.episodes_without_log;
      continue;
    }
    std::vector<perception::TrainingPush> rows = readEpisodePushes(log, sequence++);
    out.pushes.insert(out.pushes.end(), std::make_move_iterator(rows.begin()), std::make_move_iterator(rows.end()));
    ++out.episodes_read;
  }
  return out;
}

}  // namespace singulate::metrics
