// libFuzzer harness: an interaction config file (perception, planning and strategy
// settings) and `--set key=value` overrides on top of it. Input: the YAML, then
// "\n#---\n", then one override per line.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "common/error.h"
#include "decision/episode_config.h"
#include "fuzz/fuzz_input.h"
#include "perception/perception_config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto [yaml, set_lines] = singulate::fuzz::splitTwo(data, size);
  std::vector<std::string> overrides;
  std::istringstream lines(set_lines);
  for (std::string line; std::getline(lines, line) && overrides.size() < 16;) overrides.push_back(line);
  try {
    singulate::decision::parseInteractionConfig(yaml, "<fuzz>", overrides);
  } catch (const singulate::InputError&) {
  }
  try {
    singulate::perception::parsePerceptionConfig(yaml, "<fuzz>");
  } catch (const singulate::InputError&) {
  }
  return 0;
}
