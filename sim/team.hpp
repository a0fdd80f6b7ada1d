// The threads of one advance: a barrier, the shares of the grain blocks, and the slots in which
// each thread leaves what the others read. Nothing here changes a result: every phase works on
// fixed blocks, and sums are taken in block order.
#pragma once

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <climits>
#include <cstddef>
#include <exception>
#include <vector>

#include <linux/futex.h>
#include <sys/syscall.h>
#include <unistd.h>

#include "neighbour_list.hpp"
#include "shares.hpp"

namespace gs::sim {

/// A barrier that spins first, then sleeps. An OpenMP barrier costs several times a spinning
/// counter, which matters when a step lasts tens of microseconds (docs/performance.md, "Two
/// threads on this machine"). A waiter that only spun while its partner waits for a core (two runs sharing the
/// machine) could lose a whole time slice per barrier; after the spin it sleeps on the counter
/// (a Linux futex) until the last thread wakes it.
class StepBarrier {
 public:
  explicit StepBarrier(int threads) : m_threads(threads) {}
  void wait() {
    if (m_threads == 1) return;
    const unsigned generation = m_generation.load(std::memory_order_seq_cst);
    if (m_arrived.fetch_add(1, std::memory_order_seq_cst) == m_threads - 1) {
      m_arrived.store(0, std::memory_order_relaxed);
      m_generation.store(generation + 1, std::memory_order_seq_cst);
      // Sequentially consistent with the sleeper's count-then-check: one of the two sees the
      // other, so no sleeper is left behind.
      if (m_sleepers.load(std::memory_order_seq_cst) > 0)
        syscall(SYS_futex, reinterpret_cast<unsigned*>(&m_generation), FUTEX_WAKE_PRIVATE, INT_MAX,
                nullptr, nullptr, 0);
      return;
    }
    for (unsigned spins = 0; spins < (1u << 12); ++spins) {
      if (m_generation.load(std::memory_order_acquire) != generation) return;
      __builtin_ia32_pause();
    }
    m_sleepers.fetch_add(1, std::memory_order_seq_cst);
    while (m_generation.load(std::memory_order_seq_cst) == generation)
      syscall(SYS_futex, reinterpret_cast<unsigned*>(&m_generation), FUTEX_WAIT_PRIVATE, generation,
              nullptr, nullptr, 0);  // returns at once if the generation has already moved on
    m_sleepers.fetch_sub(1, std::memory_order_relaxed);
  }

 private:
  static_assert(sizeof(std::atomic<unsigned>) == sizeof(unsigned));
  const int m_threads;
  alignas(64) std::atomic<int> m_arrived{0};
  alignas(64) std::atomic<unsigned> m_generation{0};
  alignas(64) std::atomic<int> m_sleepers{0};
};

/// The threads of an advance and their shares of the blocks: contiguous, set every 64 steps
/// from the measured busy times (balance_shares). Pairs are listed with i < j, so the thread of
/// the lower blocks reads the grains of the next share (and, through the periodic boundary, of
/// the last): where memory moves slowly between cores its share must be smaller.
class Team {
 public:
  static constexpr std::int64_t balance_every = 64;

  /// As many threads as OpenMP offers, at most one per block; `shares` of the last advance
  /// are kept if they fit.
  Team(std::size_t blocks, const std::vector<std::size_t>& shares)
      : m_threads(static_cast<int>(std::min<std::size_t>(omp_get_max_threads(), blocks))),
        m_barrier(m_threads),
        m_bound(static_cast<std::size_t>(m_threads) + 1),
        m_busy(static_cast<std::size_t>(m_threads) * 8, 0.0),
        m_largest(static_cast<std::size_t>(m_threads) * 4),
        m_diverged(static_cast<std::size_t>(m_threads) * 64, 0) {
    for (int u = 0; u <= m_threads; ++u)
      m_bound[u] = shares.size() == m_bound.size() ? shares[u] : blocks * u / m_threads;
  }

  int size() const { return m_threads; }
  void wait() { m_barrier.wait(); }
  /// Blocks [first(t), last(t)) are thread t's.
  std::size_t first(int t) const { return m_bound[t]; }
  std::size_t last(int t) const { return m_bound[t + 1]; }
  const std::vector<std::size_t>& shares() const { return m_bound; }

  /// Each thread's largest displacements (a cache line each), and their maximum.
  Moves& largest(int t) { return m_largest[4 * t]; }
  Moves largest() const {
    Moves m{0.0, 0.0};
    for (int u = 0; u < m_threads; ++u) {
      m.since_rebuild2 = std::max(m.since_rebuild2, m_largest[4 * u].since_rebuild2);
      m.step2 = std::max(m.step2, m_largest[4 * u].step2);
    }
    return m;
  }
  void set_diverged(int t, bool diverged) { m_diverged[64 * t] = diverged; }
  bool any_diverged() const {
    for (int u = 0; u < m_threads; ++u)
      if (m_diverged[64 * u]) return true;
    return false;
  }

  /// An exception that every thread met alike (each stops on its own); kept once.
  void keep(std::exception_ptr e, int t) {
    if (t == 0) m_failure = e;
  }
  /// An exception of one thread's serial work: all threads stop at the next check of failed().
  void stop(std::exception_ptr e) {
    m_failure = e;
    m_failed.store(true, std::memory_order_relaxed);
  }
  bool failed() const { return m_failed.load(std::memory_order_relaxed); }
  void rethrow() const {
    if (m_failure) std::rethrow_exception(m_failure);
  }

  /// Busy times steer the shares of several threads only (a clock read costs tens of ns).
  double now() const { return m_threads > 1 ? omp_get_wtime() : 0.0; }
  void add_busy(int t, double seconds) { m_busy[8 * t] += seconds; }
  /// Whether the shares are due for balancing after `step`.
  bool balance_due(std::int64_t step) const { return m_threads > 1 && step % balance_every == 0; }
  /// New shares from the busy times (thread 0, between barriers).
  void balance() {
    balance_shares(m_bound, m_busy, 8);
    for (int u = 0; u < m_threads; ++u) m_busy[8 * u] = 0.0;
  }

 private:
  const int m_threads;
  StepBarrier m_barrier;
  std::vector<std::size_t> m_bound;
  std::vector<double> m_busy;
  std::vector<Moves> m_largest;
  std::vector<char> m_diverged;
  std::exception_ptr m_failure;
  std::atomic<bool> m_failed{false};
};

}  // namespace gs::sim
