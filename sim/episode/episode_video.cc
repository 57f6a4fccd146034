#include "sim/episode/episode_video.h"

#include <fmt/format.h>

#include <algorithm>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/error.h"

namespace singulate::sim {

void EpisodeVideoConfig::validate() const {
  Problems problems;
  problems.checkRange(frames_per_second, 0.2, 30.0, "<cli>", "--video-fps");
  problems.checkRange(sheet_columns, 1, 20, "<video>", "sheet_columns");
  problems.checkRange(sheet_scale, 0.1, 1.0, "<video>", "sheet_scale");
  problems.checkRange(sheet_max_steps, 4, 1000, "<video>", "sheet_max_steps");
  problems.throwIfAny();
}

std::filesystem::path contactSheetBeside(const std::filesystem::path& video) {
  std::filesystem::path sheet = video;
  sheet.replace_filename(video.stem().string() + "_steps.png");
  return sheet;
}

EpisodeVideo::EpisodeVideo(const EpisodeVideoConfig& video, const decision::InteractionConfig& config)
    : video_(video), config_(config), size_(kStepImageWidthPx, kStepImageHeightPx + kStepCaptionHeightPx) {
  video_.validate();
  if (video_.video.empty()) return;
  // Opened now, so that a video that cannot be written stops the episode before it starts.
  // H.264 plays in browsers; MPEG-4 part 2 is the fallback every FFmpeg build has.
  for (const char* codec : {"avc1", "mp4v"}) {
    const int fourcc = cv::VideoWriter::fourcc(codec[0], codec[1], codec[2], codec[3]);
    if (writer_.open(video_.video.string(), cv::CAP_FFMPEG, fourcc, video_.frames_per_second, size_, true)) break;
  }
  if (!writer_.isOpened()) {
    throw InputError(video_.video.string(), "video",
                     "OpenCV cannot write an MP4 video here (its FFmpeg backend is missing, or the folder is "
                     "not writable)");
  }
}

void EpisodeVideo::onObservation(int index, const Frame& frame, const perception::SceneState& scene) {
  Observation& slot = current_.index < 0 ? current_ : latest_;
  slot.index = index;
  slot.frame = frame;
  slot.scene = scene;
}

StepView EpisodeVideo::currentView() const {
  StepView view;
  view.observation = current_.index;
  view.frame = &current_.frame;
  view.scene = &current_.scene;
  view.last = last_ ? &*last_ : nullptr;
  view.last_truth = last_truth_ ? &*last_truth_ : nullptr;
  view.counted_so_far = counted_;
  return view;
}

void EpisodeVideo::onAction(const decision::ActionRecord& record, const ActionTruth& truth) {
  StepView view = currentView();
  view.next = &record;
  if (current_.index >= 0) writeStep(view);
  last_ = record;
  last_truth_ = truth;
  if (record.counted) ++counted_;
  current_ = std::move(latest_);
  latest_ = Observation{};
}

void EpisodeVideo::finish(const std::string& ending) {
  if (current_.index >= 0) {
    StepView view = currentView();
    view.ending = ending;
    writeStep(view, /*last=*/true);
  }
  if (writer_.isOpened()) writer_.release();
  if (!video_.contact_sheet.empty()) writeSheet();
}

void EpisodeVideo::writeStep(const StepView& view, bool last) {
  const cv::Mat image = drawStepImage(view, config_);  // once, for the video and the sheet
  if (!video_.video.empty()) {
    const cv::Mat picture = drawStep(view, config_, image);
    if (picture.size() != size_) {
      throw InputError(video_.video.string(), "video",
                       fmt::format("observation {} is {}x{} px, the video is {}x{}", view.observation, picture.cols,
                                   picture.rows, size_.width, size_.height));
    }
    writer_.write(picture);
    ++frames_written_;
  }
  const bool kept = view.observation % thumbnail_stride_ == 0;
  if (video_.contact_sheet.empty() || !(kept || last)) return;
  const Thumbnail thumbnail{view.observation, drawStepThumbnail(view, config_, image, video_.sheet_scale)};
  if (kept) {
    thumbnails_.push_back(thumbnail);
    // Too many: keep every other one (by observation index) and take half as many from now on.
    if (static_cast<int>(thumbnails_.size()) >= video_.sheet_max_steps) {
      thumbnail_stride_ *= 2;
      thumbnails_.erase(std::remove_if(thumbnails_.begin(), thumbnails_.end(),
                                       [&](const Thumbnail& t) { return t.observation % thumbnail_stride_ != 0; }),
                        thumbnails_.end());
    }
  }
  // The last observation is always shown, kept or not.
  if (last && (thumbnails_.empty() || thumbnails_.back().observation != view.observation)) final_thumbnail_ = thumbnail;
}

std::vector<int> EpisodeVideo::sheetObservations() const {
  std::vector<int> shown;
  for (const Thumbnail& t : thumbnails_) shown.push_back(t.observation);
  if (final_thumbnail_) shown.push_back(final_thumbnail_->observation);
  return shown;
}

void EpisodeVideo::writeSheet() const {
  std::vector<const Thumbnail*> tiles;
  for (const Thumbnail& t : thumbnails_) tiles.push_back(&t);
  if (final_thumbnail_) tiles.push_back(&*final_thumbnail_);
  if (tiles.empty()) return;
  const cv::Size tile = tiles.front()->image.size();
  const int columns = std::min<int>(video_.sheet_columns, static_cast<int>(tiles.size()));
  const int rows = (static_cast<int>(tiles.size()) + columns - 1) / columns;
  constexpr int kGapPx = 4, kHeaderPx = 28;
  cv::Mat sheet(kHeaderPx + rows * (tile.height + kGapPx), columns * (tile.width + kGapPx) - kGapPx, CV_8UC3,
                cv::Scalar(16, 16, 16));
  const std::string header = thumbnail_stride_ == 1
                                 ? fmt::format("{} episode, {} observations", config_.strategy, tiles.size())
                                 : fmt::format("{} episode: one observation in {} and the last ({} shown)",
                                               config_.strategy, thumbnail_stride_, tiles.size());
  cv::putText(sheet, header, {6, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(235, 235, 235), 1, cv::LINE_AA);
  for (std::size_t i = 0; i < tiles.size(); ++i) {
    const int r = static_cast<int>(i) / columns, c = static_cast<int>(i) % columns;
    const cv::Rect at(c * (tile.width + kGapPx), kHeaderPx + r * (tile.height + kGapPx), tile.width, tile.height);
    if (tiles[i]->image.size() == tile) tiles[i]->image.copyTo(sheet(at));
  }
  if (!cv::imwrite(video_.contact_sheet.string(), sheet)) {
    throw InputError(video_.contact_sheet.string(), "contact sheet", "cannot write the contact sheet");
  }
}

}  // namespace singulate::sim
