// How long a cache line takes to go from one core to the other and back: the price of every
// barrier and of every line one thread writes and another reads in the same step. The
// simulator benchmark prints it beside the 2-thread figures, which depend on it
// (docs/performance.md). Two threads on cores 0 and 1 take turns writing one shared counter.
//
// Then the least a step of one simulation shared by the two cores pays for the sharing alone,
// with no work at all: each thread writes `lines` cache lines (its grains along the share
// boundaries), both pass a barrier, each reads the other's lines (all at once, as the engine
// does), and the step ends with further barriers. Any decomposition must move the boundary
// grains' state every step and synchronise at least once; the engine today passes three
// barriers a step. Subtracted from the 1.8x budget (T1/1.8 - T1/2) it bounds the speed-up.
// Last, the same sharing around a step of private work, and the speed-up it leaves.
#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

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

/// Two threads meeting at a spinning counter (sense by generation).
struct SpinBarrier {
  alignas(64) std::atomic<int> arrived{0};
  alignas(64) std::atomic<unsigned> generation{0};
  void wait() {
    const unsigned g = generation.load(std::memory_order_acquire);
    if (arrived.fetch_add(1, std::memory_order_acq_rel) == 1) {
      arrived.store(0, std::memory_order_relaxed);
      generation.store(g + 1, std::memory_order_release);
      return;
    }
    while (generation.load(std::memory_order_acquire) == g) {}
  }
};

struct alignas(64) Line {
  long value[8];
};

/// A thread's private work in a step: a sweep over an array no other thread touches.
double sweep(std::vector<double>& a, double x) {
  double s = 0.0;
  for (double& v : a) {
    v = v * 0.999 + x;
    s += v * v;
  }
  return s;
}

/// Mean time of one shared step, in nanoseconds: sweep `work` / 2 private doubles, write
/// `lines` own lines, barrier, read the partner's `lines` lines, then `barriers - 1` more
/// barriers.
double shared_step(int lines, int barriers, long rounds, int work = 0) {
  // Two buffers a side, used in turn: with one barrier a step, a thread may write its next
  // step's lines while its partner still reads this step's.
  std::vector<Line> side[2][2];
  for (auto& s : side)
    for (auto& buffer : s) buffer.resize(static_cast<std::size_t>(lines));
  std::vector<double> data[2];
  for (auto& d : data) d.assign(static_cast<std::size_t>(work) / 2, 1.0);
  SpinBarrier barrier;
  std::atomic<long> sink{0};
  std::atomic<double> spent{0.0};
  auto run = [&](int me) {
    long seen = 0;
    double swept = 0.0;
    for (long r = 0; r < rounds; ++r) {
      if (work > 0) swept += sweep(data[me], static_cast<double>(r));
      for (Line& l : side[me][r & 1]) l.value[0] = r;
      barrier.wait();
      for (const Line& l : side[1 - me][r & 1]) seen += l.value[0];
      for (int b = 1; b < barriers; ++b) barrier.wait();
    }
    sink += seen;
    spent = spent + swept;
  };
  std::thread partner([&] {
    pin(1);
    run(1);
  });
  const auto start = std::chrono::steady_clock::now();
  run(0);
  partner.join();
  const auto stop = std::chrono::steady_clock::now();
  // Every read saw the partner's value of its round: the lines really moved.
  if (sink.load() != 2L * lines * (rounds * (rounds - 1) / 2)) std::printf("shared step: wrong sum\n");
  return std::chrono::duration<double, std::nano>(stop - start).count() / static_cast<double>(rounds);
}

/// The work of a shared step (`work` doubles) done by one thread alone, in nanoseconds a step.
double alone_step(int work, long rounds) {
  std::vector<double> data(static_cast<std::size_t>(work) / 2, 1.0), other = data;
  double swept = 0.0;
  const auto start = std::chrono::steady_clock::now();
  for (long r = 0; r < rounds; ++r)
    swept += sweep(data, static_cast<double>(r)) + sweep(other, static_cast<double>(r));
  const auto stop = std::chrono::steady_clock::now();
  if (!(swept > 0)) std::printf("alone step: wrong sum\n");
  return std::chrono::duration<double, std::nano>(stop - start).count() / static_cast<double>(rounds);
}

}  // namespace

int main(int argc, char** argv) {
  // --round-trip: the first figure only (the benchmark takes it again before each size: on
  // this kind of machine it changes from minute to minute).
  const bool round_trip_only = argc > 1 && std::string(argv[1]) == "--round-trip";
  if (std::thread::hardware_concurrency() < 2 || !pin(0)) {
    std::printf("core latency: fewer than 2 cores\n");
    return 0;
  }
  double best = 1e300;
  for (int trial = 0; trial < 5; ++trial) best = std::min(best, round_trip(100000));
  std::printf("cache-line round trip between cores 0 and 1: %.0f ns (best of 5 x 1e5)\n", best);
  if (round_trip_only) return 0;
  std::printf("a shared step with no work, best of 5 x 2e4 (us): lines each way, 1 barrier, 3 barriers\n");
  for (int lines : {64, 128, 256, 512}) {
    double one = 1e300, three = 1e300;
    for (int trial = 0; trial < 5; ++trial) {
      one = std::min(one, shared_step(lines, 1, 20000));
      three = std::min(three, shared_step(lines, 3, 20000));
    }
    std::printf("  %4d  %6.2f  %6.2f\n", lines, one / 1000.0, three / 1000.0);
  }
  // The same sharing around real work: what this machine allows a 2-thread step of a given
  // length (the engine's step at N = 1000 lasts about 20 us on one thread).
  // The step of the engine is private work with this sharing around it (the sweeps stand for
  // it; no velocity-Verlet step with this pressure control and pair clock passes fewer than two
  // barriers): the speed-up it leaves, for steps of a given length (about 20 us at N = 1000).
  std::printf("a step of private work split in two, 64 lines each way, best of 5 x 2e4: speed-up on 2 threads with 2 and 3 barriers\n");
  for (int work : {16000, 32000, 64000}) {
    double one = 1e300, two = 1e300, three = 1e300;
    for (int trial = 0; trial < 5; ++trial) {
      one = std::min(one, alone_step(work, 20000));
      two = std::min(two, shared_step(64, 2, 20000, work));
      three = std::min(three, shared_step(64, 3, 20000, work));
    }
    std::printf("  %5.1f us a step on 1 thread: %.2f  %.2f\n", one / 1000.0, one / two, one / three);
  }
  return 0;
}
