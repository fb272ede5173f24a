#pragma once

#include <functional>
#include <string>

#include <Eigen/Core>

namespace vfa {

/// Shorthand for the read-only vector argument type used across vfa's interfaces.
using CRef = const Eigen::Ref<const Eigen::VectorXd>&;

/// An axis-aligned box [lower, upper] in R^d. Used for action bounds, state regions and the
/// input scaling of value functions.
struct Box {
  Eigen::VectorXd lower;  ///< Lower corner, size d.
  Eigen::VectorXd upper;  ///< Upper corner, size d (upper >= lower componentwise).

  Box() = default;
  Box(Eigen::VectorXd lower_corner, Eigen::VectorXd upper_corner);

  int dim() const { return static_cast<int>(lower.size()); }
  /// True if lower and upper have equal sizes, are finite and lower <= upper. Otherwise explains why.
  bool IsValid(std::string* error) const;
  /// True if x has size dim() and lies inside the closed box.
  bool Contains(CRef x) const;
  /// The componentwise clamp of x into the box. @throws std::invalid_argument on a size mismatch.
  Eigen::VectorXd Clamp(CRef x) const;
};

/// The task's endings as seen by a backup: returns true if the episode ends at `successor`, with
/// reward *reward (e.g. 1 landed, 0 crashed), false if it goes on. Used by
/// PatternValueIteration (which calls it from several threads at once, so it must be safe to
/// call concurrently) and ProjectedValue::set_terminal.
using TerminalTest = std::function<bool(CRef successor, double* reward)>;

/// True if every entry of x is finite (neither NaN nor infinite).
inline bool AllFinite(const Eigen::Ref<const Eigen::MatrixXd>& x) {
  return x.allFinite();
}

}  // namespace vfa
