// map_frames (analyze/commands/frame_pipeline.hpp): results in the trajectory's order whatever the
// threads, the first frame alone, failures reported as one thread reports them.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <random>
#include <thread>

#include "error.hpp"
#include "frame_pipeline.hpp"

using namespace gs;
using namespace gs::analyze;

namespace {

/// A trajectory in memory: frames at steps 0, 10, 20, … with an observable sample after every
/// third frame; next() throws at record `throw_at` (if set).
class Memory final : public TrajectoryReader {
 public:
  explicit Memory(int frames, int throw_at = -1) : m_throw_at(throw_at) {
    for (int k = 0; k < frames; ++k) {
      Frame f;
      f.step = 10 * k;
      f.strain = 0.1 * k;
      m_records.emplace_back(f);
      if (k % 3 == 2) {
        Observables o;
        o.step = 10 * k;
        m_records.emplace_back(o);
      }
    }
  }
  const Parameters& parameters() const override { return m_parameters; }
  std::optional<Record> next() override {
    if (static_cast<int>(m_next) == m_throw_at) throw InputError("damaged record " + std::to_string(m_next));
    if (m_next == m_records.size()) return std::nullopt;
    return m_records[m_next++];
  }
  const std::string& problem() const override { return m_problem; }
  const std::string& source() const override { return m_source; }
  std::size_t records() const { return m_records.size(); }

 private:
  std::vector<Record> m_records;
  std::size_t m_next = 0;
  int m_throw_at;
  Parameters m_parameters;
  std::string m_problem, m_source = "memory";
};

std::int64_t step_of(const Record& r) {
  return std::visit([](const auto& x) { return x.step; }, r);
}

/// Sleeps a random few hundred microseconds: workers finish out of order.
void jitter(std::int64_t seed) {
  std::mt19937 rng(static_cast<unsigned>(seed));
  std::this_thread::sleep_for(std::chrono::microseconds(std::uniform_int_distribution<int>(0, 400)(rng)));
}

}  // namespace

TEST(FramePipeline, EveryRecordReachesConsumeInOrderWithItsFramesResult) {
  for (unsigned threads : {1u, 2u, 4u}) {
    Memory reader(40);
    std::vector<std::int64_t> seen;
    std::size_t results = 0;
    map_frames<std::int64_t>(
        reader, threads,
        [](Frame& f, unsigned) {
          jitter(f.step);
          return 3 * f.step + 1;
        },
        [&](Record& r, std::optional<std::int64_t>& result) {
          seen.push_back(step_of(r));
          if (std::holds_alternative<Frame>(r)) {
            ASSERT_TRUE(result.has_value());
            EXPECT_EQ(*result, 3 * step_of(r) + 1);
            ++results;
          } else {
            EXPECT_FALSE(result.has_value());
          }
        });
    ASSERT_EQ(seen.size(), reader.records()) << threads << " threads";
    EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end())) << threads << " threads";
    EXPECT_EQ(results, 40u);
  }
}

TEST(FramePipeline, TheFirstWantedFrameIsComputedAloneAndUnwantedFramesGetNoResult) {
  Memory reader(30);
  std::atomic<int> running{0};
  std::atomic<bool> first_overlapped{false};
  std::atomic<std::int64_t> first_step{-1};
  std::size_t unwanted = 0;
  map_frames<int>(
      reader, 4,
      [&](Frame& f, unsigned) {
        const bool first = first_step.load() < 0;
        if (first) first_step = f.step;
        if (++running > 1 && f.step == first_step.load()) first_overlapped = true;
        jitter(f.step);
        if (running.load() > 1 && f.step == first_step.load()) first_overlapped = true;
        --running;
        return 0;
      },
      [&](Record& r, std::optional<int>& result) {
        if (std::holds_alternative<Frame>(r) && !result) ++unwanted;
      },
      [](const Frame& f) { return f.step >= 50; });
  EXPECT_EQ(first_step.load(), 50);  // frames 0..4 are not wanted
  EXPECT_FALSE(first_overlapped.load());
  EXPECT_EQ(unwanted, 5u);
}

TEST(FramePipeline, TheFirstFailureInOrderIsRethrownAfterTheRecordsBeforeIt) {
  for (unsigned threads : {1u, 2u, 4u}) {
    // compute fails at frames of steps 70 and 90 (the later one may finish first).
    Memory reader(20);
    std::vector<std::int64_t> seen;
    try {
      map_frames<int>(
          reader, threads,
          [](Frame& f, unsigned) {
            if (f.step == 70) {
              jitter(400);
              throw InputError("frame 7 is bad");
            }
            if (f.step == 90) throw InputError("frame 9 is bad");
            return 0;
          },
          [&](Record& r, std::optional<int>&) { seen.push_back(step_of(r)); });
      ADD_FAILURE() << "no exception";
    } catch (const InputError& e) {
      EXPECT_STREQ(e.what(), "frame 7 is bad") << threads << " threads";
    }
    // Frames 0..6 and the samples after frames 2 and 5: 9 records, all before step 70.
    EXPECT_EQ(seen.size(), 9u) << threads << " threads";
    EXPECT_TRUE(std::all_of(seen.begin(), seen.end(), [](auto s) { return s < 70; }));
    // A reader that fails: what came before it is consumed, then its exception.
    Memory broken(20, 6);
    std::size_t consumed = 0;
    EXPECT_THROW(map_frames<int>(
                     broken, threads, [](Frame&, unsigned) { return 0; },
                     [&](Record&, std::optional<int>&) { ++consumed; }),
                 InputError);
    EXPECT_EQ(consumed, 6u) << threads << " threads";
  }
}
