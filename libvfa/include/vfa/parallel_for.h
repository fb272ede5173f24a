#pragma once

/// @file
/// `ParallelFor`: independent items (episodes, trials, runs) spread over threads.

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "vfa/assert.h"

namespace vfa {

/// Calls `body(state, k)` once for every k in [0, count), on min(num_threads, count) threads,
/// the calling thread among them. Threads take the next index one at a time, so items of uneven
/// cost balance. Each thread first makes its own `state` with `make_state()` (a clone of a
/// simulator or a policy that must not be shared), and passes it to every `body` call it makes.
///
/// Whatever writes a result to a slot of its own index and draws its randomness from the index
/// gives the same results for every `num_threads`. The first exception a `make_state` or `body`
/// throws stops the items not yet started and is rethrown here, unchanged, once every thread
/// has joined.
///
/// Throws std::invalid_argument if count < 0 or num_threads < 1.
template <typename MakeState, typename Body>
void ParallelFor(int count, int num_threads, const MakeState& make_state, const Body& body) {
  VFA_THROW_UNLESS(count >= 0, "ParallelFor(): count is " << count << ", expected >= 0");
  VFA_THROW_UNLESS(num_threads >= 1,
                   "ParallelFor(): num_threads is " << num_threads << ", expected >= 1");
  std::atomic<int> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto work = [&] {
    try {
      auto state = make_state();
      for (int k = next++; k < count; k = next++) body(state, k);
    } catch (...) {
      const std::lock_guard<std::mutex> lock(failure_mutex);
      if (!failure) failure = std::current_exception();
      next = count;
    }
  };
  const int threads = std::min(num_threads, count);
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  if (count > 0) work();
  for (std::thread& thread : pool) thread.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace vfa
