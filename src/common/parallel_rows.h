#pragma once
// Row-parallel loops over an image: contiguous bands of rows, one per thread.

#include <algorithm>
#include <thread>
#include <vector>

namespace singulate {

/// Runs body(v_begin, v_end) over contiguous bands of [0, rows) on up to `threads`
/// threads (the caller's thread among them). Bands never share output rows.
template <typename Body>
void parallelRows(int rows, int threads, const Body& body) {
  threads = std::clamp(threads, 1, std::max(1, rows));
  if (threads == 1) {
    body(0, rows);
    return;
  }
  std::vector<std::thread> workers;
  const int band = (rows + threads - 1) / threads;
  for (int t = 1; t < threads; ++t) {
    const int v0 = t * band, v1 = std::min(rows, v0 + band);
    if (v0 < v1) workers.emplace_back([&body, v0, v1] { body(v0, v1); });
  }
  body(0, std::min(rows, band));
  for (std::thread& worker : workers) worker.join();
}

}  // namespace singulate
