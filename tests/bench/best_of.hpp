// The timing of the benchmarks: the best of a few rounds, the one least disturbed by the
// machine's noise (docs/performance.md).
#pragma once

#include <algorithm>
#include <chrono>
#include <functional>

namespace gs::bench {

/// Best time of `rounds` calls of f, in seconds.
inline double best_of(int rounds, const std::function<void()>& f) {
  double best = 1e300;
  for (int r = 0; r < rounds; ++r) {
    const auto start = std::chrono::steady_clock::now();
    f();
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  return best;
}

}  // namespace gs::bench
