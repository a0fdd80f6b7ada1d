// Frames analysed in parallel, results taken in the trajectory's order (docs/performance.md,
// "Frames in parallel").
#pragma once

#include <algorithm>
#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "trajectory.hpp"

namespace gs::analyze {

/// The threads a command uses: `requested`, or every core when 0.
inline unsigned worker_count(unsigned requested) {
  return requested > 0 ? requested : std::max(1u, std::thread::hardware_concurrency());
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
/// * At most `threads` frames are in memory at once.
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
  std::mutex io;                     // the reader, consume and the fields below
  std::condition_variable turn;      // a change of `consumed`, `first_done` or `stop`
  std::size_t read = 0, consumed = 0;
  bool end = false, stop = false, frame_seen = false, first_done = false;
  std::exception_ptr failure;        // the first failure in the trajectory's order
  auto work = [&](unsigned worker) {
    for (;;) {
      std::optional<Record> record;
      std::exception_ptr error;
      std::size_t index = 0;
      bool first = false, computed = false;
      {
        std::unique_lock lock(io);
        if (end || stop) return;
        index = read++;
        try {
          record = reader.next();
          if (!record) end = true;
        } catch (...) {
          error = std::current_exception();
          end = true;
        }
        try {
          computed = record && is_wanted(*record);
        } catch (...) {
          error = std::current_exception();
          end = true;
        }
        if (computed) {
          first = !frame_seen;
          frame_seen = true;
          if (!first) turn.wait(lock, [&] { return first_done || stop; });
        }
      }
      std::optional<Result> result;
      if (!error && computed) try {
          result.emplace(compute(std::get<Frame>(*record), worker));
        } catch (...) {
          error = std::current_exception();
        }
      std::unique_lock lock(io);
      if (first) {
        first_done = true;
        turn.notify_all();
      }
      turn.wait(lock, [&] { return consumed == index || stop; });
      if (stop) return;
      if (!error && record) try {
          consume(*record, result);
        } catch (...) {
          error = std::current_exception();
        }
      if (error) {
        failure = error;
        stop = true;
      }
      ++consumed;
      turn.notify_all();
      if (!record) return;
    }
  };
  std::vector<std::thread> team;
  for (unsigned w = 1; w < threads; ++w) team.emplace_back(work, w);
  work(0);
  for (auto& t : team) t.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace gs::analyze
