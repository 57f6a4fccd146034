// `singulate segment` prints a frame's spatial units; `singulate evaluate-push` evaluates
// one push from a before and an after frame (paper Sec. V).
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <optional>

#include "common/paths.h"
#include "common/random.h"
#include "frame/frame_io.h"
#include "perception/overlay.h"
#include "perception/perception_config.h"
#include "perception/perception_json.h"
#include "tools/singulate/commands.h"

namespace singulate::cli {
namespace {

namespace fs = std::filesystem;
using namespace singulate::perception;

// Independent random streams per step, all from the one --seed.
constexpr std::uint64_t kStreamSegmentBefore = 1;
constexpr std::uint64_t kStreamSegmentAfter = 2;
constexpr std::uint64_t kStreamEvaluate = 3;

struct SegmentOptions {
  std::string frame;
  std::string out;
  std::string config;
  std::uint64_t seed = 0;
  bool force = false;
};

struct EvaluateOptions {
  std::string before;
  std::string after;
  int target = 0;
  std::string model;
  std::string config;
  std::string out;
  std::uint64_t seed = 0;
  std::vector<double> push_shift_m;  ///< the push's expected motion of the target on the table (x, y), or empty
  bool force = false;
};

PerceptionConfig loadConfig(const std::string& path) {
  return path.empty() ? PerceptionConfig{} : loadPerceptionConfig(path);
}

void writePng(const fs::path& path, const cv::Mat& image) {
  if (!cv::imwrite(path.string(), image)) throw InputError(path.string(), "", "cannot write image");
}

// segmentScene of the frame read from `folder`; its input errors name "<frame>", which
// becomes the folder so that the message says which frame was refused.
SegmentationResult segmentFrameFolder(const Frame& frame, const std::string& folder, const SegmentationConfig& config,
                                      RandomGenerator& rng) {
  try {
    return segmentScene(frame, config, rng);
  } catch (const InputError& e) {
    std::vector<Problem> problems = e.problems();
    for (Problem& p : problems) {
      if (p.file == "<frame>") p.file = folder;
    }
    throw InputError(std::move(problems));
  }
}

int runSegment(const SegmentOptions& o) {
  const PerceptionConfig config = loadConfig(o.config);
  // Check the output folder before the work, not after.
  if (!o.out.empty()) prepareOutputDir(o.out, o.force);
  const Frame frame = readFrame(o.frame);
  RandomGenerator rng(deriveSeed(o.seed, kStreamSegmentBefore));
  const SegmentationResult result = segmentFrameFolder(frame, o.frame, config.segmentation, rng);
  nlohmann::ordered_json out = toJson(result);
  out["frame"] = o.frame;
  out["seed"] = o.seed;
  if (!o.out.empty()) {
    const fs::path overlay = fs::path(o.out) / "units.png";
    writePng(overlay, drawUnits(frame, result.scene));
    out["overlay"] = overlay.string();
  }
  std::printf("%s\n", out.dump(2).c_str());
  return 0;
}

int runEvaluate(const EvaluateOptions& o) {
  const PerceptionConfig config = loadConfig(o.config);
  const std::string model_path = !o.model.empty()                      ? o.model
                                 : !config.likelihood_model.empty() ? config.likelihood_model
                                                                    : dataPath("assets/models/likelihood_trained.yaml").string();
  const LikelihoodModel model = LikelihoodModel::load(model_path);
  if (!o.out.empty()) prepareOutputDir(o.out, o.force);
  const Frame before = readFrame(o.before), after = readFrame(o.after);

  // Segment both frames; without a table in either there is nothing to evaluate.
  RandomGenerator rng_before(deriveSeed(o.seed, kStreamSegmentBefore));
  RandomGenerator rng_after(deriveSeed(o.seed, kStreamSegmentAfter));
  const SegmentationResult seg_before = segmentFrameFolder(before, o.before, config.segmentation, rng_before);
  const SegmentationResult seg_after = segmentFrameFolder(after, o.after, config.segmentation, rng_after);
  nlohmann::ordered_json out;
  out["before"] = o.before;
  out["after"] = o.after;
  out["seed"] = o.seed;
  out["model"] = model_path;
  out["before_units"] = seg_before.scene.units.size();
  out["after_units"] = seg_after.scene.units.size();
  for (const auto* seg : {&seg_before, &seg_after}) {
    if (seg->status != SegmentationStatus::kOk) {
      out["outcome"] = "segmentation_failed";
      out["reason"] = (seg == &seg_before ? "before frame: " : "after frame: ") + seg->reason;
      std::printf("%s\n", out.dump(2).c_str());
      return 0;
    }
  }

  RandomGenerator rng(deriveSeed(o.seed, kStreamEvaluate));
  const Eigen::Vector2d push_shift_B =
      o.push_shift_m.size() == 2 ? Eigen::Vector2d(o.push_shift_m[0], o.push_shift_m[1]) : Eigen::Vector2d::Zero();
  const PushEvaluation e = evaluatePush(before, seg_before.scene, after, seg_after.scene, o.target,
                                        config.push_evaluation, model, rng, push_shift_B);
  const nlohmann::ordered_json evaluation = toJson(e);
  for (const auto& [key, value] : evaluation.items()) out[key] = value;
  if (!o.out.empty()) {
    const fs::path picture = fs::path(o.out) / "correspondences.png";
    writePng(picture, drawCorrespondences(before, after, seg_before.scene, seg_after.scene, e,
                                          config.push_evaluation.ransac.inlier_threshold));
    writePng(fs::path(o.out) / "units_before.png", drawUnits(before, seg_before.scene));
    writePng(fs::path(o.out) / "units_after.png", drawUnits(after, seg_after.scene));
    out["picture"] = picture.string();
  }
  std::printf("%s\n", out.dump(2).c_str());
  return 0;
}

}  // namespace

void addPerceptionCommands(CLI::App& app, Run* run) {
  auto seg = std::make_shared<SegmentOptions>();
  CLI::App* segment = app.add_subcommand("segment", "Segment a frame into spatial units; print them as JSON");
  segment->add_option("--frame", seg->frame, "frame folder (rgb.png, depth.png, camera.yaml)")->required();
  segment->add_option("--out", seg->out, "folder for units.png, an overlay of the units on the RGB image")
      ->check(nonEmptyPath());
  segment->add_option("--config", seg->config, "perception config YAML (default: built-in defaults)")
      ->check(CLI::ExistingFile);
  segment->add_option("--seed", seg->seed, "seed of the table-plane RANSAC (default 0)")->check(seedCheck());
  segment->add_flag("--force", seg->force, "write into a non-empty --out folder");
  segment->callback([run, seg] { *run = [seg] { return runSegment(*seg); }; });

  auto ev = std::make_shared<EvaluateOptions>();
  CLI::App* evaluate = app.add_subcommand("evaluate-push", "Evaluate one push from before/after frames; print JSON");
  evaluate->add_option("--before", ev->before, "frame folder before the push")->required();
  evaluate->add_option("--after", ev->after, "frame folder after the push")->required();
  evaluate->add_option("--target", ev->target, "id of the pushed unit in the before frame (see `segment`)")
      ->required();
  evaluate->add_option("--model", ev->model, "likelihood model YAML (default: assets/models/likelihood_trained.yaml)")
      ->check(CLI::ExistingFile);
  evaluate->add_option("--config", ev->config, "perception config YAML (default: built-in defaults)")
      ->check(CLI::ExistingFile);
  evaluate->add_option("--out", ev->out, "folder for correspondences.png and the unit overlays")->check(nonEmptyPath());
  evaluate->add_option("--seed", ev->seed, "seed of all random choices (default 0)")->check(seedCheck());
  evaluate
      ->add_option("--push-shift", ev->push_shift_m,
                   "where the push was to move the target on the table, X Y in m in the base frame (direction times "
                   "length; default: unknown), used to follow it among moved neighbours")
      ->expected(2)
      ->check(CLI::Range(-0.5, 0.5));
  evaluate->add_flag("--force", ev->force, "write into a non-empty --out folder");
  evaluate->callback([run, ev] { *run = [ev] { return runEvaluate(*ev); }; });
}

}  // namespace singulate::cli
