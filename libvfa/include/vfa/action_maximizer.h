#pragma once

#include <limits>
#include <string>
#include <string_view>

#include <Eigen/Core>

#include "vfa/types.h"

namespace vfa {

/// q(a) for one fixed state z: the quantity the greedy policy maximises over the actions
/// (eq. 3, q(a) = V(P+(z, a))). The extension point for experiments whose value is not a single
/// network of the successor state (e.g. the path planner's min over obstacles, eq. 10).
/// Implementations never throw from Values/ValueAndGradient (they are called from solver
/// loops, e.g. inside an NLopt callback): an action whose successor cannot be computed gets the
/// value -infinity and `false`.
class ActionValue {
 public:
  virtual ~ActionValue() = default;

  /// The admissible actions; maximisers never evaluate outside them.
  virtual const Box& action_bounds() const = 0;
  int action_size() const { return action_bounds().dim(); }

  /// q at every column of `actions` (action_size x k) into *values (size k), as one batch.
  virtual void Values(const Eigen::MatrixXd& actions, Eigen::VectorXd* values) const = 0;

  /// True if ValueAndGradient gives an exact (analytic or model-provided) gradient; false if
  /// it is a finite-difference estimate or unavailable. Gradient-based maximisers may refuse.
  virtual bool has_gradient() const = 0;
  /// q(a) and dq/da (size action_size). Returns false (value -infinity) where q is undefined.
  virtual bool ValueAndGradient(CRef action, double* value, Eigen::VectorXd* gradient) const = 0;

  static constexpr double kUndefined = -std::numeric_limits<double>::infinity();
};

/// What a maximiser chose.
struct ActionChoice {
  bool ok = false;            ///< An action with a finite value was found.
  Eigen::VectorXd action;     ///< The best action found (inside the bounds), when ok.
  double value = ActionValue::kUndefined;  ///< q(action).
  int evaluations = 0;        ///< q evaluations used (a batch of k counts k; a gradient counts 1).
  std::string message;        ///< What happened, e.g. an NLopt result code, or why !ok.
};

/// argmax_a q(a) within q.action_bounds() (NVI: Maximize validates, DoMaximize computes).
/// Maximisers are immutable after construction; Maximize is const and thread-safe.
class ActionMaximizer {
 public:
  virtual ~ActionMaximizer() = default;

  /// `previous_action` (may be null) is the action of the last decision, which some candidate
  /// generators include. @throws std::invalid_argument if previous_action has the wrong size, is
  /// not finite or lies outside the bounds. Algorithm failures come back in ActionChoice.
  ActionChoice Maximize(const ActionValue& q, const Eigen::VectorXd* previous_action = nullptr) const;

  virtual std::string_view name() const = 0;

 private:
  virtual ActionChoice DoMaximize(const ActionValue& q,
                                  const Eigen::VectorXd* previous_action) const = 0;
};

}  // namespace vfa
