// Runs the real `singulate` binary and checks exit codes and messages for good and bad input.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include "support/run_singulate.h"

namespace {
namespace fs = std::filesystem;

using Result = singulate::testing::CommandResult;
Result run(const std::string& args) { return singulate::testing::runSingulate(args); }

fs::path tempFile(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("singulate_cli_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(p) << text;
  return p;
}

TEST(Cli, SceneWithTheDefaultScenarioPrintsItsItems) {
  const Result r = run("scene");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("scenario default"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("items settled"), std::string::npos) << r.output;
}

TEST(Cli, SceneJsonIsDeterministic) {
  const Result a = run("scene --scenario " SINGULATE_SOURCE_DATA_DIR "/scenarios/single_item.yaml --seed 3 --json");
  const Result b = run("scene --scenario " SINGULATE_SOURCE_DATA_DIR "/scenarios/single_item.yaml --seed 3 --json");
  ASSERT_EQ(a.exit_code, 0) << a.output;
  EXPECT_EQ(a.output, b.output);
  EXPECT_NE(a.output.find("\"items\""), std::string::npos);
}

TEST(Cli, ConfigPrintsEveryEffectiveSettingWithTheOverridesApplied) {
  const Result r =
      run("config --set ratio_threshold=8 --set grasp_planner.max_reach_checks=5 --scenario " SINGULATE_SOURCE_DATA_DIR
          "/scenarios/paper_b.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* expected : {"\"ratio_threshold\": 8.0", "\"max_reach_checks\": 5", "\"interaction_config_hash\"",
                               "\"name\": \"paper_b\"", "\"retract_joints\"", "\"axial_base_m\"", "\"time_step\""}) {
    EXPECT_NE(r.output.find(expected), std::string::npos) << expected << "\n" << r.output;
  }
  const Result bad = run("config --set ratio_threshold=-1");
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("ratio_threshold"), std::string::npos) << bad.output;
}

TEST(Cli, ScenarioCheckAcceptsShippedScenarios) {
  const Result r = run("scenario check " SINGULATE_SOURCE_DATA_DIR "/scenarios/paper_a.yaml");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("ok"), std::string::npos);
}

TEST(Cli, ScenarioCheckListsEveryProblem) {
  const fs::path p = tempFile("bad.yaml",
                              "items: [{type: unicorn, count: 1}, {type: box_checker, count: -3}]\n"
                              "physics: {time_step: -1}\n");
  const Result r = run("scenario check " + p.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("items[0].type"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("items[1].count"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("physics.time_step"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("3 problems"), std::string::npos) << r.output;
  fs::remove(p);
}

TEST(Cli, MalformedScenarioIsAClearErrorNotACrash) {
  const fs::path p = tempFile("malformed.yaml", "items: [{type: box\n ]: :");
  const Result r = run("scene --scenario " + p.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(p.string()), std::string::npos) << r.output;
  fs::remove(p);
}

TEST(Cli, UnknownItemTypeFailsTheSceneWithTheField) {
  const fs::path p = tempFile("unknown.yaml", "items: [{type: unicorn}]\n");
  const Result r = run("scene --scenario " + p.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("items[0].type"), std::string::npos) << r.output;
  fs::remove(p);
}

std::string readBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

TEST(Cli, RenderWritesAFrameFolderThatIsByteIdenticalAcrossRuns) {
  const fs::path base = fs::temp_directory_path() / ("singulate_cli_render_" + std::to_string(::getpid()));
  fs::remove_all(base);
  const std::string scenario = " --scenario " SINGULATE_SOURCE_DATA_DIR "/scenarios/paper_a.yaml --seed 2";
  const Result a = run("render" + scenario + " --out " + (base / "a").string());
  const Result b = run("render" + scenario + " --out " + (base / "b").string());
  ASSERT_EQ(a.exit_code, 0) << a.output;
  ASSERT_EQ(b.exit_code, 0) << b.output;
  EXPECT_NE(a.output.find("items placed 12"), std::string::npos) << a.output;
  for (const char* name : {"rgb.png", "depth.png", "labels.png", "camera.yaml", "cloud.pcd", "depth_preview.png"}) {
    const std::string bytes = readBytes(base / "a" / name);
    EXPECT_FALSE(bytes.empty()) << name;
    EXPECT_EQ(bytes, readBytes(base / "b" / name)) << name;
  }
  // An existing non-empty folder is refused without --force, and kept as it was.
  const std::string before = readBytes(base / "a" / "rgb.png");
  const Result again = run("render" + scenario + " --no-noise --out " + (base / "a").string());
  EXPECT_EQ(again.exit_code, 2) << again.output;
  EXPECT_NE(again.output.find("--force"), std::string::npos) << again.output;
  EXPECT_EQ(readBytes(base / "a" / "rgb.png"), before);
  EXPECT_EQ(run("render" + scenario + " --force --out " + (base / "a").string()).exit_code, 0);
  fs::remove_all(base);
}

TEST(Cli, RenderRejectsBadCameraParameters) {
  const fs::path p = tempFile("camera.yaml", "items: [{type: box_checker}]\ncamera: {fx: 0, min_range: 3, max_range: 2}\n");
  const fs::path out = fs::temp_directory_path() / ("singulate_cli_badcam_" + std::to_string(::getpid()));
  const Result r = run("render --scenario " + p.string() + " --out " + out.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("camera.fx"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("camera.max_range"), std::string::npos) << r.output;
  fs::remove(p);
  fs::remove_all(out);
}

// Simulated frames through the perception core: the path every episode takes.
TEST(Cli, SegmentAndEvaluatePushOnARenderedFrame) {
  const fs::path base = fs::temp_directory_path() / ("singulate_cli_seg_" + std::to_string(::getpid()));
  fs::remove_all(base);
  const Result r = run("render --scenario " SINGULATE_SOURCE_DATA_DIR "/scenarios/paper_b.yaml --out " +
                       (base / "frame").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Result seg = run("segment --frame " + (base / "frame").string() + " --out " + (base / "seg").string());
  ASSERT_EQ(seg.exit_code, 0) << seg.output;
  EXPECT_NE(seg.output.find("\"status\": \"ok\""), std::string::npos) << seg.output;
  // 12 items in a pile make several spatial units, but fewer than 12 (touching items merge).
  std::size_t units = 0;
  for (std::size_t at = seg.output.find("\"point_count\""); at != std::string::npos;
       at = seg.output.find("\"point_count\"", at + 1)) {
    ++units;
  }
  EXPECT_GE(units, 2u) << seg.output;
  EXPECT_LE(units, 12u) << seg.output;
  EXPECT_TRUE(fs::exists(base / "seg" / "units.png"));
  // The same frame before and after: nothing moved.
  const std::string frame = (base / "frame").string();
  const Result same = run("evaluate-push --before " + frame + " --after " + frame + " --target 1");
  EXPECT_EQ(same.exit_code, 0) << same.output;
  EXPECT_NE(same.output.find("no_motion"), std::string::npos) << same.output;
  const Result bad = run("evaluate-push --before " + frame + " --after " + frame + " --target 99");
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("--target"), std::string::npos) << bad.output;
  const Result shifted =
      run("evaluate-push --before " + frame + " --after " + frame + " --target 1 --push-shift 0.03 0");
  EXPECT_EQ(shifted.exit_code, 0) << shifted.output;
  EXPECT_NE(shifted.output.find("no_motion"), std::string::npos) << shifted.output;
  const Result far = run("evaluate-push --before " + frame + " --after " + frame + " --target 1 --push-shift 0.9 0");
  EXPECT_EQ(far.exit_code, 2) << far.output;
  EXPECT_NE(far.output.find("--push-shift"), std::string::npos) << far.output;
  fs::remove_all(base);
}

TEST(Cli, PushAndGraspWriteFramesAndAReproducibleResult) {
  const fs::path base = fs::temp_directory_path() / ("singulate_cli_prim_" + std::to_string(::getpid()));
  fs::remove_all(base);
  const std::string scenario = " --scenario " SINGULATE_SOURCE_DATA_DIR "/scenarios/single_item.yaml --seed 2";
  for (const char* primitive : {"push", "grasp"}) {
    const Result a = run(std::string(primitive) + scenario + " --out " + (base / primitive / "a").string());
    const Result b = run(std::string(primitive) + scenario + " --out " + (base / primitive / "b").string());
    ASSERT_EQ(a.exit_code, 0) << a.output;
    EXPECT_NE(a.output.find("\"ground_truth\""), std::string::npos) << a.output;
    EXPECT_TRUE(fs::exists(base / primitive / "a" / "before" / "depth.png"));
    EXPECT_TRUE(fs::exists(base / primitive / "a" / "after" / "rgb.png"));
    EXPECT_EQ(readBytes(base / primitive / "a" / "result.json"), readBytes(base / primitive / "b" / "result.json"));
  }
  // A single isolated box: the grasp lifts exactly that item and places it.
  const std::string grasp = readBytes(base / "grasp" / "a" / "result.json");
  EXPECT_NE(grasp.find("\"holding\": true"), std::string::npos) << grasp;
  const Result bad = run("push" + scenario + " --target 7 --out " + (base / "bad").string());
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("--target"), std::string::npos) << bad.output;
  fs::remove_all(base);
}

TEST(Cli, BadFlagsAreRejected) {
  EXPECT_NE(run("scene --seed minus-one").exit_code, 0);
  EXPECT_NE(run("scene --scenario /nonexistent.yaml").exit_code, 0);
  EXPECT_NE(run("no-such-command").exit_code, 0);
  EXPECT_NE(run("").exit_code, 0);
}

}  // namespace
