// Hostile but fair input to the `singulate` binary: each class of bad input exits 2 with a
// message naming the file, the field and the value (or range), quickly, and work that a
// kill, a failure or a --force replaces is neither lost nor mixed with the new output.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "metrics/batch_results.h"
#include "support/run_singulate.h"

namespace {
namespace fs = std::filesystem;
using singulate::testing::CommandResult;

// Every command here is bad input that must be refused in well under a second; the
// timeout only keeps a regression from hanging the suite (exit 124 fails the test).
CommandResult run(const std::string& args) { return singulate::testing::runSingulate(args, "timeout -k 5 60"); }

const std::string kDataDir = SINGULATE_SOURCE_DATA_DIR;
const std::string kScenario = kDataDir + "/scenarios/single_item.yaml";

class HostileInput : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("singulate_hostile_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    const CommandResult r =
        singulate::testing::runSingulate("render --scenario " + kScenario + " --out " + (root_ / "frame").string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }

  static fs::path write(const std::string& name, const std::string& text) {
    const fs::path p = root_ / name;
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
  // A copy of the rendered frame folder, to spoil one file of.
  static fs::path frameCopy(const std::string& name) {
    const fs::path dir = root_ / name;
    fs::remove_all(dir);
    fs::copy(root_ / "frame", dir, fs::copy_options::recursive);
    return dir;
  }
  static fs::path root_;
};
fs::path HostileInput::root_;

// Exit 2, with every one of `needles` in the message.
void expectRefused(const CommandResult& r, const std::vector<std::string>& needles) {
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(r.output.find("internal error"), std::string::npos) << r.output;
  for (const std::string& n : needles) EXPECT_NE(r.output.find(n), std::string::npos) << n << "\n" << r.output;
}

TEST_F(HostileInput, OverlongNamesAndPathsAreInputErrors) {
  const fs::path type = write("long_type.yaml", "items: [{type: " + std::string(300, 'x') + "}]\n");
  expectRefused(run("scene --scenario " + type.string()), {"long_type.yaml", "items[0].type", "is not an item type"});
  expectRefused(run("scenario check " + type.string()), {"items[0].type"});
  const fs::path urdf =
      write("long_urdf.yaml", "items: [{type: box_flat}]\nrobot: {urdf: " + std::string(5000, 'a') + "}\n");
  expectRefused(run("scene --scenario " + urdf.string()), {"long_urdf.yaml", "robot.urdf", "File name too long"});
  expectRefused(run("segment --frame " + std::string(5000, 'a')), {"File name too long"});
}

TEST_F(HostileInput, BrokenFrameFilesNameTheFile) {
  const fs::path loop = frameCopy("loop");
  fs::remove(loop / "rgb.png");
  fs::create_symlink("rgb.png", loop / "rgb.png");
  expectRefused(run("segment --frame " + loop.string()), {"rgb.png", "symbolic links"});

  // A PNG header claiming 100000 x 100000 pixels, with almost no data behind it.
  const fs::path huge = frameCopy("huge");
  const unsigned char png[] = {0x89, 'P',  'N',  'G', '\r', '\n', 0x1a, '\n', 0, 0, 0, 13, 'I', 'H', 'D', 'R', 0,
                               1,    0x86, 0xa0, 0,   1,    0x86, 0xa0, 16,   0, 0, 0, 0,  0,   0,   0,   0};
  std::ofstream(huge / "depth.png", std::ios::binary).write(reinterpret_cast<const char*>(png), sizeof png);
  expectRefused(run("segment --frame " + huge.string()), {"depth.png", "100000x100000", "640x480"});

  const fs::path text = frameCopy("text");
  std::ofstream(text / "rgb.png") << "not a png";
  expectRefused(run("segment --frame " + text.string()), {"rgb.png", "not a PNG"});
}

TEST_F(HostileInput, EveryCameraYamlKeyIsRequired) {
  const fs::path empty = frameCopy("cam_empty");
  std::ofstream(empty / "camera.yaml", std::ios::trunc).flush();
  expectRefused(run("segment --frame " + empty.string()), {"camera.yaml", "empty"});
  const fs::path comments = frameCopy("cam_comments");
  std::ofstream(comments / "camera.yaml", std::ios::trunc) << "# nothing here\n";
  expectRefused(run("segment --frame " + comments.string()), {"camera.yaml", "empty"});

  std::ifstream in(root_ / "frame" / "camera.yaml");
  std::string line, without_pose, without_fx;
  bool in_pose = false;
  while (std::getline(in, line)) {
    if (line.rfind("X_BC", 0) == 0) in_pose = true;
    if (!in_pose) without_pose += line + "\n";
    if (line.rfind("fx:", 0) != 0) without_fx += line + "\n";
  }
  const fs::path no_pose = frameCopy("cam_no_pose");
  std::ofstream(no_pose / "camera.yaml", std::ios::trunc) << without_pose;
  expectRefused(run("segment --frame " + no_pose.string()), {"camera.yaml", "X_BC", "missing"});
  const fs::path no_fx = frameCopy("cam_no_fx");
  std::ofstream(no_fx / "camera.yaml", std::ios::trunc) << without_fx;
  expectRefused(run("segment --frame " + no_fx.string()), {"camera.yaml: fx: missing"});
  const fs::path twice = frameCopy("cam_twice");
  std::ofstream(twice / "camera.yaml", std::ios::app) << "fx: 600\n";
  expectRefused(run("segment --frame " + twice.string()), {"camera.yaml: fx: duplicate key"});
}

TEST_F(HostileInput, DuplicateKeysAreRefusedInScenariosModelsAndOverrides) {
  const fs::path scenario = write("dup.yaml", "items: [{type: box_flat}]\npile: {spread: 0.02}\npile: {spread: 0.2}\n");
  expectRefused(run("scene --scenario " + scenario.string()),
                {"dup.yaml: pile: duplicate key (line 3; first at line 2)"});
  std::ifstream in(kDataDir + "/assets/models/likelihood_trained.yaml");
  const std::string model((std::istreambuf_iterator<char>(in)), {});
  const fs::path dup_model = write("dup_model.yaml", model + "smoothing: 2\n");
  expectRefused(run("run --scenario " + kScenario + " --set likelihood_model=" + dup_model.string()),
                {"dup_model.yaml: smoothing: duplicate key"});
  expectRefused(
      run("run --scenario " + kScenario + " --set 'push_planner={boundary_samples: 24, boundary_samples: 99}'"),
      {"push_planner.boundary_samples", "duplicate key"});
}

TEST_F(HostileInput, ValuesThatWouldCauseUnboundedWorkAreRefusedWithTheirRange) {
  const fs::path hang = write("hang.yaml",
                              "items: [{type: box_flat}]\n"
                              "pile: {max_attempts: 2000000000, drop_interval: 100000}\n"
                              "physics: {time_step: 1e-7}\n");
  expectRefused(run("scene --scenario " + hang.string()),
                {"pile.max_attempts: must be in [1, 100], got 2000000000", "pile.drop_interval: must be in [0, 5] s",
                 "physics.time_step: must be in [0.001, 0.02] s, got 1e-07"});
  const fs::path crowd = write("crowd.yaml", "items: [{type: box_flat, count: 70}]\n");
  expectRefused(run("scenario check " + crowd.string()), {"crowd.yaml: items: must total at most 40 items, got 70"});
  const fs::path slow = write("slow.yaml",
                              "items: [{type: box_flat, count: 40}]\n"
                              "pile: {max_attempts: 100, drop_interval: 5, settle_time_max: 60}\n");
  expectRefused(run("scenario check " + slow.string()), {"slow.yaml: pile:", "physics steps at worst"});
  const std::vector<std::pair<std::string, std::string>> overrides = {
      {"perception.push_evaluation.sparse.lk_window_px=100001", "lk_window_px"},
      {"perception.push_evaluation.dense.match_radius=1e-300", "match_radius: must be in [0.001, 0.03] m"},
      {"perception.push_evaluation.refinement.icp_iterations=2000000000", "icp_iterations: must be in [0, 200]"},
      {"perception.push_evaluation.ransac.iterations=2000000000", "ransac.iterations: must be in [1, 10000]"},
      {"max_pushes_per_target=2147483647", "max_pushes_per_target: must be in [1, 100]"},
      {"max_actions=100000000", "max_actions: must be in [1, 5000]"},
  };
  for (const auto& [set, needle] : overrides) {
    expectRefused(run("run --scenario " + kScenario + " --set " + set), {"<cli>", needle});
  }
  const fs::path slow_arm =
      write("slow_arm.yaml",
            "items: [{type: box_flat}]\n"
            "manipulation: {waypoint_spacing_m: 1e-9, push_speed: 1e-9, arrangement_rows: 2000000000}\n");
  expectRefused(run("scenario check " + slow_arm.string()),
                {"manipulation.waypoint_spacing_m", "manipulation.push_speed", "manipulation.arrangement_rows"});
}

TEST_F(HostileInput, OutOfRangeRobotSettingsAreRefused) {
  const fs::path pan = write("pan.yaml", "items: [{type: box_flat}]\nrobot: {head_pan: -1e308}\n");
  expectRefused(run("scene --scenario " + pan.string()), {"pan.yaml: robot.head_pan: must be within the joint limits"});
  const fs::path joint = write("joint.yaml", "items: [{type: box_flat}]\nrobot: {joints: {no_such_joint: 1}}\n");
  for (const char* command : {"scene --scenario ", "scenario check "}) {
    expectRefused(run(command + joint.string()), {"joint.yaml: robot.joints.no_such_joint", "no movable joint"});
  }
  const fs::path limit = write("limit.yaml", "items: [{type: box_flat}]\nrobot: {joints: {r_elbow_flex_joint: 5}}\n");
  expectRefused(run("scenario check " + limit.string()),
                {"robot.joints.r_elbow_flex_joint: must be within the joint limits"});
  const fs::path name = write("name.yaml", "name: ../../escape\nitems: [{type: box_flat}]\n");
  expectRefused(run("scenario check " + name.string()), {"name.yaml: name:", "is not a scenario name"});
}

TEST_F(HostileInput, ScenarioCheckLoadsTheRobotAsSceneDoes) {
  std::ifstream in(kDataDir + "/assets/pr2/pr2.urdf");
  const std::string urdf((std::istreambuf_iterator<char>(in)), {});
  const std::vector<std::pair<std::string, std::string>> robots = {
      {write("truncated.urdf", urdf.substr(0, 300)).string(), "cannot parse URDF"},
      {write("empty.urdf", "").string(), "URDF"},
      {write("binary.urdf", std::string("\x7f"
                                        "ELF\x02\x01\x01\0\0\0",
                                        10))
           .string(),
       "URDF"},
      {root_.string(), "is a directory"},
      {"/dev/null", "is not a regular file"},
  };
  for (const auto& [path, needle] : robots) {
    const fs::path scenario = write("robot.yaml", "items: [{type: box_flat}]\nrobot: {urdf: '" + path + "'}\n");
    for (const char* command : {"scenario check ", "scene --scenario "}) {
      expectRefused(run(command + scenario.string()), {"robot.yaml: robot.urdf", needle});
    }
  }
}

TEST_F(HostileInput, BadFlagsAndModelsAreRefused) {
  expectRefused(run("scene --seed -5"), {"--seed", "non-negative integer"});
  expectRefused(run("scene --seed 18446744073709551616"), {"--seed", "below 2^64"});
  expectRefused(run("run --out ''"), {"--out", "must not be empty"});
  const std::string batch = "batch --scenarios " + kScenario + " --strategies grasp-only --out " + (root_ / "no_batch").string();
  expectRefused(run(batch + " --episodes 1000000"), {"--episodes: must be in [1, 100000], got 1000000"});
  expectRefused(run(batch + " --episodes 1 --jobs 100000"), {"--jobs: must be in [1, 256], got 100000"});
  expectRefused(run(batch + " --episodes 1 --time-limit 1e12"), {"--time-limit: must be in [0, 86400] s"});
  expectRefused(run("train-sequences --pile-spread inf --out " + (root_ / "no_training").string()),
                {"--pile-spread: must be in (0, 0.1] m, got inf"});
  expectRefused(run("train-sequences --max-items 1000 --out " + (root_ / "no_training").string()),
                {"--max-items: must be in [--min-items = 2, 40], got 1000"});
  std::string many;
  for (int v = 1; v <= 40; ++v) {
    if (v > 1) many += ",";
    many += std::to_string(v);
  }
  expectRefused(run("sweep --scenarios " + kScenario + " --strategies grasp-only --episodes 1 --param max_actions=" + many +
                    " --param pushes_before_grasp=" + many + " --out " + (root_ / "no_sweep").string()),
                {"--param", "more than 1000 combinations"});
  expectRefused(run("run --scenario " + kScenario + " --set likelihood_model=" + root_.string()),
                {root_.string() + ": likelihood_model: likelihood model file is a directory"});
  const fs::path huge = write("huge_counts.yaml",
                              "score_bins: 2\nsmoothing: 1\n"
                              "small_motion: {single: [1e308, 1], multiple: [1, 1]}\n"
                              "large_motion: {single: [1, 1], multiple: [1, 1]}\n");
  const CommandResult r = run("run --scenario " + kScenario + " --set likelihood_model=" + huge.string());
  expectRefused(r, {"huge_counts.yaml: small_motion.single: counts must be in [0, 1000000000]"});
}

TEST_F(HostileInput, AnEmptyCloudNamesTheFrameFolder) {
  // A camera looking away from the table: nothing inside the workspace box.
  const fs::path away = frameCopy("away");
  std::ifstream in(away / "camera.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), {});
  in.close();
  text.replace(text.find("xyz: [0."), 8, "xyz: [9.");  // x = 9.x m: the table is beyond the camera's range
  std::ofstream(away / "camera.yaml", std::ios::trunc) << text;
  const CommandResult r = run("segment --frame " + away.string());
  expectRefused(r, {away.string() + ": depth: empty cloud"});
}

TEST_F(HostileInput, ACameraTooLargeToRenderIsReportedAgainstTheScenario) {
  const fs::path camera = write("camera.yaml", "items: [{type: box_flat}]\ncamera: {width: 20000, height: 480}\n");
  expectRefused(run("render --scenario " + camera.string() + " --out " + (root_ / "no_render").string()),
                {"camera.yaml: camera.width: must be in [16, 4096] pixels, got 20000"});
}

// Runs `args` as an unprivileged user when the test runs as root (as in CI), so that file
// permissions apply; as a normal user, directly.
CommandResult runUnprivileged(const std::string& args) {
  if (::geteuid() != 0) return run(args);
  return singulate::testing::runSingulate(args, "timeout -k 5 60 setpriv --reuid=65534 --regid=65534 --clear-groups");
}

TEST_F(HostileInput, AReadOnlyBatchIsRefusedForWhatItIs) {
  const fs::path out = root_ / "batch_ro";
  const std::string batch =
      "batch --scenarios " + kScenario + " --strategies grasp-only --episodes 1 --jobs 1 --out " + out.string();
  ASSERT_EQ(run(batch).exit_code, 0);
  // The folder itself read-only: not "another batch is running".
  fs::permissions(out, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read | fs::perms::group_exec |
                           fs::perms::others_read | fs::perms::others_exec);
  fs::permissions(root_, fs::perms::others_exec | fs::perms::others_read, fs::perm_options::add);
  CommandResult r = runUnprivileged(batch + " --resume");
  expectRefused(r, {"batch_ro"});
  EXPECT_EQ(r.output.find("another singulate batch is running"), std::string::npos) << r.output;
  // The folder writable (by the unprivileged user) but results.jsonl not.
  if (::geteuid() == 0) {
    for (const fs::path& p : {out, out / ".lock", out / "results.jsonl"})
      ASSERT_EQ(::chown(p.c_str(), 65534, 65534), 0);
  }
  fs::permissions(out, fs::perms::owner_all, fs::perm_options::add);
  fs::permissions(out / "results.jsonl", fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read);
  r = runUnprivileged(batch + " --resume");
  expectRefused(r, {"results.jsonl", "is not writable"});
}

TEST_F(HostileInput, RetryFailedRunsTheFailedEpisodesAgainAndKeepsOneLineEach) {
  const fs::path out = root_ / "retry";
  const std::string batch =
      "batch --scenarios " + kScenario + " --strategies grasp-only --episodes 3 --jobs 2 --out " + out.string();
  ASSERT_EQ(run(batch).exit_code, 0);
  // Mark episode 1 failed, as a worker killed by a signal is recorded.
  const fs::path results = out / "results.jsonl";
  auto file = singulate::metrics::readResultsFile(results);
  ASSERT_EQ(file.lines.size(), 3u);
  std::string text;
  for (auto& line : file.lines) {
    if (line.key.episode == 1) {
      line.failed = true;
      line.failure = "exit signal 9";
      line.summary = nullptr;
    }
    text += singulate::metrics::toJson(line).dump() + "\n";
  }
  std::ofstream(results, std::ios::trunc) << text;

  CommandResult r = run(batch + " --resume");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("3 recorded before"), std::string::npos) << r.output;
  r = run(batch + " --resume --retry-failed");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("1 failed retried, 1 done and 0 failed now"), std::string::npos) << r.output;
  file = singulate::metrics::readResultsFile(results);
  ASSERT_EQ(file.lines.size(), 3u);
  std::vector<int> episodes;
  for (const auto& line : file.lines) {
    EXPECT_FALSE(line.failed) << line.failure;
    episodes.push_back(line.key.episode);
  }
  std::sort(episodes.begin(), episodes.end());
  EXPECT_EQ(episodes, (std::vector<int>{0, 1, 2}));
  expectRefused(run(batch + " --retry-failed"), {"--retry-failed", "--resume"});
}

TEST_F(HostileInput, RunForceReplacesTheEarlierFramesInsteadOfMixingThem) {
  const fs::path out = root_ / "forced";
  const std::string episode = "run --scenario " + kScenario + " --strategy grasp-only --quiet --out " + out.string();
  ASSERT_EQ(run(episode + " --save-frames").exit_code, 0);
  ASSERT_TRUE(fs::is_directory(out / "frames"));
  std::ofstream(out / "notes.txt") << "mine";
  const CommandResult r = run(episode + " --force");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_FALSE(fs::exists(out / "frames")) << "the earlier run's frames stayed beside the new output";
  EXPECT_TRUE(fs::exists(out / "summary.json"));
  EXPECT_TRUE(fs::exists(out / "notes.txt")) << "a file the run did not write was removed";
}

}  // namespace
