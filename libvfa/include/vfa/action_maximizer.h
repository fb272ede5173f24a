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
///
/// NVI: the public methods check the caller's arguments and screen the actions; subclasses
/// implement the Do* hooks, which only ever see finite actions inside action_bounds(). An action
/// that is not finite or lies outside the bounds, and any action whose hook result is not a
/// finite number, gets the value kUndefined (-infinity): maximisers treat it as "never choose".
/// Hooks must not throw for an admissible action whose successor cannot be computed (they are
/// called from solver loops, e.g. inside an NLopt callback); they report kUndefined instead.
/// Maximisers nevertheless catch what a hook throws and report it in ActionChoice::message.
class ActionValue {
 public:
  virtual ~ActionValue() = default;

  /// The admissible actions; maximisers never evaluate outside them.
  virtual const Box& action_bounds() const = 0;
  int action_size() const { return action_bounds().dim(); }

  /// q at every column of `actions` (action_size x k) into *values (resized to k), as one batch.
  /// @throws std::invalid_argument if `values` is null or `actions` has the wrong row count
  /// (caller mistakes); inadmissible columns give kUndefined, they do not throw.
  void Values(const Eigen::MatrixXd& actions, Eigen::VectorXd* values) const;

  /// True if ValueAndGradient gives an exact (analytic or model-provided) gradient; false if
  /// it is a finite-difference estimate or unavailable. Gradient-based maximisers may refuse.
  bool has_gradient() const { return DoHasGradient(); }

  /// q(a) and dq/da (*gradient resized to action_size). Returns false, with *value = kUndefined
  /// and an unspecified gradient, where q or its gradient is undefined (including an action that
  /// is not finite or outside the bounds). @throws std::invalid_argument if an output is null or
  /// the action has the wrong size.
  bool ValueAndGradient(CRef action, double* value, Eigen::VectorXd* gradient) const;

  static constexpr double kUndefined = -std::numeric_limits<double>::infinity();

 private:
  /// Every column of `actions` is finite and inside the bounds; *values already has size k.
  /// Non-finite results are turned into kUndefined by Values.
  virtual void DoValues(const Eigen::MatrixXd& actions, Eigen::VectorXd* values) const = 0;
  virtual bool DoHasGradient() const = 0;
  /// `action` is finite and inside the bounds; *gradient already has size action_size.
  virtual bool DoValueAndGradient(CRef action, double* value, Eigen::VectorXd* gradient) const = 0;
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
/// Maximisers are immutable after construction; Maximize is const and thread-safe (as far as q
/// is: a maximiser calls only q's const methods).
class ActionMaximizer {
 public:
  virtual ~ActionMaximizer() = default;

  /// `previous_action` (may be null) is the action of the last decision, which some candidate
  /// generators include. @throws std::invalid_argument if q's bounds are invalid, or if
  /// previous_action has the wrong size, is not finite or lies outside the bounds, or (per
  /// maximiser) if q lacks something the maximiser's options require. Algorithm failures, and
  /// exceptions thrown by q, come back in ActionChoice (ok = false, message).
  ActionChoice Maximize(const ActionValue& q, const Eigen::VectorXd* previous_action = nullptr) const;

  virtual std::string_view name() const = 0;

 private:
  virtual ActionChoice DoMaximize(const ActionValue& q,
                                  const Eigen::VectorXd* previous_action) const = 0;
};

}  // namespace vfa
