#pragma once
// Progress of a batch on stderr: a redrawn bar on a terminal, a plain line per finished
// episode (and every ~10 s) otherwise, with the rate and the time left.

#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>

#include "metrics/batch_results.h"

namespace singulate::cli {

/// "1 h 02 min", "3 min 05 s", "12 s"; "?" for a negative or non-finite time.
std::string formatDuration(double s);

/// A batch's progress: `total` episodes, `skipped` of them done before (resume).
class BatchProgress {
 public:
  BatchProgress(std::string prefix, int total, int skipped)
      : prefix_(std::move(prefix)),
        total_(total),
        skipped_(skipped),
        tty_(::isatty(STDERR_FILENO) == 1),
        start_(std::chrono::steady_clock::now()),
        last_print_(start_) {}

  void finished(const metrics::EpisodeResultLine& line) {
    ++(line.failed ? failed_ : done_);
    if (tty_) {
      draw();
    } else {
      // One line per finished episode (episodes take seconds to minutes).
      std::fprintf(stderr, "[%s] %s/%s/%04d %s in %.1f s%s%s | %s\n", prefix_.c_str(), line.key.scenario.c_str(),
                   line.key.strategy.c_str(), line.key.episode, line.failed ? "FAILED" : "done", line.wall_s,
                   line.failed ? ": " : "", line.failed ? line.failure.c_str() : "", status().c_str());
      last_print_ = std::chrono::steady_clock::now();
    }
  }
  /// Called often: redraws the bar twice a second, or a plain line every ~10 s.
  void tick(int running) {
    running_ = running;
    const auto now = std::chrono::steady_clock::now();
    if (tty_ && now - last_print_ > std::chrono::milliseconds(500)) {
      draw();
    } else if (!tty_ && now - last_print_ > std::chrono::seconds(10)) {
      std::fprintf(stderr, "[%s] %d running | %s\n", prefix_.c_str(), running, status().c_str());
      last_print_ = now;
    }
  }
  void end() {
    if (tty_ && drawn_) std::fputc('\n', stderr);
  }

 private:
  std::string status() const {
    const int finished = done_ + failed_;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double rate_per_h = elapsed > 0 ? 3600.0 * finished / elapsed : 0.0;
    const int left = total_ - skipped_ - finished;
    const std::string eta = finished > 0 ? formatDuration(left * elapsed / finished) : "?";
    return fmt::format("{}/{} finished ({} failed{}), {:.1f} episodes/h, ETA {}", skipped_ + finished, total_, failed_,
                       skipped_ > 0 ? fmt::format(", {} from before", skipped_) : "", rate_per_h, eta);
  }
  void draw() {
    const int finished = skipped_ + done_ + failed_;
    const int width = 24;
    const int filled = total_ > 0 ? width * finished / total_ : width;
    const std::string bar = std::string(filled, '#') + std::string(width - filled, '.');
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    std::fprintf(stderr, "\r\033[K[%s] [%s] %s | %d running, %s elapsed", prefix_.c_str(), bar.c_str(),
                 status().c_str(), running_, formatDuration(elapsed).c_str());
    std::fflush(stderr);
    drawn_ = true;
    last_print_ = std::chrono::steady_clock::now();
  }

  std::string prefix_;
  int total_, skipped_;
  bool tty_;
  std::chrono::steady_clock::time_point start_, last_print_;
  int done_ = 0, failed_ = 0;
  int running_ = 0;
  bool drawn_ = false;
};

}  // namespace singulate::cli
