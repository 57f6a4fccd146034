#pragma once
// The video flags shared by `singulate run` and `singulate replay`: --video (replay:
// --out), --contact-sheet, --video-fps, and the check that nothing the user has is
// overwritten without --force.

#include <CLI/CLI.hpp>
#include <string>

#include "sim/episode/episode_video.h"

namespace singulate::cli {

struct VideoFlags {
  std::string video;          ///< .mp4 path; empty: none
  std::string contact_sheet;  ///< .png path; empty: beside the video (name_steps.png)
  double fps = 2.0;
};

/// Adds --contact-sheet and --video-fps (the caller adds the video path's own flag).
void addVideoFlags(CLI::App* cmd, VideoFlags* flags);

/// The episode video config of the flags. Throws InputError (exit 2) for a video path
/// that does not end in .mp4, a sheet that does not end in .png, a missing folder, or a
/// file that exists when `force` is false.
sim::EpisodeVideoConfig videoConfig(const VideoFlags& flags, const std::string& video_flag, bool force);

}  // namespace singulate::cli
