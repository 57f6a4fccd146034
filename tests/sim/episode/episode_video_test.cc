// Episode videos and contact sheets: one frame per observation at the stated size, the
// sheet's thinning, the pictures' geometry, and that a video leaves the episode's
// outputs unchanged. The first tests feed hand-made observations (no simulator); the
// last runs short episodes.
#include "sim/episode/episode_video.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "decision/episode_config.h"
#include "sim/episode/arrangement_picture.h"
#include "sim/episode/episode_runner.h"
#include "sim/episode/step_picture.h"
#include "sim/world/scene.h"
#include "support/read_file.h"

namespace singulate::sim {
namespace {
namespace fs = std::filesystem;

fs::path tempDir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("singulate_video_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

// A grey frame from a camera 1 m above the default workspace's centre, looking down.
Frame topDownFrame() {
  Frame f;
  f.rgb = cv::Mat(480, 640, CV_8UC3, cv::Scalar(120, 120, 120));
  f.depth = cv::Mat(480, 640, CV_16UC1, cv::Scalar(1000));
  Eigen::Matrix3d R_BC;
  R_BC.col(0) = -Eigen::Vector3d::UnitY();
  R_BC.col(1) = -Eigen::Vector3d::UnitX();
  R_BC.col(2) = -Eigen::Vector3d::UnitZ();
  f.X_BC.linear() = R_BC;
  f.X_BC.translation() << 0.75, 0.06, 1.75;
  return f;
}

// One unit: a 30 x 30 pixel square at the image centre.
perception::SceneState oneUnit() {
  perception::SceneState scene;
  scene.width = 640;
  scene.height = 480;
  perception::SpatialUnit unit;
  unit.id = 1;
  for (int v = 225; v < 255; ++v)
    for (int u = 305; u < 335; ++u) unit.pixel_indices.push_back(v * 640 + u);
  scene.units.push_back(unit);
  return scene;
}

decision::ActionRecord pushOn(int step) {
  decision::ActionRecord r;
  r.step = step;
  r.kind = decision::ActionKind::kPush;
  r.reason = "testing";
  r.target_unit_id = 1;
  r.observation_before = step;
  r.observation_after = step + 1;
  PushPlan plan;
  plan.start_B = {0.75, 0.12, 0.78};
  plan.direction_B = -Eigen::Vector3d::UnitY();
  plan.approach_m = 0.04;
  plan.length_m = 0.05;
  r.push_plan = plan;
  perception::PushEvaluation e;
  e.outcome = perception::PushOutcome::kEvaluated;
  e.translation_m = 0.05;
  e.best_score = 0.97;
  r.push_evaluation = e;
  r.push_ratio = 1.8;
  r.target_after.ratio = 1.8 * (step + 1);
  return r;
}

// Feeds `observations` hand-made observations and the pushes between them.
int feed(EpisodeVideo* video, int observations) {
  const Frame frame = topDownFrame();
  const perception::SceneState scene = oneUnit();
  video->onObservation(0, frame, scene);
  for (int i = 1; i < observations; ++i) {
    video->onObservation(i, frame, scene);
    video->onAction(pushOn(i - 1), ActionTruth{});
  }
  video->finish("incomplete: the test ended it");
  return video->framesWritten();
}

TEST(EpisodeVideo, HasOneFramePerObservationAtTheStatedSize) {
  const fs::path dir = tempDir("frames");
  EpisodeVideoConfig config;
  config.video = dir / "e.mp4";
  config.contact_sheet = contactSheetBeside(config.video);
  const decision::InteractionConfig interaction;
  EpisodeVideo video(config, interaction);
  EXPECT_EQ(feed(&video, 5), 5);

  cv::VideoCapture in(config.video.string(), cv::CAP_FFMPEG);
  ASSERT_TRUE(in.isOpened()) << config.video;
  int frames = 0;
  for (cv::Mat f; in.read(f); ++frames) {
    EXPECT_EQ(f.cols, kStepImageWidthPx);
    EXPECT_EQ(f.rows, kStepImageHeightPx + kStepCaptionHeightPx);
  }
  EXPECT_EQ(frames, 5);

  EXPECT_EQ(config.contact_sheet, dir / "e_steps.png");
  const cv::Mat sheet = cv::imread(config.contact_sheet.string());
  ASSERT_FALSE(sheet.empty());
  // Five tiles in one row of five.
  const int tile_w = static_cast<int>(std::lround(kStepImageWidthPx * config.sheet_scale));
  EXPECT_EQ(sheet.cols, 5 * (tile_w + 4) - 4);
  fs::remove_all(dir);
}

TEST(EpisodeVideo, ContactSheetOfALongEpisodeShowsAnEvenSelection) {
  const fs::path dir = tempDir("sheet");
  EpisodeVideoConfig config;
  config.contact_sheet = dir / "s.png";  // no video: the sheet alone
  config.sheet_max_steps = 4;
  config.sheet_columns = 10;
  const decision::InteractionConfig interaction;
  EpisodeVideo video(config, interaction);
  EXPECT_EQ(feed(&video, 10), 0);
  const cv::Mat sheet = cv::imread(config.contact_sheet.string());
  ASSERT_FALSE(sheet.empty());
  const int tile_w = static_cast<int>(std::lround(kStepImageWidthPx * config.sheet_scale));
  const int tiles = (sheet.cols + 4) / (tile_w + 4);
  // Observations 0, 4, 8 kept at stride 4, and the last (9).
  EXPECT_EQ(tiles, 4);
  EXPECT_EQ(video.sheetObservations(), (std::vector<int>{0, 4, 8, 9}));
  EXPECT_FALSE(fs::exists(dir / "s.mp4"));
  fs::remove_all(dir);
}

TEST(EpisodeVideo, RefusesSettingsOutOfRange) {
  EpisodeVideoConfig config;
  config.frames_per_second = 0;
  EXPECT_THROW(config.validate(), InputError);
  config = {};
  config.sheet_columns = 100;
  EXPECT_THROW(config.validate(), InputError);
  config = {};
  EXPECT_NO_THROW(config.validate());
}

TEST(StepPicture, DrawsThePlanWhereTheCameraSeesIt) {
  const Frame frame = topDownFrame();
  // The camera's optical axis meets the table at the principal point.
  cv::Point2d uv;
  ASSERT_TRUE(projectToImage(frame, Eigen::Vector3d(0.75, 0.06, 0.75), &uv));
  EXPECT_NEAR(uv.x, frame.intrinsics.cx, 1e-9);
  EXPECT_NEAR(uv.y, frame.intrinsics.cy, 1e-9);
  EXPECT_FALSE(projectToImage(frame, Eigen::Vector3d(0.75, 0.06, 2.0), &uv));  // behind the camera

  const decision::InteractionConfig config;
  const cv::Rect crop = workspaceImageRect(frame, config.perception.segmentation);
  EXPECT_EQ(crop & cv::Rect(0, 0, 640, 480), crop);
  EXPECT_GE(crop.width, 16);

  const perception::SceneState scene = oneUnit();
  const decision::ActionRecord push = pushOn(0);
  StepView view;
  view.frame = &frame;
  view.scene = &scene;
  view.ending = "complete";
  const cv::Mat without = drawStep(view, config);
  view.next = &push;
  const cv::Mat with = drawStep(view, config);
  EXPECT_EQ(with.cols, kStepImageWidthPx);
  EXPECT_EQ(with.rows, kStepImageHeightPx + kStepCaptionHeightPx);
  // The plan changes the camera part of the picture (outline and arrow).
  cv::Mat diff;
  cv::absdiff(with(cv::Rect(0, 0, kStepImageWidthPx, kStepImageHeightPx)),
              without(cv::Rect(0, 0, kStepImageWidthPx, kStepImageHeightPx)), diff);
  EXPECT_GT(cv::countNonZero(diff.reshape(1)), 100);
}

TEST(ArrangementPicture, ShowsTheAreaLargeWithEveryItemLabelled) {
  const ScenarioSpec spec = loadScenario(fs::path(SINGULATE_SOURCE_DATA_DIR) / "scenarios" / "single_item.yaml");
  auto scene = Scene::build(spec, spec.seed, ItemLibrary::shipped());
  const ManipulationConfig& m = spec.manipulation;
  std::vector<Eigen::Vector2d> slots;
  for (int r = 0; r < m.arrangement_rows; ++r)
    for (int c = 0; c < m.arrangement_columns; ++c)
      slots.push_back(m.arrangement_origin_B + m.arrangement_spacing_m * Eigen::Vector2d(c, -r));
  // The item, moved onto the first slot.
  ItemState item = scene->world().item(1);
  item.X_BM.translation().head<2>() = slots.front();
  scene->world().setItemPose(1, item.X_BM);
  const cv::Mat unlabelled = drawArrangement(*scene, slots, m.arrangement_spacing_m, {});
  const cv::Mat labelled = drawArrangement(*scene, slots, m.arrangement_spacing_m, {1});
  ItemState away = item;
  away.X_BM.translation() << 3.0, 3.0, 0.0;  // off the table, out of the picture
  scene->world().setItemPose(1, away.X_BM);
  const cv::Mat empty = drawArrangement(*scene, slots, m.arrangement_spacing_m, {});
  EXPECT_EQ(labelled.size(), unlabelled.size());

  // At least 300 px across the slot grid (both ways: the picture spans the grid plus a margin).
  const double scale_px_per_m = labelled.cols / ((m.arrangement_rows + 1) * m.arrangement_spacing_m);
  EXPECT_NEAR(scale_px_per_m, kArrangementPixelsPerMetre, 10);
  EXPECT_GE((m.arrangement_columns - 1) * m.arrangement_spacing_m * scale_px_per_m, 300);
  EXPECT_GE((m.arrangement_rows - 1) * m.arrangement_spacing_m * scale_px_per_m, 150);

  // The label lands on the item: the centre of what the label changed is near the centre of
  // what the item changed.
  auto centreOfChange = [](const cv::Mat& a, const cv::Mat& b) {
    cv::Mat diff, gray;
    cv::absdiff(a, b, diff);
    cv::cvtColor(diff, gray, cv::COLOR_BGR2GRAY);
    const cv::Moments mo = cv::moments(gray > 0, true);
    EXPECT_GT(mo.m00, 50);
    return cv::Point2d(mo.m10 / std::max(1.0, mo.m00), mo.m01 / std::max(1.0, mo.m00));
  };
  const cv::Point2d item_px = centreOfChange(unlabelled, empty);
  const cv::Point2d label_px = centreOfChange(labelled, unlabelled);
  EXPECT_LT(cv::norm(item_px - label_px), 25.0) << item_px << " vs " << label_px;
}

TEST(EpisodeVideo, DoesNotChangeTheEpisode) {
  const ScenarioSpec spec = loadScenario(fs::path(SINGULATE_SOURCE_DATA_DIR) / "scenarios" / "single_item.yaml");
  const decision::InteractionConfig config = decision::loadInteractionConfig("", {"max_actions=4"});
  const fs::path dir = tempDir("episode");
  EpisodeOptions plain;
  plain.progress = false;
  plain.out_dir = dir / "plain";
  fs::create_directories(plain.out_dir);
  EpisodeOptions filmed = plain;
  filmed.out_dir = dir / "filmed";
  fs::create_directories(filmed.out_dir);
  filmed.video.video = dir / "filmed.mp4";
  filmed.video.contact_sheet = dir / "filmed_steps.png";
  const EpisodeRun a = runEpisode(spec, spec.seed, config, plain);
  const EpisodeRun b = runEpisode(spec, spec.seed, config, filmed);
  EXPECT_EQ(a.video_frames, 0);
  EXPECT_EQ(b.video_frames, b.result.observations);
  EXPECT_GE(b.result.observations, 2);
  for (const char* name : {"episode.jsonl", "summary.json", "arrangement.png"}) {
    EXPECT_EQ(testing::readFileBytes(plain.out_dir / name), testing::readFileBytes(filmed.out_dir / name)) << name;
  }
  cv::VideoCapture in(filmed.video.video.string(), cv::CAP_FFMPEG);
  EXPECT_EQ(static_cast<int>(in.get(cv::CAP_PROP_FRAME_COUNT)), b.result.observations);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace singulate::sim
