#pragma once

// One seeded partial Fisher-Yates shuffle for the experiments' random subsets (autoland's
// pattern subset and edge correction, compare-argmax's decision states, compare-fitters' split).

#include <algorithm>
#include <utility>
#include <vector>

#include "vfa/random.h"

namespace vfa::experiments {

/// The indices [0, n) after `count` steps of a partial Fisher-Yates shuffle drawn with
/// Uniform01 (so the subset is the same on every standard library): the first min(count, n)
/// entries are a uniform random subset, in the order drawn; the rest is what the swaps left.
inline std::vector<int> PartialShuffle(int n, int count, Rng* rng) {
  std::vector<int> index(std::max(n, 0));
  for (int j = 0; j < n; ++j) index[j] = j;
  count = std::min(count, n);
  for (int j = 0; j < count; ++j) {
    const int pick = j + static_cast<int>(Uniform01(rng) * (n - j));
    std::swap(index[j], index[std::min(pick, n - 1)]);
  }
  return index;
}

}  // namespace vfa::experiments
