#pragma once
// Strict YAML loading for config structs: a missing key keeps the struct's
// default, an unknown key or a value of the wrong type is a Problem naming the
// file, the dotted field path and the value.
//
//   YamlFields f(node, file, "camera", &problems);
//   f.read("fx", &config.fx);
//   f.finish();   // reports keys that were never read

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "common/error.h"

namespace singulate {

/// Loads a YAML file; a missing or unparsable file throws InputError naming it.
YAML::Node loadYamlFile(const std::string& path);
/// Parses YAML text; `source` names it in errors. A map naming a key twice, a key that is
/// not a plain scalar, and nesting beyond 64 levels are InputErrors naming the path.
YAML::Node parseYaml(const std::string& text, const std::string& source);

class YamlFields {
 public:
  /// `node` should be a map (or null, meaning "all defaults"); anything else is a problem.
  YamlFields(const YAML::Node& node, std::string file, std::string path, Problems* problems);

  const std::string& file() const { return file_; }
  /// Dotted path of a key below this node, for messages.
  std::string fieldPath(const std::string& key) const;
  bool has(const std::string& key) const;
  /// The raw node of a key (marks it as read). Null when absent.
  YAML::Node raw(const std::string& key);
  /// A nested map; absent keys give an empty view (all defaults).
  YamlFields child(const std::string& key);

  // Reads a key into *value when present; on a type problem *value is unchanged.
  void read(const std::string& key, double* value);
  void read(const std::string& key, int* value);
  void read(const std::string& key, std::uint64_t* value);
  void read(const std::string& key, bool* value);
  void read(const std::string& key, std::string* value);
  void read(const std::string& key, std::vector<double>* value);
  void read(const std::string& key, std::vector<std::string>* value);
  /// A map of names to numbers; the names given replace their values, the others keep theirs.
  void read(const std::string& key, std::map<std::string, double>* value);
  template <int N>
  void read(const std::string& key, Eigen::Matrix<double, N, 1>* value) {
    std::vector<double> v;
    read(key, &v);
    if (v.empty()) return;
    if (static_cast<int>(v.size()) != N) {
      problems_->add(file_, fieldPath(key), "expected a list of " + std::to_string(N) + " numbers, got " +
                                                std::to_string(v.size()));
      return;
    }
    for (int i = 0; i < N; ++i) (*value)[i] = v[static_cast<std::size_t>(i)];
  }

  /// Reports every key of this map that was not read as unknown.
  void finish();

  Problems* problems() { return problems_; }

 private:
  YAML::Node node_;
  std::string file_;
  std::string path_;
  Problems* problems_;
  std::set<std::string> read_keys_;
};

}  // namespace singulate
