// libFuzzer harness: a batch folder's results.jsonl and manifest.json, read as `singulate
// report` (merged, with its missing episodes) and `batch --resume` read them. Input:
// results.jsonl, then "\n#---\n", then manifest.json.
#include <cstddef>
#include <cstdint>
#include <string>

#include "common/error.h"
#include "fuzz/fuzz_input.h"
#include "metrics/batch_results.h"
#include "metrics/report.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto [results, manifest] = singulate::fuzz::splitTwo(data, size);
  static const std::filesystem::path dir = singulate::fuzz::scratchDir("results");
  singulate::fuzz::writeFile(dir / "results.jsonl", results);
  singulate::fuzz::writeFile(dir / "manifest.json", manifest);
  try {
    singulate::metrics::readResultsFile(dir / "results.jsonl");
  } catch (const singulate::InputError&) {
  }
  try {
    singulate::metrics::readManifest(dir);
  } catch (const singulate::InputError&) {
  }
  try {
    singulate::metrics::loadBatch({dir});
  } catch (const singulate::InputError&) {
  }
  return 0;
}
