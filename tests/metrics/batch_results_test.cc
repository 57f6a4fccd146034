#include "metrics/batch_results.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/error.h"

namespace singulate::metrics {
namespace {

namespace fs = std::filesystem;

/// A fresh empty folder per test, removed afterwards.
class BatchResults : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("singulate_batch_results_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path dir_;
};

EpisodeResultLine doneLine(const std::string& strategy, int episode) {
  EpisodeResultLine r;
  r.key = {"paper_b", strategy, episode};
  r.seed = 1234567890123ULL + static_cast<std::uint64_t>(episode);
  r.wall_s = 12.5;
  r.summary = nlohmann::ordered_json::parse(R"({"zeta": 1, "alpha": {"counted": 3, "actual": 4}})");
  return r;
}

EpisodeResultLine failedLine(int episode) {
  EpisodeResultLine r;
  r.key = {"paper_b", "adaptive", episode};
  r.seed = 99;
  r.failed = true;
  r.failure = "time limit 900 s exceeded";
  r.wall_s = 900.1;
  return r;
}

std::string readAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void appendRaw(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::app);
  out << bytes;
}

nlohmann::ordered_json sampleManifest() {
  return nlohmann::ordered_json::parse(R"({
    "format": "singulate-batch-1",
    "batch": {"scenarios": [{"name": "paper_b", "file": "scenarios/paper_b.yaml", "hash": "abc"}],
              "strategies": ["fixed", "adaptive"], "episodes": 10, "config_file": "", "overrides": [],
              "config_hashes": {"fixed": "1", "adaptive": "2"}, "time_limit_s": 900},
    "shard": {"index": 0, "count": 2},
    "build": {"software_version": "0.1.0", "git_commit": "", "dependencies": {"bullet": "3.24"}}})");
}

TEST_F(BatchResults, RoundTripKeepsEveryFieldAndKeyOrder) {
  const fs::path file = dir_ / "results.jsonl";
  appendResultLine(file, doneLine("fixed", 0));
  appendResultLine(file, failedLine(1));
  const ResultsFile r = readResultsFile(file);
  ASSERT_EQ(r.lines.size(), 2u);
  EXPECT_FALSE(r.truncated_last_line);
  EXPECT_EQ(r.valid_bytes, fs::file_size(file));

  const EpisodeResultLine& a = r.lines[0];
  EXPECT_EQ(a.key, (EpisodeKey{"paper_b", "fixed", 0}));
  EXPECT_EQ(a.seed, 1234567890123ULL);
  EXPECT_FALSE(a.failed);
  EXPECT_DOUBLE_EQ(a.wall_s, 12.5);
  EXPECT_EQ(a.summary.dump(), R"({"zeta":1,"alpha":{"counted":3,"actual":4}})");

  const EpisodeResultLine& b = r.lines[1];
  EXPECT_TRUE(b.failed);
  EXPECT_EQ(b.failure, "time limit 900 s exceeded");
  EXPECT_TRUE(b.summary.is_null());

  // Lines are the fixed-order JSON, byte for byte.
  const std::string text = readAll(file);
  EXPECT_EQ(text.substr(0, text.find('\n')),
            R"({"scenario":"paper_b","strategy":"fixed","episode":0,"seed":1234567890123,"status":"done",)"
            R"("wall_s":12.5,"summary":{"zeta":1,"alpha":{"counted":3,"actual":4}}})");
  EXPECT_NE(text.find(R"("status":"failed","failure":"time limit 900 s exceeded","wall_s")"), std::string::npos);
  EXPECT_EQ(toJson(resultFromJson(toJson(b), "x", 1)).dump(), toJson(b).dump());
}

TEST_F(BatchResults, MissingFileReadsAsEmpty) {
  const ResultsFile r = readResultsFile(dir_ / "results.jsonl");
  EXPECT_TRUE(r.lines.empty());
  EXPECT_FALSE(r.truncated_last_line);
}

TEST_F(BatchResults, TruncatedLastLineIsDetectedAndIgnored) {
  const fs::path file = dir_ / "results.jsonl";
  appendResultLine(file, doneLine("fixed", 0));
  appendResultLine(file, doneLine("fixed", 1));
  const auto good_size = fs::file_size(file);
  // What a kill -9 in the middle of a write could leave: half a line, no newline.
  const std::string third = toJson(doneLine("fixed", 2)).dump();
  appendRaw(file, third.substr(0, third.size() / 2));
  const ResultsFile r = readResultsFile(file);
  ASSERT_EQ(r.lines.size(), 2u);
  EXPECT_TRUE(r.truncated_last_line);
  EXPECT_EQ(r.lines[1].key.episode, 1);
  EXPECT_EQ(r.valid_bytes, good_size);
}

TEST_F(BatchResults, UnparsableTerminatedLastLineIsIgnoredToo) {
  const fs::path file = dir_ / "results.jsonl";
  appendResultLine(file, doneLine("fixed", 0));
  appendRaw(file, "{\"scenario\": \n");
  const ResultsFile r = readResultsFile(file);
  EXPECT_EQ(r.lines.size(), 1u);
  EXPECT_TRUE(r.truncated_last_line);
}

TEST_F(BatchResults, BrokenMiddleLineIsAnErrorNamingFileAndLine) {
  const fs::path file = dir_ / "results.jsonl";
  appendResultLine(file, doneLine("fixed", 0));
  appendRaw(file, "{\"scenario\": \"paper_b\", \"strat\n");
  appendResultLine(file, doneLine("fixed", 2));
  try {
    readResultsFile(file);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(file.string()), std::string::npos) << what;
    EXPECT_NE(what.find("line 2"), std::string::npos) << what;
  }
}

TEST_F(BatchResults, WellFormedJsonWithBadFieldsIsAnErrorEvenAtTheEnd) {
  const fs::path file = dir_ / "results.jsonl";
  appendResultLine(file, doneLine("fixed", 0));
  appendRaw(file, R"({"scenario":"paper_b","strategy":"fixed","episode":1,"seed":1,"status":"maybe","wall_s":1})"
                  "\n");
  try {
    readResultsFile(file);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("line 2"), std::string::npos) << what;
    EXPECT_NE(what.find("maybe"), std::string::npos) << what;
  }
}

TEST_F(BatchResults, MissingFieldNamesTheField) {
  const nlohmann::json j = nlohmann::json::parse(R"({"scenario":"a","strategy":"fixed","seed":1,"status":"done"})");
  try {
    resultFromJson(j, "r.jsonl", 7);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("r.jsonl"), std::string::npos) << what;
    EXPECT_NE(what.find("line 7"), std::string::npos) << what;
    EXPECT_NE(what.find("\"episode\""), std::string::npos) << what;
  }
}

TEST_F(BatchResults, ManifestRoundTripAndValidation) {
  writeManifest(dir_, sampleManifest());
  EXPECT_FALSE(fs::exists(dir_ / ".manifest.json.tmp"));
  EXPECT_EQ(readManifest(dir_).dump(), sampleManifest().dump());

  // Another format is refused, naming the field.
  auto other = sampleManifest();
  other["format"] = "singulate-batch-0";
  writeManifest(dir_, other);
  try {
    readManifest(dir_);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("format"), std::string::npos) << e.what();
  }
  auto missing = sampleManifest();
  missing.erase("build");
  writeManifest(dir_, missing);
  EXPECT_THROW(readManifest(dir_), InputError);
  EXPECT_THROW(readManifest(dir_ / "nowhere"), InputError);
}

TEST(ManifestMismatch, NamesTheDifferingField) {
  const auto a = sampleManifest();
  EXPECT_EQ(manifestMismatch(a, a, false), "");

  auto b = sampleManifest();
  b["batch"]["episodes"] = 20;
  EXPECT_EQ(manifestMismatch(a, b, false), "batch.episodes: 10 vs 20");

  auto c = sampleManifest();
  c["build"]["dependencies"]["bullet"] = "3.25";
  EXPECT_EQ(manifestMismatch(a, c, true), R"(build.dependencies.bullet: "3.24" vs "3.25")");

  auto d = sampleManifest();
  d["batch"]["strategies"] = {"fixed"};
  EXPECT_NE(manifestMismatch(a, d, true).find("batch.strategies"), std::string::npos);

  // Every difference is named, in key order.
  auto f = sampleManifest();
  f["batch"]["overrides"] = {"max_actions=3"};
  f["batch"]["config_hashes"]["fixed"] = "9";
  EXPECT_EQ(manifestMismatch(a, f, false),
            R"(batch.config_hashes.fixed: "1" vs "9"; batch.overrides: [] vs ["max_actions=3"])");

  auto e = sampleManifest();
  e["build"].erase("git_commit");
  EXPECT_EQ(manifestMismatch(a, e, true), R"(build.git_commit: "" vs (missing))");
  EXPECT_EQ(manifestMismatch(e, a, true), R"(build.git_commit: (missing) vs "")");
}

TEST(ManifestMismatch, ShardIsComparedUnlessIgnored) {
  const auto a = sampleManifest();
  auto b = sampleManifest();
  b["shard"]["index"] = 1;
  EXPECT_EQ(manifestMismatch(a, b, false), "shard.index: 0 vs 1");
  EXPECT_EQ(manifestMismatch(a, b, true), "");
}

}  // namespace
}  // namespace singulate::metrics
