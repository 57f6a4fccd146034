// `singulate run --video` and `singulate replay` end to end: the replay of a run and of
// a batch episode reproduces its frames byte for byte and writes a video with a frame
// per observation; a changed config, summary, build or scenario is refused (exit 2),
// and an existing video is kept without --force.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/videoio.hpp>
#include <string>
#include <tuple>
#include <vector>

#include "support/read_file.h"
#include "support/run_singulate.h"

namespace {
namespace fs = std::filesystem;
using singulate::testing::readFileBytes;
using singulate::testing::runSingulate;

const std::string kScenario = SINGULATE_SOURCE_DATA_DIR "/scenarios/single_item.yaml";

fs::path tempDir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("singulate_replay_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

int videoFrames(const fs::path& video) {
  cv::VideoCapture in(video.string(), cv::CAP_FFMPEG);
  int frames = 0;
  for (cv::Mat f; in.read(f);) ++frames;
  return frames;
}

int observations(const fs::path& episode_dir) {
  return nlohmann::json::parse(readFileBytes(episode_dir / "summary.json"))["episode"]["observations"].get<int>();
}

// Every file under `a` has an identical twin under `b`, and the counts agree.
void expectSameTree(const fs::path& a, const fs::path& b) {
  int files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(a)) {
    if (!entry.is_regular_file()) continue;
    ++files;
    const fs::path twin = b / fs::relative(entry.path(), a);
    EXPECT_EQ(readFileBytes(entry.path()), readFileBytes(twin)) << twin;
  }
  int twins = 0;
  for (const auto& entry : fs::recursive_directory_iterator(b)) twins += entry.is_regular_file();
  EXPECT_GT(files, 0);
  EXPECT_EQ(files, twins);
}

void writeText(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

TEST(Replay, ReproducesARunsFramesAndWritesOneVideoFramePerObservation) {
  const fs::path dir = tempDir("run");
  writeText(dir / "config.yaml", "max_actions: 3\n");
  const auto run = runSingulate("run --scenario " + kScenario + " --config " + (dir / "config.yaml").string() +
                                " --strategy fixed -q --save-frames --out " + (dir / "ep").string() + " --video " +
                                (dir / "run.mp4").string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const int n = observations(dir / "ep");
  EXPECT_EQ(videoFrames(dir / "run.mp4"), n);
  EXPECT_TRUE(fs::exists(dir / "run_steps.png"));

  const auto replay = runSingulate("replay " + (dir / "ep").string() + " -q --save-frames " +
                                   (dir / "replayed").string() + " --out " + (dir / "replay.mp4").string());
  ASSERT_EQ(replay.exit_code, 0) << replay.output;
  expectSameTree(dir / "ep" / "frames", dir / "replayed");
  EXPECT_EQ(videoFrames(dir / "replay.mp4"), n);
  EXPECT_TRUE(fs::exists(dir / "replay_steps.png"));

  // The video is kept unless --force.
  const std::string kept = readFileBytes(dir / "replay.mp4");
  const auto again = runSingulate("replay " + (dir / "ep").string() + " -q --out " + (dir / "replay.mp4").string());
  EXPECT_EQ(again.exit_code, 2) << again.output;
  EXPECT_NE(again.output.find("--force"), std::string::npos) << again.output;
  EXPECT_EQ(readFileBytes(dir / "replay.mp4"), kept);

  // A config file changed since the run.
  writeText(dir / "config.yaml", "max_actions: 4\n");
  const auto changed = runSingulate("replay " + (dir / "ep").string() + " -q --out " + (dir / "c.mp4").string());
  EXPECT_EQ(changed.exit_code, 2) << changed.output;
  EXPECT_NE(changed.output.find("config_hash"), std::string::npos) << changed.output;
  EXPECT_FALSE(fs::exists(dir / "c.mp4"));
  fs::remove_all(dir);
}

TEST(Replay, ReplaysABatchEpisodeBesideItAndRefusesATamperedRecord) {
  const fs::path dir = tempDir("batch");
  const auto batch =
      runSingulate("batch --scenarios " + kScenario + " --strategies adaptive --episodes 1 --set max_actions=3 --out " +
                   (dir / "b").string());
  ASSERT_EQ(batch.exit_code, 0) << batch.output;
  const fs::path episode = dir / "b" / "episodes" / "single_item" / "adaptive" / "0000";
  ASSERT_TRUE(fs::exists(episode / "run.json")) << batch.output;

  // The same episode run by hand with --save-frames, from the inputs run.json names.
  const nlohmann::json inputs = nlohmann::json::parse(readFileBytes(episode / "run.json"));
  std::string args = "run -q --scenario " + inputs["scenario_file"].get<std::string>() + " --seed " +
                     std::to_string(inputs["seed"].get<std::uint64_t>());
  for (const auto& o : inputs["overrides"]) args += " --set " + o.get<std::string>();
  const auto original = runSingulate(args + " --save-frames --out " + (dir / "original").string());
  ASSERT_EQ(original.exit_code, 0) << original.output;

  const auto replay = runSingulate("replay " + episode.string() + " -q --save-frames " + (dir / "replayed").string());
  ASSERT_EQ(replay.exit_code, 0) << replay.output;
  EXPECT_EQ(videoFrames(episode / "episode.mp4"), observations(episode));
  EXPECT_TRUE(fs::exists(episode / "episode_steps.png"));
  expectSameTree(dir / "original" / "frames", dir / "replayed");

  // A summary whose config hash was edited.
  const std::string summary = readFileBytes(episode / "summary.json");
  nlohmann::ordered_json s = nlohmann::ordered_json::parse(summary);
  s["config_hash"] = "0000000000000000";
  writeText(episode / "summary.json", s.dump(2) + "\n");
  auto r = runSingulate("replay " + episode.string() + " -q --force");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("summary.json"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("config_hash"), std::string::npos) << r.output;
  writeText(episode / "summary.json", summary);

  // Another build, another seed, another data folder.
  const std::string provenance = readFileBytes(episode / "run.json");
  for (const auto& [field, value, says] : std::vector<std::tuple<std::string, nlohmann::ordered_json, std::string>>{
           {"executable_hash", "0123456789abcdef", "another build"},
           {"seed", 12345, "does not match summary.json's seed"},
           {"data_dir", "/nowhere", "SINGULATE_DATA_DIR=/nowhere"}}) {
    nlohmann::ordered_json p = nlohmann::ordered_json::parse(provenance);
    p[field] = value;
    writeText(episode / "run.json", p.dump(2));
    r = runSingulate("replay " + episode.string() + " -q --force");
    EXPECT_EQ(r.exit_code, 2) << field << "\n" << r.output;
    EXPECT_NE(r.output.find(field), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(says), std::string::npos) << r.output;
  }

  // A malformed record.
  writeText(episode / "run.json", "{\"seed\": -1}");
  r = runSingulate("replay " + episode.string() + " -q --force");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("run.json"), std::string::npos) << r.output;
  fs::remove(episode / "run.json");
  r = runSingulate("replay " + episode.string() + " -q --force");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("missing"), std::string::npos) << r.output;

  // Running the episode again into its folder (as a batch worker does, with --force) drops the
  // video of the earlier run, which would otherwise show another episode.
  ASSERT_TRUE(fs::exists(episode / "episode.mp4"));
  r = runSingulate(args + " --out " + episode.string() + " --force");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_FALSE(fs::exists(episode / "episode.mp4"));
  EXPECT_FALSE(fs::exists(episode / "episode_steps.png"));
  fs::remove_all(dir);
}

TEST(Replay, RefusesBadVideoFlags) {
  const fs::path dir = tempDir("flags");
  for (const std::string& flags :
       {std::string("--video x.avi"), std::string("--video v.mp4 --video-fps 0"),
        std::string("--video v.mp4 --contact-sheet s.jpg"), std::string("--contact-sheet s.png"),
        std::string("--video ") + (dir / "no" / "such" / "v.mp4").string()}) {
    const auto r = runSingulate("run -q --set max_actions=1 " + flags);
    EXPECT_EQ(r.exit_code, 2) << flags << "\n" << r.output;
  }
  fs::remove_all(dir);
}

}  // namespace
