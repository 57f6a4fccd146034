// libFuzzer harness: an episode folder's run.json, read as `singulate replay` reads it
// before running the episode again.
#include <cstddef>
#include <cstdint>
#include <string>

#include "common/error.h"
#include "fuzz/fuzz_input.h"
#include "tools/singulate/run_provenance.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path dir = singulate::fuzz::scratchDir("run_record");
  singulate::fuzz::writeFile(dir / "run.json", std::string(reinterpret_cast<const char*>(data), size));
  try {
    singulate::cli::readRunProvenance(dir);
  } catch (const singulate::InputError&) {
  }
  return 0;
}
