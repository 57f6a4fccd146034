#pragma once
// The whole perception configuration in one YAML file:
//   segmentation: {...}       SegmentationConfig
//   push_evaluation: {...}    PushEvaluationConfig (matching, sparse, ransac, dense, shape, ...)
//   likelihood_model: path    relative paths resolve against the config file's folder
// Missing keys keep their defaults; unknown keys are errors.

#include <string>

#include "common/error.h"
#include "perception/push_evaluation.h"
#include "perception/segmentation.h"

namespace singulate::perception {

struct PerceptionConfig {
  SegmentationConfig segmentation;
  PushEvaluationConfig push_evaluation;
  std::string likelihood_model;  ///< model file; empty = the shipped assets/models/likelihood_trained.yaml

  void validate(Problems* problems, const std::string& file) const;
};

/// Parses and validates a perception config; throws InputError naming `source` and the field.
PerceptionConfig parsePerceptionConfig(const std::string& text, const std::string& source);
/// Loads and validates a perception config file.
PerceptionConfig loadPerceptionConfig(const std::string& path);

}  // namespace singulate::perception
