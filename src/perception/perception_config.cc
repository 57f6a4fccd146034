#include "perception/perception_config.h"

#include <filesystem>
#include <fstream>

#include "common/config_fields.h"
#include "common/file_io.h"
#include "common/yaml_fields.h"

namespace singulate::perception {

void PerceptionConfig::validate(Problems* p, const std::string& file) const {
  segmentation.validate(p, file, "segmentation");
  push_evaluation.validate(p, file, "push_evaluation");
}

PerceptionConfig parsePerceptionConfig(const std::string& text, const std::string& source) {
  const YAML::Node root = parseYaml(text, source);
  Problems problems;
  PerceptionConfig config;
  YamlFields y(root, source, "", &problems);
  readConfigSection(y, "segmentation", &config.segmentation);
  readConfigSection(y, "push_evaluation", &config.push_evaluation);
  y.read("likelihood_model", &config.likelihood_model);
  y.finish();
  problems.throwIfAny();  // type problems first: validation of half-read values would only add noise
  config.validate(&problems, source);
  problems.throwIfAny();
  return config;
}

PerceptionConfig loadPerceptionConfig(const std::string& path) {
  PerceptionConfig config = parsePerceptionConfig(readInputFile(path, "perception config file"), path);
  if (!config.likelihood_model.empty() && std::filesystem::path(config.likelihood_model).is_relative()) {
    config.likelihood_model = (std::filesystem::path(path).parent_path() / config.likelihood_model).string();
  }
  return config;
}

}  // namespace singulate::perception
