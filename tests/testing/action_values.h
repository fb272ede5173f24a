#pragma once

// Constructed action values q(a) with known maxima for the maximiser tests.

#include <cmath>
#include <functional>
#include <stdexcept>
#include <utility>

#include <Eigen/Core>

#include "vfa/action_maximizer.h"

namespace vfa::testing {

/// q given by functions. The hooks count every action they see, so a test can check that a
/// maximiser's reported evaluations all reached q (the base class screens inadmissible actions
/// before the hooks, so an out-of-bounds evaluation would show as a count mismatch).
/// Not thread-safe (the counter); the tests are single-threaded.
class FunctionValue final : public ActionValue {
 public:
  using Value = std::function<double(const Eigen::VectorXd&)>;
  using Gradient = std::function<Eigen::VectorXd(const Eigen::VectorXd&)>;

  /// Without `gradient`, has_gradient() is false and ValueAndGradient gives central differences.
  FunctionValue(Box bounds, Value value, Gradient gradient = nullptr)
      : bounds_(std::move(bounds)), value_(std::move(value)), gradient_(std::move(gradient)) {}

  const Box& action_bounds() const override { return bounds_; }
  int hook_evaluations() const { return count_; }
  /// Throws std::runtime_error("q failed on purpose") from the n-th hook evaluation on (0: never).
  void ThrowFrom(int n) { throw_from_ = n; }
  /// True if every action the hooks saw was inside the bounds (the base class guarantees it).
  bool all_inside() const { return all_inside_; }

 private:
  double Call(const Eigen::VectorXd& a) const {
    ++count_;
    all_inside_ = all_inside_ && bounds_.Contains(a);
    if (throw_from_ > 0 && count_ >= throw_from_) throw std::runtime_error("q failed on purpose");
    return value_(a);
  }
  void DoValues(const Eigen::MatrixXd& actions, Eigen::VectorXd* values) const override {
    for (Eigen::Index j = 0; j < actions.cols(); ++j) (*values)(j) = Call(actions.col(j));
  }
  bool DoHasGradient() const override { return static_cast<bool>(gradient_); }
  bool DoValueAndGradient(CRef action, double* value, Eigen::VectorXd* gradient) const override {
    const Eigen::VectorXd a = action;
    *value = Call(a);
    if (!std::isfinite(*value)) return false;
    if (gradient_) {
      *gradient = gradient_(a);
      return true;
    }
    for (Eigen::Index k = 0; k < a.size(); ++k) {  // Inexact: central differences, inside.
      const double h = 1e-6 * (bounds_.upper(k) - bounds_.lower(k));
      Eigen::VectorXd plus = a, minus = a;
      plus(k) = std::min(a(k) + h, bounds_.upper(k));
      minus(k) = std::max(a(k) - h, bounds_.lower(k));
      (*gradient)(k) = plus(k) == minus(k) ? 0.0 : (value_(plus) - value_(minus)) / (plus(k) - minus(k));
    }
    return true;
  }

  Box bounds_;
  Value value_;
  Gradient gradient_;
  int throw_from_ = 0;
  mutable int count_ = 0;
  mutable bool all_inside_ = true;
};

/// h exp(-|a - c|^2 / (2 s^2)) and its gradient.
inline double Bump(const Eigen::VectorXd& a, const Eigen::VectorXd& c, double s, double h) {
  return h * std::exp(-(a - c).squaredNorm() / (2 * s * s));
}
inline Eigen::VectorXd BumpGradient(const Eigen::VectorXd& a, const Eigen::VectorXd& c, double s,
                                    double h) {
  return -Bump(a, c, s, h) * (a - c) / (s * s);
}

}  // namespace vfa::testing
