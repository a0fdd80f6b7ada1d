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
  auto is_wanted = [&](const Record& record) {
    const auto* frame = std::get_if<Frame>(&record);
    return frame && (!wanted || wanted(*frame));
  };
  if (threads <= 1) {
    while (auto record = reader.next()) {
      std::optional<Result> result;
      if (is_wanted(*record)) result.emplace(compute(std::get<Frame>(*record), 0));
      consume(*record, result);
    }
    return;
  }
  // What each record's worker left for consume, by the record's index in the trajectory.
  struct Done {
    std::optional<Record> record;
    std::optional<Result> result;
    std::exception_ptr error;
    bool computed = false;
    bool frame = false;  ///< counted in `in_flight` until consumed
  };
  std::mutex io;                     // the reader, consume and the fields below
  std::condition_variable turn;      // a change of `in_flight`, `first_done` or `stop`
  std::map<std::size_t, Done> done;  // records not yet consumed, whose work is over
  std::size_t read = 0, consumed = 0, in_flight = 0;  // frames read and not yet consumed
  const std::size_t most_in_flight = 2 * std::size_t(threads);
  bool end = false, stop = false, frame_seen = false, first_done = false;
  std::exception_ptr failure;        // the first failure in the trajectory's order
  // Under the lock: hands every finished record that is next in order to consume. Whoever
  // finishes a record drains, so no worker waits for another's frame to be its turn.
  auto drain = [&] {
    for (auto next = done.begin(); next != done.end() && next->first == consumed; next = done.begin()) {
      Done item = std::move(next->second);
      done.erase(next);
      if (!stop) {
        if (!item.error && item.record) try {
            consume(*item.record, item.result);
          } catch (...) {
            item.error = std::current_exception();
          }
        if (item.error) {
          failure = item.error;
          stop = true;
        }
      }
      if (item.frame) --in_flight;
      ++consumed;
    }
    turn.notify_all();
  };
  auto work = [&](unsigned worker) {
    std::unique_lock lock(io);
    for (;;) {
      turn.wait(lock, [&] { return end || stop || in_flight < most_in_flight; });
      if (end || stop) return;
      const std::size_t index = read++;
      Done item;
      bool first = false;
      try {
        item.record = reader.next();
        if (!item.record) end = true;
        item.frame = item.record && std::holds_alternative<Frame>(*item.record);
        if (item.frame) ++in_flight;
        item.computed = item.record && is_wanted(*item.record);
      } catch (...) {
        item.error = std::current_exception();
        item.computed = false;
        end = true;
      }
      if (item.computed) {
        first = !frame_seen;
        frame_seen = true;
        if (!first) turn.wait(lock, [&] { return first_done || stop; });
        lock.unlock();
        try {
          item.result.emplace(compute(std::get<Frame>(*item.record), worker));
        } catch (...) {
          item.error = std::current_exception();
        }
        lock.lock();
        if (first) first_done = true;
      }
      done.emplace(index, std::move(item));
      drain();
    }
  };
  std::vector<std::thread> team;
  try {
    for (unsigned w = 1; w < threads; ++w) team.emplace_back(work, w);
  } catch (const std::system_error& e) {  // no more threads: stop those started, then report
    {
      std::lock_guard lock(io);
      stop = true;
    }
    turn.notify_all();
    for (auto& t : team) t.join();
    throw InputError("cannot start " + std::to_string(threads) + " threads: " + e.what());
  }
  work(0);
  for (auto& t : team) t.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace gs::analyze
