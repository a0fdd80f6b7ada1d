// Frames analysed in parallel, results taken in the trajectory's order (docs/performance.md,
// "Frames in parallel").
#pragma once

#include <algorithm>
#include <condition_variable>
#include <exception>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "error.hpp"
#include "trajectory.hpp"

namespace gs::analyze {

/// The threads a command uses: `requested` (--threads), or every core when 0. Throws
/// UsageError outside [0, 1024].
inline unsigned worker_count(long requested) {
  if (requested < 0 || requested > 1024)
    throw UsageError("--threads must be between 0 (every core) and 1024; got " + std::to_string(requested));
  return requested > 0 ? static_cast<unsigned>(requested) : std::max(1u, std::thread::hardware_concurrency());
}

/// The workings of map_frames (below): its state, and the steps of one worker.
template <class Result>
class FramePipeline {
 public:
  using Compute = std::function<Result(Frame& frame, unsigned worker)>;
  using Consume = std::function<void(Record& record, std::optional<Result>& result)>;
  using Wanted = std::function<bool(const Frame& frame)>;

  FramePipeline(TrajectoryReader& reader, unsigned threads, const Compute& compute, const Consume& consume,
                const Wanted& wanted)
      : m_reader(reader), m_threads(threads), m_compute(compute), m_consume(consume), m_wanted(wanted),
        m_most_in_flight(2 * std::size_t(threads)) {}

  /// The run on one thread: read, compute, consume, record by record.
  void run_alone() {
    while (auto record = m_reader.next()) {
      std::optional<Result> result;
      if (is_wanted(*record)) result.emplace(m_compute(std::get<Frame>(*record), 0));
      m_consume(*record, result);
    }
  }

  /// The run on m_threads threads, this one among them.
  void run_team() {
    std::vector<std::thread> team;
    try {
      for (unsigned w = 1; w < m_threads; ++w) team.emplace_back([this, w] { work(w); });
    } catch (const std::system_error& e) {  // no more threads: stop those started, then report
      {
        std::lock_guard lock(m_io);
        m_stop = true;
      }
      m_turn.notify_all();
      for (auto& t : team) t.join();
      throw InputError("cannot start " + std::to_string(m_threads) + " threads: " + e.what());
    }
    work(0);
    for (auto& t : team) t.join();
    if (m_failure) std::rethrow_exception(m_failure);
  }

 private:
  // What each record's worker left for consume, by the record's index in the trajectory.
  struct Done {
    std::optional<Record> record;
    std::optional<Result> result;
    std::exception_ptr error;
    bool computed = false;
    bool frame = false;  ///< counted in `m_in_flight` until consumed
  };

  bool is_wanted(const Record& record) const {
    const auto* frame = std::get_if<Frame>(&record);
    return frame && (!m_wanted || m_wanted(*frame));
  }

  /// Under the lock: hands every finished record that is next in order to consume. Whoever
  /// finishes a record drains, so no worker waits for another's frame to be its turn.
  void drain() {
    for (auto next = m_done.begin(); next != m_done.end() && next->first == m_consumed; next = m_done.begin()) {
      Done item = std::move(next->second);
      m_done.erase(next);
      if (!m_stop) {
        if (!item.error && item.record) try {
            m_consume(*item.record, item.result);
          } catch (...) {
            item.error = std::current_exception();
          }
        if (item.error) {
          m_failure = item.error;
          m_stop = true;
        }
      }
      if (item.frame) --m_in_flight;
      ++m_consumed;
    }
    m_turn.notify_all();
  }

  /// Under the lock: reads the next record into `item`; false at the end.
  void read_next(Done& item) {
    try {
      item.record = m_reader.next();
      if (!item.record) m_end = true;
      item.frame = item.record && std::holds_alternative<Frame>(*item.record);
      if (item.frame) ++m_in_flight;
      item.computed = item.record && is_wanted(*item.record);
    } catch (...) {
      item.error = std::current_exception();
      item.computed = false;
      m_end = true;
    }
  }

  void work(unsigned worker) {
    std::unique_lock lock(m_io);
    for (;;) {
      m_turn.wait(lock, [&] { return m_end || m_stop || m_in_flight < m_most_in_flight; });
      if (m_end || m_stop) return;
      const std::size_t index = m_read++;
      Done item;
      read_next(item);
      if (item.computed) {
        const bool first = !m_frame_seen;
        m_frame_seen = true;
        if (!first) m_turn.wait(lock, [&] { return m_first_done || m_stop; });
        lock.unlock();
        try {
          item.result.emplace(m_compute(std::get<Frame>(*item.record), worker));
        } catch (...) {
          item.error = std::current_exception();
        }
        lock.lock();
        if (first) m_first_done = true;
      }
      m_done.emplace(index, std::move(item));
      drain();
    }
  }

  TrajectoryReader& m_reader;
  const unsigned m_threads;
  const Compute& m_compute;
  const Consume& m_consume;
  const Wanted& m_wanted;
  const std::size_t m_most_in_flight;
  std::mutex m_io;                     // the reader, consume and the fields below
  std::condition_variable m_turn;      // a change of m_in_flight, m_first_done or m_stop
  std::map<std::size_t, Done> m_done;  // records not yet consumed, whose work is over
  std::size_t m_read = 0, m_consumed = 0, m_in_flight = 0;  // m_in_flight: frames read, not yet consumed
  bool m_end = false, m_stop = false, m_frame_seen = false, m_first_done = false;
  std::exception_ptr m_failure;        // the first failure in the trajectory's order
};

/// Reads the records of `reader` and runs `compute(frame, worker)` on each frame that `wanted`
/// accepts (every frame when it is empty), on `threads` threads; `consume(record, result)` then
/// receives every record (observables and unwanted frames with no result) one at a time, in
/// the trajectory's order, so that whatever it accumulates or writes is the same, bit for bit,
/// as on one thread.
///
/// * Reading and consuming hold one lock: neither the readers nor HDF5 are used by two threads
///   at once, and `consume` may write an output file.
/// * `compute` runs without it, and must only touch the frame, the state of its `worker`
///   (0 .. threads-1) and what is read-only during the run. The first wanted frame is computed
///   alone, before any other: a setup made by the first frame (a grid fixed by it) is made once.
/// * At most 2 × `threads` frames are read and not yet consumed at once.
/// * An exception (of the reader, `compute` or `consume`) stops the run and is rethrown here,
///   the first one in the trajectory's order, as one thread would have thrown it.
template <class Result>
void map_frames(TrajectoryReader& reader, unsigned threads,
                const std::function<Result(Frame& frame, unsigned worker)>& compute,
                const std::function<void(Record& record, std::optional<Result>& result)>& consume,
                const std::function<bool(const Frame& frame)>& wanted = {}) {
  FramePipeline<Result> pipeline(reader, threads, compute, consume, wanted);
  if (threads <= 1)
    pipeline.run_alone();
  else
    pipeline.run_team();
}

}  // namespace gs::analyze
