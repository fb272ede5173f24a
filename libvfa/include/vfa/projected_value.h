#pragma once

#include <Eigen/Core>

#include "vfa/action_maximizer.h"
#include "vfa/dynamics.h"
#include "vfa/rbf_network.h"
#include "vfa/types.h"

namespace vfa {

/// The paper's q for the greedy policy (eq. 3): q(a) = V(P+(z, a)) for one state z, a forward
/// projection P+ (any vfa::Dynamics: the true model or a learned one) and a value function V
/// (an RbfNetwork over the state). The action bounds are the model's.
///
/// - Values: one StepMany for the whole batch, then one RbfNetwork::EvaluateBatch over the
///   successors that could be computed; a failed step (NaN successor) gives kUndefined.
/// - ValueAndGradient: the chain rule dq/da = (dP+/da)^T dV/dz, with dP+/da from
///   Dynamics::StepWithActionJacobian and dV/dz from RbfNetwork::Gradient.
/// - has_gradient() is true only if the model's action Jacobian is exact
///   (Dynamics::has_analytic_action_jacobian()); with the default finite-difference Jacobian the
///   gradient is still returned, but is an estimate (about 1e-6 relative accuracy at best, and
///   a one-sided difference on the bounds).
///
/// The model and the network are referenced, not copied: both must outlive this object.
/// Thread safety: as the model's (AircraftDynamics with CVODE is not thread-safe; Clone() it).
class ProjectedValue final : public ActionValue {
 public:
  /// @throws std::invalid_argument if value_function.dim() != dynamics.state_size(), or if the
  /// state has the wrong size or is not finite.
  ProjectedValue(const Dynamics& dynamics, const RbfNetwork& value_function,
                 const Eigen::VectorXd& state);

  const Box& action_bounds() const override { return dynamics_.action_bounds(); }
  const Eigen::VectorXd& state() const { return state_; }
  /// Moves to the next decision's state. @throws std::invalid_argument as the constructor.
  void set_state(const Eigen::VectorXd& state);
  /// Successors inside `region` are evaluated with `local` instead of the value function
  /// (LocalRbfNetwork(value_function, region): the same values there, much cheaper); others, and
  /// every successor after set_local(nullptr, {}), with the value function. `local` is
  /// referenced and must outlive its use. @throws std::invalid_argument on sizes.
  void set_local(const RbfNetwork* local, const Box& region);
  /// Makes q the one-step Bellman backup q(a) = reward if terminal(P+(z, a)) ends the episode,
  /// else gamma V(P+(z, a)): the backup PatternValueIteration uses, so the policy sees what a
  /// step into an ending is worth instead of V's value there (eq. 3 reads V at every successor,
  /// and V need not be low just past the end of the strip). The gradient at a terminal successor
  /// is zero. An empty `terminal` restores plain V(P+(z, a)) (gamma is then ignored). `terminal` is called from the
  /// thread that evaluates q. @throws std::invalid_argument unless 0 < gamma <= 1.
  void set_terminal(TerminalTest terminal, double gamma);

 private:
  void DoValues(const Eigen::MatrixXd& actions, Eigen::VectorXd* values) const override;
  bool DoHasGradient() const override { return dynamics_.has_analytic_action_jacobian(); }
  bool DoValueAndGradient(CRef action, double* value, Eigen::VectorXd* gradient) const override;

  const Dynamics& dynamics_;
  const RbfNetwork& value_function_;
  Eigen::VectorXd state_;
  // V at the successors (kUndefined where a step failed).
  void ComputeValues(const Eigen::MatrixXd& successors, Eigen::VectorXd* values) const;
  // Applies the terminal test to the computed successors (no-op without one).
  void BackUp(const Eigen::MatrixXd& successors, Eigen::VectorXd* values) const;

  const RbfNetwork* local_ = nullptr;
  Box local_region_;
  TerminalTest terminal_;
  double gamma_ = 1.0;
};

}  // namespace vfa
