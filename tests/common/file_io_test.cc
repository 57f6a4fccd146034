#include "common/file_io.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "common/error.h"

namespace singulate {
namespace {
namespace fs = std::filesystem;

class FileIoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("singulate_file_io_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // The message readInputFile refuses `path` with, or "" when it reads it.
  static std::string refusal(const fs::path& path, std::uintmax_t max_bytes = kMaxInputFileBytes) {
    try {
      readInputFile(path, "test file", max_bytes);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }

  fs::path dir_;
};

TEST_F(FileIoTest, ReadsARegularFileWhole) {
  std::ofstream(dir_ / "a.txt", std::ios::binary) << "one\ntwo";
  EXPECT_EQ(readInputFile(dir_ / "a.txt", "test file"), std::string("one\ntwo"));
}

TEST_F(FileIoTest, RefusesWhatIsNotAReadableRegularFileAndNamesIt) {
  EXPECT_NE(refusal(dir_ / "missing").find("cannot open test file"), std::string::npos);
  EXPECT_NE(refusal(dir_).find("test file is a directory"), std::string::npos);
  EXPECT_NE(refusal("/dev/null").find("is not a regular file"), std::string::npos);
  EXPECT_NE(refusal("").find("an empty path"), std::string::npos);
  fs::create_symlink("loop", dir_ / "loop");
  const std::string loop = refusal(dir_ / "loop");
  EXPECT_NE(loop.find((dir_ / "loop").string()), std::string::npos) << loop;
  EXPECT_NE(loop.find("symbolic links"), std::string::npos) << loop;
  const std::string long_name = refusal(dir_ / std::string(5000, 'a'));
  EXPECT_NE(long_name.find("File name too long"), std::string::npos) << long_name.substr(0, 100);
}

TEST_F(FileIoTest, RefusesAFileLargerThanTheLimit) {
  std::ofstream(dir_ / "big.txt") << std::string(100, 'x');
  EXPECT_EQ(refusal(dir_ / "big.txt", 100), "");
  EXPECT_NE(refusal(dir_ / "big.txt", 99).find("is 100 bytes, more than the 99"), std::string::npos);
}

}  // namespace
}  // namespace singulate
