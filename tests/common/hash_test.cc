// Tests for common/hash.
#include "common/hash.h"

#include <gtest/gtest.h>

#include <fstream>

#include "common/error.h"

namespace singulate {
namespace {

TEST(Hash, Fnv1a64MatchesTheReferenceValues) {
  EXPECT_EQ(fnv1a64(""), 0xcbf29ce484222325ull);
  EXPECT_EQ(fnv1a64("a"), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(hashHex("a"), "af63dc4c8601ec8c");
  EXPECT_EQ(hashHex("").size(), 16u);
}

TEST(Hash, AFileHashesAsItsBytesAndAMissingFileIsNamed) {
  const auto path = std::filesystem::temp_directory_path() / "singulate_hash_test.txt";
  { std::ofstream(path, std::ios::binary) << "abc"; }
  EXPECT_EQ(fileHashHex(path), hashHex("abc"));
  std::filesystem::remove(path);
  try {
    fileHashHex(path, "model file");
    FAIL() << "no error for a missing file";
  } catch (const InputError& e) {
    EXPECT_EQ(e.problems().front().file, path.string());
  }
}

}  // namespace
}  // namespace singulate
