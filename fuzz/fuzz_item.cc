// libFuzzer harness: an item type, its item.yaml and its mesh (assimp). Input: item.yaml,
// then "\n#---\n", then the mesh file, written as mesh.obj beside it.
#include <cstddef>
#include <cstdint>
#include <string>

#include "common/error.h"
#include "fuzz/fuzz_input.h"
#include "sim/objects/item_type.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto [item_yaml, mesh] = singulate::fuzz::splitTwo(data, size);
  static const std::filesystem::path dir = singulate::fuzz::scratchDir("item");
  singulate::fuzz::writeFile(dir / "item.yaml", item_yaml);
  singulate::fuzz::writeFile(dir / "mesh.obj", mesh);
  try {
    singulate::sim::loadItemType(dir / "item.yaml", "fuzz");
  } catch (const singulate::InputError&) {
  }
  return 0;
}
