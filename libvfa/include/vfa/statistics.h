#pragma once

namespace vfa {

/// A closed interval [lower, upper].
struct Interval {
  double lower = 0.0;
  double upper = 0.0;
};

/// The two-sided 95% Wilson score interval of a binomial proportion (successes of trials), the
/// confidence interval vfa reports next to every success rate; exact 0 and 1 at the ends.
/// @throws std::invalid_argument unless trials >= 1 and 0 <= successes <= trials.
Interval WilsonInterval95(int successes, int trials);

}  // namespace vfa
