#pragma once

// Central-difference derivative checks shared by the test suites (Ceres' GradientChecker idea).

#include <algorithm>
#include <cmath>
#include <functional>

#include <Eigen/Core>

namespace vfa::testing {

/// Central differences of a scalar function: (f(x + h e_j) - f(x - h e_j)) / 2h with a step
/// scaled to |x_j| (h = step * max(1, |x_j|)).
inline Eigen::VectorXd CentralDifferenceGradient(
    const std::function<double(const Eigen::VectorXd&)>& f, const Eigen::VectorXd& x,
    double step = 1e-6) {
  Eigen::VectorXd grad(x.size());
  for (Eigen::Index j = 0; j < x.size(); ++j) {
    const double h = step * std::max(1.0, std::abs(x(j)));
    Eigen::VectorXd plus = x, minus = x;
    plus(j) += h;
    minus(j) -= h;
    grad(j) = (f(plus) - f(minus)) / (2 * h);
  }
  return grad;
}

/// max_j |a_j - b_j| / max(scale, max_j |b_j|): the error relative to the size of the reference
/// vector, so tiny components do not dominate.
inline double MaxRelativeError(const Eigen::VectorXd& a, const Eigen::VectorXd& b,
                               double scale = 1e-12) {
  return (a - b).lpNorm<Eigen::Infinity>() / std::max(scale, b.lpNorm<Eigen::Infinity>());
}

}  // namespace vfa::testing
