#pragma once

#include <memory>
#include <string>

#include <Eigen/Core>

#include "vfa/types.h"

namespace vfa {

/// Outcome of a step that can fail as an algorithm outcome (not a caller mistake): a forward step
/// whose integrator fails (TryStep), or an inverse step for which no predecessor exists (StepBack).
/// Backward exploration treats "no predecessor" as a normal event, not an error.
struct StepStatus {
  bool ok = false;       ///< The output was computed and written.
  std::string message;   ///< Why not, when !ok (e.g. a CVODE flag name).
};
/// The inverse step's outcome (the name used by the learning code).
using StepBackResult = StepStatus;

/// A discrete-time model x+ = P+(x, u) (the paper's forward projection, eq. 4) with an optional
/// inverse state projection x = P-(x+, u) (eq. 1), in OMPL's propagate / canPropagateBackward
/// vocabulary. The public methods check sizes and finiteness; subclasses implement the Do* hooks
/// (NVI). Unless a subclass says otherwise, const methods are not guaranteed thread-safe:
/// Clone() one per thread.
class Dynamics {
 public:
  virtual ~Dynamics() = default;

  int state_size() const { return state_size_; }
  int action_size() const { return action_size_; }
  double time_step() const { return time_step_; }  ///< [s]
  /// The admissible actions.
  const Box& action_bounds() const { return action_bounds_; }

  /// P+: writes the successor of (state, action). @throws std::invalid_argument on a size
  /// mismatch, a null output, a non-finite input or an action outside action_bounds().
  /// If the model can fail (e.g. an integrator error), Step writes NaN to *next_state; use
  /// TryStep to learn why.
  void Step(CRef state, CRef action, Eigen::VectorXd* next_state) const;
  /// As Step, but reports a failed step (e.g. CVODE's flag name) instead of writing NaN silently.
  /// @throws std::invalid_argument as Step.
  StepStatus TryStep(CRef state, CRef action, Eigen::VectorXd* next_state) const;

  /// P+ for one state and many actions (the columns of `actions`), as the greedy policy needs it
  /// for its candidate actions. Column j of *next_states is Step(state, actions.col(j)); a failed
  /// step gives a NaN column. Models with a batched evaluation (learned projections) override the
  /// hook; the default loops over Step. @throws std::invalid_argument as Step, for any column.
  void StepMany(CRef state, const Eigen::MatrixXd& actions, Eigen::MatrixXd* next_states) const;

  /// d P+(state, action) / d action (state_size x action_size) and the successor itself.
  /// Models with an analytic derivative (learned projections) override the hook; the default is
  /// central differences with step 1e-6 times the width of each action bound, one-sided where a
  /// central step would leave the bounds. Returns the step's status; on failure the Jacobian is
  /// unspecified. @throws std::invalid_argument as Step, or if either output is null.
  StepStatus StepWithActionJacobian(CRef state, CRef action, Eigen::VectorXd* next_state,
                                    Eigen::MatrixXd* jacobian) const;
  /// True if StepWithActionJacobian is exact (a model-provided derivative) rather than the
  /// default finite-difference estimate. Gradient-based action maximisers use it to decide
  /// whether the chain rule through P+ is trustworthy (vfa::ProjectedValue::has_gradient()).
  bool has_analytic_action_jacobian() const { return DoHasAnalyticActionJacobian(); }

  /// True if StepBack is available.
  bool can_step_back() const { return DoCanStepBack(); }
  /// P-: writes the predecessor of next_state under action, if one exists.
  /// @throws std::invalid_argument as Step, and std::logic_error unless can_step_back().
  StepBackResult StepBack(CRef next_state, CRef action, Eigen::VectorXd* state) const;

  virtual std::unique_ptr<Dynamics> Clone() const = 0;

 protected:
  Dynamics(int state_size, int action_size, double time_step, Box action_bounds);

 private:
  void CheckArguments(const char* method, CRef state, CRef action, const void* out) const;
  virtual void DoStep(CRef state, CRef action, Eigen::VectorXd* next_state) const = 0;
  // Default: DoStep, then ok unless the output is non-finite.
  virtual StepStatus DoTryStep(CRef state, CRef action, Eigen::VectorXd* next_state) const;
  virtual void DoStepMany(CRef state, const Eigen::MatrixXd& actions,
                          Eigen::MatrixXd* next_states) const;
  virtual StepStatus DoStepWithActionJacobian(CRef state, CRef action,
                                              Eigen::VectorXd* next_state,
                                              Eigen::MatrixXd* jacobian) const;
  // Overridden together with DoStepWithActionJacobian by models with an exact derivative.
  virtual bool DoHasAnalyticActionJacobian() const { return false; }
  virtual bool DoCanStepBack() const { return false; }
  virtual StepBackResult DoStepBack(CRef next_state, CRef action, Eigen::VectorXd* state) const;

  int state_size_;
  int action_size_;
  double time_step_;
  Box action_bounds_;
};

}  // namespace vfa
