#include "metrics/batch_results.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "common/error.h"
#include "common/file_io.h"

namespace singulate::metrics {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;

std::string lineField(int line_no) { return fmt::format("line {}", line_no); }

/// The member `key` of a result line, or InputError naming the line and key.
template <class Json>
const Json& member(const Json& j, const char* key, const std::string& file, int line_no) {
  const auto it = j.find(key);
  if (it == j.end()) throw InputError(file, lineField(line_no), fmt::format("missing \"{}\"", key));
  return *it;
}

/// Writes all of `bytes` to fd with one write(2) call; a short write is an error
/// (a regular file opened O_APPEND takes the whole line or fails).
void writeOnce(int fd, const std::string& bytes, const std::string& file) {
  const ssize_t n = ::write(fd, bytes.data(), bytes.size());
  if (n != static_cast<ssize_t>(bytes.size())) {
    const std::string reason = n < 0 ? std::strerror(errno) : fmt::format("short write ({} of {} bytes)", n, bytes.size());
    ::close(fd);
    throw std::runtime_error(fmt::format("{}: cannot append: {}", file, reason));
  }
}

/// Recursive comparison; `path` is the dotted path so far. Appends one
/// "path: a vs b" per differing leaf (or member missing on one side).
void differences(const json& a, const json& b, const std::string& path, std::vector<std::string>* out) {
  if (a.is_object() && b.is_object()) {
    for (const auto& [key, value] : a.items()) {
      const std::string sub = joinFieldPath(path, key);
      if (!b.contains(key)) {
        out->push_back(fmt::format("{}: {} vs (missing)", sub, value.dump()));
      } else {
        differences(value, b.at(key), sub, out);
      }
    }
    for (const auto& [key, value] : b.items()) {
      if (!a.contains(key)) out->push_back(fmt::format("{}: (missing) vs {}", joinFieldPath(path, key), value.dump()));
    }
    return;
  }
  if (a != b) out->push_back(fmt::format("{}: {} vs {}", path.empty() ? "<root>" : path, a.dump(), b.dump()));
}

}  // namespace

std::filesystem::path episodeDir(const std::filesystem::path& batch_dir, const EpisodeKey& key) {
  return batch_dir / "episodes" / key.scenario / key.strategy / fmt::format("{:04d}", key.episode);
}

ordered_json toJson(const EpisodeResultLine& line) {
  ordered_json j;
  j["scenario"] = line.key.scenario;
  j["strategy"] = line.key.strategy;
  j["episode"] = line.key.episode;
  j["seed"] = line.seed;
  j["status"] = line.failed ? "failed" : "done";
  if (line.failed) j["failure"] = line.failure;
  j["wall_s"] = line.wall_s;
  if (!line.failed && !line.summary.is_null()) j["summary"] = line.summary;
  return j;
}

EpisodeResultLine resultFromJson(const json& j, const std::string& file, int line_no) {
  return resultFromJson(ordered_json(j), file, line_no);
}

EpisodeResultLine resultFromJson(const ordered_json& j, const std::string& file, int line_no) {
  if (!j.is_object()) throw InputError(file, lineField(line_no), "not a JSON object");
  EpisodeResultLine r;
  try {
    r.key.scenario = member(j, "scenario", file, line_no).get<std::string>();
    r.key.strategy = member(j, "strategy", file, line_no).get<std::string>();
    r.key.episode = member(j, "episode", file, line_no).get<int>();
    r.seed = member(j, "seed", file, line_no).get<std::uint64_t>();
    const std::string status = member(j, "status", file, line_no).get<std::string>();
    if (status != "done" && status != "failed") {
      throw InputError(file, lineField(line_no), fmt::format("status \"{}\" is neither \"done\" nor \"failed\"", status));
    }
    r.failed = status == "failed";
    if (r.failed) r.failure = member(j, "failure", file, line_no).get<std::string>();
    r.wall_s = member(j, "wall_s", file, line_no).get<double>();
    if (const auto it = j.find("summary"); it != j.end()) {
      if (!it->is_object()) throw InputError(file, lineField(line_no), "\"summary\" is not an object");
      r.summary = *it;
    }
  } catch (const json::exception& e) {
    throw InputError(file, lineField(line_no), std::string("wrong type: ") + e.what());
  }
  if (r.key.episode < 0) throw InputError(file, lineField(line_no), fmt::format("negative episode {}", r.key.episode));
  return r;
}

ResultsFile readResultsFile(const std::filesystem::path& results_jsonl) {
  ResultsFile out;
  std::error_code ec;
  if (!std::filesystem::exists(results_jsonl, ec)) return out;
  const std::string file = results_jsonl.string();
  const std::string text = readInputFile(results_jsonl, "batch results file");

  // Split into lines; the piece after the last '\n' (if any) is an unterminated line.
  std::size_t start = 0;
  int line_no = 0;
  while (start < text.size()) {
    ++line_no;
    const std::size_t end = text.find('\n', start);
    const bool terminated = end != std::string::npos;
    const std::string line = text.substr(start, terminated ? end - start : std::string::npos);
    start = terminated ? end + 1 : text.size();
    const bool last = start >= text.size();

    // Parse; a failure on the last line is the trace of an interrupted append.
    std::string problem;
    ordered_json j;
    if (!terminated) {
      problem = "no trailing newline (interrupted write)";
    } else if (line.empty()) {
      problem = "empty line";
    } else {
      j = ordered_json::parse(line, nullptr, /*allow_exceptions=*/false);
      if (j.is_discarded()) problem = "not valid JSON";
    }
    if (!problem.empty()) {
      if (last) {
        out.truncated_last_line = true;
        break;
      }
      throw InputError(file, lineField(line_no), problem);
    }
    // A complete JSON line with wrong fields is not a torn write: an error even at the end.
    out.lines.push_back(resultFromJson(j, file, line_no));
    out.valid_bytes = start;
  }
  return out;
}

void appendResultLine(const std::filesystem::path& results_jsonl, const EpisodeResultLine& line) {
  const std::string file = results_jsonl.string();
  const std::string bytes = toJson(line).dump() + "\n";
  const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error(fmt::format("{}: cannot open for appending: {}", file, std::strerror(errno)));
  writeOnce(fd, bytes, file);
  if (::fsync(fd) != 0) {
    const std::string reason = std::strerror(errno);
    ::close(fd);
    throw std::runtime_error(fmt::format("{}: fsync failed: {}", file, reason));
  }
  ::close(fd);
}

ordered_json readManifest(const std::filesystem::path& dir) {
  const std::filesystem::path path = dir / "manifest.json";
  const std::string file = path.string();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    throw InputError(file, "", "missing or unreadable: not a batch folder (no manifest.json)");
  }
  ordered_json m = ordered_json::parse(readInputFile(path, "batch manifest"), nullptr, /*allow_exceptions=*/false);
  if (m.is_discarded()) throw InputError(file, "", "not valid JSON");
  if (!m.is_object()) throw InputError(file, "", "not a JSON object");
  for (const char* key : {"format", "batch", "shard", "build"}) {
    if (!m.contains(key)) throw InputError(file, key, "missing");
  }
  if (!m["format"].is_string() || m["format"].get<std::string>() != kBatchFormat) {
    throw InputError(file, "format", fmt::format("{} is not \"{}\"", m["format"].dump(), kBatchFormat));
  }
  for (const char* key : {"batch", "shard", "build"}) {
    if (!m[key].is_object()) throw InputError(file, key, "not an object");
  }
  return m;
}

void writeManifest(const std::filesystem::path& dir, const ordered_json& manifest) {
  const std::filesystem::path path = dir / "manifest.json";
  const std::filesystem::path temp = dir / ".manifest.json.tmp";
  const std::string bytes = manifest.dump(2) + "\n";
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error(fmt::format("{}: cannot create: {}", temp.string(), std::strerror(errno)));
  writeOnce(fd, bytes, temp.string());
  if (::fsync(fd) != 0) {
    ::close(fd);
    throw std::runtime_error(fmt::format("{}: fsync failed", temp.string()));
  }
  ::close(fd);
  std::error_code ec;
  std::filesystem::rename(temp, path, ec);
  if (ec) throw std::runtime_error(fmt::format("{}: cannot rename into place: {}", path.string(), ec.message()));
}

std::string manifestMismatch(const json& a, const json& b, bool ignore_shard) {
  json x = a;
  json y = b;
  if (ignore_shard) {
    if (x.is_object()) x.erase("shard");
    if (y.is_object()) y.erase("shard");
  }
  std::vector<std::string> found;
  differences(x, y, "", &found);
  std::string message;
  for (const std::string& d : found) message += (message.empty() ? "" : "; ") + d;
  return message;
}

}  // namespace singulate::metrics
