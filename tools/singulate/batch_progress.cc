#include "tools/singulate/batch_progress.h"

#include <cmath>

namespace singulate::cli {

std::string formatDuration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const long t = std::lround(s);
  if (t >= 3600) return fmt::format("{} h {:02d} min", t / 3600, static_cast<int>(t % 3600 / 60));
  if (t >= 60) return fmt::format("{} min {:02d} s", t / 60, static_cast<int>(t % 60));
  return fmt::format("{} s", t);
}

}  // namespace singulate::cli
