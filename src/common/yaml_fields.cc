#include "common/yaml_fields.h"

#include <fmt/format.h>

#include <fstream>
#include <map>
#include <sstream>

#include "common/file_io.h"

namespace singulate {
namespace {

std::string describe(const YAML::Node& node) {
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a map";
  return "nothing";
}

// Nesting deeper than this is no config of ours, and walking it recursively could
// overflow the stack.
constexpr int kMaxYamlDepth = 64;

// A map that names one key twice is refused: yaml-cpp keeps both entries and a lookup
// returns the first, so the second value would be dropped without a word. Keys must be
// plain scalars, compared as written; `path` is the dotted path of `node`.
void rejectDuplicateKeys(const YAML::Node& node, const std::string& source, const std::string& path, int depth) {
  if (depth > kMaxYamlDepth) {
    throw InputError(source, path, fmt::format("nested more than {} levels deep", kMaxYamlDepth));
  }
  if (node.IsMap()) {
    std::map<std::string, int> first_line;
    for (const auto& kv : node) {
      const int line = kv.first.Mark().line + 1;
      if (!kv.first.IsScalar()) {
        throw InputError(source, path, fmt::format("a key must be a plain name, not a list or map (line {})", line));
      }
      const std::string& key = kv.first.Scalar();
      const std::string child = joinFieldPath(path, key);
      const auto [it, inserted] = first_line.emplace(key, line);
      if (!inserted) {
        throw InputError(source, child, fmt::format("duplicate key (line {}; first at line {})", line, it->second));
      }
      rejectDuplicateKeys(kv.second, source, child, depth + 1);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      rejectDuplicateKeys(node[i], source, fmt::format("{}[{}]", path, i), depth + 1);
    }
  }
}

}  // namespace

YAML::Node loadYamlFile(const std::string& path) { return parseYaml(readInputFile(path, "YAML file"), path); }

YAML::Node parseYaml(const std::string& text, const std::string& source) {
  try {
    YAML::Node root = YAML::Load(text);
    rejectDuplicateKeys(root, source, "", 0);
    return root;
  } catch (const YAML::Exception& e) {
    throw InputError(source, "", "malformed YAML at line " + std::to_string(e.mark.line + 1) + ", column " +
                                     std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
}

YamlFields::YamlFields(const YAML::Node& node, std::string file, std::string path, Problems* problems)
    : node_(node), file_(std::move(file)), path_(std::move(path)), problems_(problems) {
  if (node_ && !node_.IsNull() && !node_.IsMap()) {
    problems_->add(file_, path_, "expected a map of keys, got " + describe(node_));
    node_ = YAML::Node();
  }
}

std::string YamlFields::fieldPath(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

bool YamlFields::has(const std::string& key) const {
  return node_ && node_.IsMap() && node_[key] && !node_[key].IsNull();
}

YAML::Node YamlFields::raw(const std::string& key) {
  read_keys_.insert(key);
  if (!has(key)) return YAML::Node();
  return node_[key];
}

YamlFields YamlFields::child(const std::string& key) {
  return YamlFields(raw(key), file_, fieldPath(key), problems_);
}

void YamlFields::read(const std::string& key, double* value) {
  const YAML::Node n = raw(key);
  if (!n || n.IsNull()) return;
  double v = 0.0;
  if (!n.IsScalar() || !YAML::convert<double>::decode(n, v)) {
    problems_->add(file_, fieldPath(key), "expected a number, got " + describe(n));
    return;
  }
  if (!std::isfinite(v)) {
    problems_->add(file_, fieldPath(key), "expected a finite number, got " + describe(n));
    return;
  }
  *value = v;
}

void YamlFields::read(const std::string& key, int* value) {
  const YAML::Node n = raw(key);
  if (!n || n.IsNull()) return;
  int v = 0;
  if (!n.IsScalar() || !YAML::convert<int>::decode(n, v)) {
    problems_->add(file_, fieldPath(key), "expected an integer, got " + describe(n));
    return;
  }
  *value = v;
}

void YamlFields::read(const std::string& key, std::uint64_t* value) {
  const YAML::Node n = raw(key);
  if (!n || n.IsNull()) return;
  std::uint64_t v = 0;
  if (!n.IsScalar() || n.Scalar().starts_with("-") || !YAML::convert<std::uint64_t>::decode(n, v)) {
    problems_->add(file_, fieldPath(key), "expected a non-negative integer, got " + describe(n));
    return;
  }
  *value = v;
}

void YamlFields::read(const std::string& key, bool* value) {
  const YAML::Node n = raw(key);
  if (!n || n.IsNull()) return;
  bool v = false;
  if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v)) {
    problems_->add(file_, fieldPath(key), "expected true or false, got " + describe(n));
    return;
  }
  *value = v;
}

void YamlFields::read(const std::string& key, std::string* value) {
  const YAML::Node n = raw(key);
  if (!n || n.IsNull()) return;
  if (!n.IsScalar()) {
    problems_->add(file_, fieldPath(key), "expected a string, got " + describe(n));
    return;
  }
  *value = n.Scalar();
}

void YamlFields::read(const std::string& key, std::vector<double>* value) {
  const YAML::Node n = raw(key);
  if (!n || n.IsNull()) return;
  if (!n.IsSequence()) {
    problems_->add(file_, fieldPath(key), "expected a list of numbers, got " + describe(n));
    return;
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    double v = 0.0;
    if (!n[i].IsScalar() || !YAML::convert<double>::decode(n[i], v) || !std::isfinite(v)) {
      problems_->add(file_, fieldPath(key) + "[" + std::to_string(i) + "]",
                     "expected a finite number, got " + describe(n[i]));
      return;
    }
    out.push_back(v);
  }
  *value = std::move(out);
}

void YamlFields::read(const std::string& key, std::vector<std::string>* value) {
  const YAML::Node n = raw(key);
  if (!n || n.IsNull()) return;
  if (!n.IsSequence()) {
    problems_->add(file_, fieldPath(key), "expected a list of strings, got " + describe(n));
    return;
  }
  std::vector<std::string> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    if (!n[i].IsScalar()) {
      problems_->add(file_, fieldPath(key) + "[" + std::to_string(i) + "]", "expected a string, got " + describe(n[i]));
      return;
    }
    out.push_back(n[i].Scalar());
  }
  *value = std::move(out);
}

void YamlFields::read(const std::string& key, std::map<std::string, double>* value) {
  const YAML::Node n = raw(key);
  if (!n || n.IsNull()) return;
  if (!n.IsMap()) {
    problems_->add(file_, fieldPath(key), "expected a map of names to numbers, got " + describe(n));
    return;
  }
  std::map<std::string, double> out = *value;
  for (const auto& kv : n) {
    const std::string name = kv.first.as<std::string>();
    double v = 0.0;
    if (!kv.second.IsScalar() || !YAML::convert<double>::decode(kv.second, v) || !std::isfinite(v)) {
      problems_->add(file_, fieldPath(key) + "." + name, "expected a finite number, got " + describe(kv.second));
      return;
    }
    out[name] = v;
  }
  *value = std::move(out);
}

void YamlFields::finish() {
  if (!node_ || !node_.IsMap()) return;
  for (const auto& kv : node_) {
    const std::string key = kv.first.as<std::string>();
    if (!read_keys_.count(key)) problems_->add(file_, fieldPath(key), "unknown key");
  }
}

}  // namespace singulate
