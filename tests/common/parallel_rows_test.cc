// Tests for common/parallel_rows: every row once, on any number of threads.
#include "common/parallel_rows.h"

#include <gtest/gtest.h>

#include <atomic>
#include <vector>

namespace singulate {
namespace {

TEST(ParallelRows, EveryRowIsVisitedOnceInContiguousBandsForAnyThreadCount) {
  for (int rows : {0, 1, 7, 480}) {
    for (int threads : {0, 1, 2, 3, 5, 1000}) {
      std::vector<std::atomic<int>> visits(static_cast<std::size_t>(rows));
      std::atomic<int> bands{0};
      parallelRows(rows, threads, [&](int v0, int v1) {
        ASSERT_LE(0, v0);
        ASSERT_LE(v0, v1);
        ASSERT_LE(v1, rows);
        ++bands;
        for (int v = v0; v < v1; ++v) ++visits[static_cast<std::size_t>(v)];
      });
      for (int v = 0; v < rows; ++v) EXPECT_EQ(visits[static_cast<std::size_t>(v)], 1) << rows << " " << threads;
      EXPECT_LE(bands.load(), std::max(1, std::min(rows, std::max(1, threads))));
    }
  }
}

}  // namespace
}  // namespace singulate
