// Tests for tools/singulate/batch_progress: how durations read.
#include "tools/singulate/batch_progress.h"

#include <gtest/gtest.h>

#include <limits>

namespace singulate::cli {
namespace {

TEST(BatchProgress, DurationsReadInTheirLargestUnits) {
  EXPECT_EQ(formatDuration(12.4), "12 s");
  EXPECT_EQ(formatDuration(185), "3 min 05 s");
  EXPECT_EQ(formatDuration(3720), "1 h 02 min");
  EXPECT_EQ(formatDuration(-1), "?");
  EXPECT_EQ(formatDuration(std::numeric_limits<double>::infinity()), "?");
}

}  // namespace
}  // namespace singulate::cli
