#pragma once
// An episode's video and contact sheet: one picture per observation (step_picture.h),
// written as the episode runs. The video goes through OpenCV's VideoWriter (its FFmpeg
// backend: H.264 when the encoder is there, else MPEG-4 part 2); the contact sheet is
// a PNG grid of the same steps, small.
//
// Observation i's picture shows the action planned on it, so it is written when that
// action's record arrives (or at the end, for the last observation). The episode's
// callbacks come as observation 0, observation 1, action 0, observation 2, action 1, ...:
// an action's record is final only after the observation that followed it.

#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>
#include <optional>
#include <string>
#include <vector>

#include "sim/episode/step_picture.h"

namespace singulate::sim {

struct EpisodeVideoConfig {
  std::filesystem::path video;          ///< .mp4 to write; empty: no video
  std::filesystem::path contact_sheet;  ///< .png to write; empty: no sheet
  double frames_per_second = 2.0;       ///< observations per second of video, in [0.2, 30]
  int sheet_columns = 5;                ///< in [1, 20]
  double sheet_scale = 0.4;             ///< thumbnail size relative to the step picture's image, in [0.1, 1]
  /// The sheet shows at most this many steps, evenly spread over the episode, the last
  /// one always included; in [4, 1000]. Bounds the sheet's memory and size.
  int sheet_max_steps = 120;

  /// Throws InputError naming the option (file "<cli>") for a value out of range.
  void validate() const;
};

/// The default contact sheet beside a video: "name.mp4" -> "name_steps.png".
std::filesystem::path contactSheetBeside(const std::filesystem::path& video);

class EpisodeVideo {
 public:
  /// `config` (the episode's interaction config) says the strategy and threshold; it
  /// must outlive the object. Opens the video file; throws InputError when it cannot.
  EpisodeVideo(const EpisodeVideoConfig& video, const decision::InteractionConfig& config);

  void onObservation(int index, const Frame& frame, const perception::SceneState& scene);
  void onAction(const decision::ActionRecord& record, const ActionTruth& truth);
  /// Writes the last observation's picture with `ending`, closes the video and writes
  /// the sheet. Throws InputError (file: the output) when a file cannot be written.
  void finish(const std::string& ending);

  int framesWritten() const { return frames_written_; }
  /// The observations the contact sheet shows, in order (after finish()).
  std::vector<int> sheetObservations() const;

 private:
  struct Observation {
    int index = -1;
    Frame frame;
    perception::SceneState scene;
  };
  struct Thumbnail {
    int observation = 0;
    cv::Mat image;
  };
  StepView currentView() const;  // current_ with the last action, no next one
  void writeStep(const StepView& view, bool last = false);  // last: the episode's final observation
  void writeSheet() const;

  EpisodeVideoConfig video_;
  const decision::InteractionConfig& config_;
  cv::VideoWriter writer_;
  cv::Size size_;
  Observation current_;                         // the observation the next action is planned on
  Observation latest_;                          // the one after it, once it came
  std::optional<decision::ActionRecord> last_;  // the action that ended in current_
  std::optional<ActionTruth> last_truth_;
  int counted_ = 0;
  int frames_written_ = 0;
  std::vector<Thumbnail> thumbnails_;
  int thumbnail_stride_ = 1;
  std::optional<Thumbnail> final_thumbnail_;
};

}  // namespace singulate::sim
