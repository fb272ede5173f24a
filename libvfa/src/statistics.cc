#include "vfa/statistics.h"

#include <algorithm>
#include <cmath>

#include "vfa/assert.h"

namespace vfa {

Interval WilsonInterval95(int successes, int trials) {
  VFA_THROW_UNLESS(trials >= 1 && successes >= 0 && successes <= trials,
                   "WilsonInterval95(): " << successes << " successes of " << trials << " trials");
  const double z = 1.959963984540054;  // 97.5% normal quantile: a two-sided 95% interval
  const double n = trials;
  const double p = successes / n;
  const double denominator = 1.0 + z * z / n;
  const double center = (p + z * z / (2.0 * n)) / denominator;
  const double half = z * std::sqrt(p * (1.0 - p) / n + z * z / (4.0 * n * n)) / denominator;
  // The exact ends at 0 and n successes (the formula leaves round-off there).
  return {successes == 0 ? 0.0 : std::max(0.0, center - half),
          successes == trials ? 1.0 : std::min(1.0, center + half)};
}

}  // namespace vfa
