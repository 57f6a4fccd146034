#include "tools/singulate/video_options.h"

#include <filesystem>

#include "common/error.h"

namespace singulate::cli {
namespace fs = std::filesystem;

void addVideoFlags(CLI::App* cmd, VideoFlags* flags) {
  cmd->add_option("--contact-sheet", flags->contact_sheet,
                  "contact sheet PNG of the same steps (default: beside the video, NAME_steps.png)");
  cmd->add_option("--video-fps", flags->fps, "observations per second of video, in [0.2, 30] (default 2)");
}

namespace {

void checkOutputFile(const fs::path& path, const std::string& flag, const std::string& extension, bool force) {
  if (path.extension() != extension) {
    throw InputError("<cli>", flag, "must end in " + extension + ", got '" + path.string() + "'");
  }
  std::error_code ec;
  const fs::path folder = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  if (!fs::is_directory(folder, ec)) throw InputError(path.string(), flag, "its folder does not exist");
  if (fs::is_directory(path, ec)) throw InputError(path.string(), flag, "is a folder");
  if (fs::exists(path, ec) && !force) throw InputError(path.string(), flag, "exists; pass --force to replace it");
}

}  // namespace

sim::EpisodeVideoConfig videoConfig(const VideoFlags& flags, const std::string& video_flag, bool force) {
  sim::EpisodeVideoConfig config;
  config.frames_per_second = flags.fps;
  config.validate();
  if (flags.video.empty()) {
    if (!flags.contact_sheet.empty()) throw InputError("<cli>", "--contact-sheet", "needs " + video_flag);
    return config;
  }
  config.video = flags.video;
  config.contact_sheet =
      flags.contact_sheet.empty() ? sim::contactSheetBeside(config.video) : fs::path(flags.contact_sheet);
  checkOutputFile(config.video, video_flag, ".mp4", force);
  checkOutputFile(config.contact_sheet, "--contact-sheet", ".png", force);
  return config;
}

}  // namespace singulate::cli
