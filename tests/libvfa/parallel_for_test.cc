#include "vfa/parallel_for.h"

#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace vfa {
namespace {

struct Counter {
  int made_by_thread = 0;
  int items = 0;
};

// Every index once, whatever the thread count, and each thread makes one state only.
TEST(ParallelFor, CallsEveryIndexOnceAndMakesOneStatePerThread) {
  for (int threads : {1, 2, 3, 8}) {
    for (int count : {0, 1, 2, 7, 100}) {
      std::vector<int> calls(static_cast<size_t>(count), 0);
      std::atomic<int> states{0};
      std::mutex mutex;
      std::set<std::thread::id> ids;
      ParallelFor(
          count, threads,
          [&] {
            ++states;
            return Counter{};
          },
          [&](Counter& state, int k) {
            ++state.items;
            ++calls[static_cast<size_t>(k)];
            const std::lock_guard<std::mutex> lock(mutex);
            ids.insert(std::this_thread::get_id());
          });
      for (int k = 0; k < count; ++k) {
        EXPECT_EQ(calls[static_cast<size_t>(k)], 1) << "threads " << threads << " k " << k;
      }
      EXPECT_LE(states.load(), std::min(threads, count)) << "threads " << threads;
      EXPECT_EQ(states.load() > 0, count > 0);
      EXPECT_LE(static_cast<int>(ids.size()), std::min(threads, count));
    }
  }
}

// The state a thread makes is the one its body calls see: each state counts its own items, and
// the counts add up to all items.
TEST(ParallelFor, PassesEachThreadItsOwnState) {
  std::mutex mutex;
  std::vector<Counter*> seen;
  std::atomic<int> total{0};
  struct Owned {
    Counter counter;
    std::atomic<int>* total;
    ~Owned() { *total += counter.items; }
  };
  ParallelFor(
      50, 3, [&] { return Owned{Counter{}, &total}; },
      [&](Owned& state, int) {
        ++state.counter.items;
        const std::lock_guard<std::mutex> lock(mutex);
        seen.push_back(&state.counter);
      });
  EXPECT_EQ(total.load(), 50);
  EXPECT_LE(std::set<Counter*>(seen.begin(), seen.end()).size(), 3u);
}

// The first exception comes back unchanged, and items not yet started are not run.
TEST(ParallelFor, RethrowsTheFirstExceptionAndStopsTheRest) {
  for (int threads : {1, 2, 4}) {
    std::atomic<int> ran{0};
    try {
      ParallelFor(
          1000, threads, [] { return 0; },
          [&](int&, int k) {
            ++ran;
            if (k == 3) throw std::out_of_range("item 3 failed");
          });
      FAIL() << "no exception with " << threads << " threads";
    } catch (const std::out_of_range& e) {
      EXPECT_EQ(std::string(e.what()), "item 3 failed");
    }
    // On one thread the order is fixed: items 0-3 ran, and none after the failure. (With more,
    // how many others start before the failure is seen depends on the scheduler.)
    if (threads == 1) {
      EXPECT_EQ(ran.load(), 4);
    }
  }
}

TEST(ParallelFor, RethrowsAnExceptionOfMakeState) {
  std::atomic<int> ran{0};
  EXPECT_THROW(ParallelFor(
                   10, 2, []() -> int { throw std::runtime_error("no clone"); },
                   [&](int&, int) { ++ran; }),
               std::runtime_error);
  EXPECT_EQ(ran.load(), 0);
}

TEST(ParallelFor, RefusesANegativeCountOrNoThreads) {
  auto none = [] { return 0; };
  auto body = [](int&, int) {};
  EXPECT_THROW(ParallelFor(-1, 2, none, body), std::invalid_argument);
  EXPECT_THROW(ParallelFor(5, 0, none, body), std::invalid_argument);
  try {
    ParallelFor(5, 0, none, body);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("ParallelFor(): num_threads is 0"), std::string::npos);
  }
}

}  // namespace
}  // namespace vfa
