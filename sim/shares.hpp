// How the threads of a run share its grain blocks (Simulation::advance).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace gs::sim {

/// New shares of the blocks from the threads' busy times over the last interval: thread u has
/// blocks [bound[u], bound[u + 1]) and was busy for busy[stride u] seconds. Each thread gets
/// blocks in proportion to how many it got through per second, so that all would have finished
/// at once. The cores of a virtual machine can differ in speed by a quarter or more, and the
/// blocks of a step differ in cost, so this is measured, not assumed. Nothing moves while the
/// busy times agree within 10 %: at N = 1000 a block is an eighth of the work, and a finer aim
/// would shift it back and forth. Every thread keeps at least one block.
inline void balance_shares(std::vector<std::size_t>& bound, const std::vector<double>& busy,
                           std::size_t stride = 1) {
  const std::size_t threads = bound.size() - 1, blocks = bound.back();
  if (threads < 2 || blocks < threads) return;
  double fastest = 0.0, slowest = 0.0, rate_sum = 0.0;
  std::vector<double> rate(threads);
  for (std::size_t u = 0; u < threads; ++u) {
    const double time = busy[stride * u];
    if (!(time > 0)) return;  // no measurement (a clock too coarse)
    fastest = u == 0 ? time : std::min(fastest, time);
    slowest = std::max(slowest, time);
    rate[u] = static_cast<double>(bound[u + 1] - bound[u]) / time;
    rate_sum += rate[u];
  }
  if (!(slowest > 1.1 * fastest)) return;
  double before = 0.0;
  for (std::size_t u = 1; u < threads; ++u) {
    before += rate[u - 1];
    const auto aim = static_cast<std::size_t>(std::llround(static_cast<double>(blocks) * before / rate_sum));
    bound[u] = std::clamp(aim, bound[u - 1] + 1, blocks - (threads - u));
  }
}

}  // namespace gs::sim
