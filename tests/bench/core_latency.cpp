// How long a cache line takes to go from one core to the other and back: the price of every
// barrier and of every line one thread writes and another reads in the same step. The
// simulator benchmark prints it beside the 2-thread figures, which depend on it
// (docs/performance.md). Two threads on cores 0 and 1 take turns writing one shared counter.
#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <thread>

namespace {

alignas(64) std::atomic<long> turn{0};

bool pin(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  return pthread_setaffinity_np(pthread_self(), sizeof set, &set) == 0;
}

/// Mean round trip over `rounds` exchanges, in nanoseconds.
double round_trip(long rounds) {
  turn.store(0);
  std::thread partner([rounds] {
    pin(1);
    for (long r = 0; r < rounds; ++r) {
      while (turn.load(std::memory_order_acquire) != 2 * r + 1) {}
      turn.store(2 * r + 2, std::memory_order_release);
    }
  });
  const auto start = std::chrono::steady_clock::now();
  for (long r = 0; r < rounds; ++r) {
    turn.store(2 * r + 1, std::memory_order_release);
    while (turn.load(std::memory_order_acquire) != 2 * r + 2) {}
  }
  const auto stop = std::chrono::steady_clock::now();
  partner.join();
  return std::chrono::duration<double, std::nano>(stop - start).count() / static_cast<double>(rounds);
}

}  // namespace

int main() {
  if (std::thread::hardware_concurrency() < 2 || !pin(0)) {
    std::printf("core latency: fewer than 2 cores\n");
    return 0;
  }
  double best = 1e300;
  for (int trial = 0; trial < 5; ++trial) best = std::min(best, round_trip(100000));
  std::printf("cache-line round trip between cores 0 and 1: %.0f ns (best of 5 x 1e5)\n", best);
  return 0;
}
