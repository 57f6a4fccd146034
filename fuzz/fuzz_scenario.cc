// libFuzzer harness: a scenario file, parsed and validated as `singulate scene` does
// before it simulates.
#include <cstddef>
#include <cstdint>
#include <string>

#include "common/error.h"
#include "common/yaml_fields.h"
#include "sim/scenario/scenario.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    singulate::Problems problems;
    singulate::sim::parseScenario(singulate::parseYaml(text, "<fuzz>"), "<fuzz>", &problems);
  } catch (const singulate::InputError&) {
  }
  return 0;
}
