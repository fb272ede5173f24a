#include "vfa/dynamics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "vfa/assert.h"

namespace vfa {

Dynamics::Dynamics(int state_size, int action_size, double time_step, Box action_bounds)
    : state_size_(state_size),
      action_size_(action_size),
      time_step_(time_step),
      action_bounds_(std::move(action_bounds)) {
  VFA_THROW_UNLESS(state_size >= 1 && action_size >= 1,
                   "Dynamics::Dynamics(): state and action sizes must be >= 1");
  VFA_THROW_UNLESS(time_step > 0 && std::isfinite(time_step),
                   "Dynamics::Dynamics(): time_step must be finite and > 0");
  std::string error;
  VFA_THROW_UNLESS(action_bounds_.IsValid(&error),
                   "Dynamics::Dynamics(): invalid action bounds: " << error);
  VFA_THROW_UNLESS(action_bounds_.dim() == action_size,
                   "Dynamics::Dynamics(): action bounds have dimension "
                       << action_bounds_.dim() << ", expected " << action_size);
}

void Dynamics::CheckArguments(const char* method, CRef state, CRef action, const void* out) const {
  VFA_THROW_UNLESS(out != nullptr, "Dynamics::" << method << "(): output is null");
  VFA_THROW_UNLESS(state.size() == state_size_, "Dynamics::" << method << "(): state has size "
                                                             << state.size() << ", expected "
                                                             << state_size_);
  VFA_THROW_UNLESS(action.size() == action_size_, "Dynamics::" << method
                                                               << "(): action has size "
                                                               << action.size() << ", expected "
                                                               << action_size_);
  VFA_THROW_UNLESS(state.allFinite(), "Dynamics::" << method << "(): state is not finite");
  VFA_THROW_UNLESS(action.allFinite(), "Dynamics::" << method << "(): action is not finite");
  VFA_THROW_UNLESS(action_bounds_.Contains(action),
                   "Dynamics::" << method << "(): action is outside the action bounds");
}

void Dynamics::Step(CRef state, CRef action, Eigen::VectorXd* next_state) const {
  CheckArguments("Step", state, action, next_state);
  DoStep(state, action, next_state);
}

StepStatus Dynamics::TryStep(CRef state, CRef action, Eigen::VectorXd* next_state) const {
  CheckArguments("TryStep", state, action, next_state);
  return DoTryStep(state, action, next_state);
}

StepStatus Dynamics::DoTryStep(CRef state, CRef action, Eigen::VectorXd* next_state) const {
  DoStep(state, action, next_state);
  if (!next_state->allFinite()) return {false, "the successor state is not finite"};
  return {true, ""};
}

void Dynamics::StepMany(CRef state, const Eigen::MatrixXd& actions,
                        Eigen::MatrixXd* next_states) const {
  VFA_THROW_UNLESS(actions.rows() == action_size_,
                   "Dynamics::StepMany(): actions have " << actions.rows() << " rows, expected "
                                                          << action_size_);
  // Checked here too: with zero columns the loop below checks nothing.
  VFA_THROW_UNLESS(next_states != nullptr, "Dynamics::StepMany(): output is null");
  for (Eigen::Index j = 0; j < actions.cols(); ++j) {
    CheckArguments("StepMany", state, actions.col(j), next_states);
  }
  next_states->resize(state_size_, actions.cols());
  DoStepMany(state, actions, next_states);
}

void Dynamics::DoStepMany(CRef state, const Eigen::MatrixXd& actions,
                          Eigen::MatrixXd* next_states) const {
  Eigen::VectorXd next(state_size_);
  for (Eigen::Index j = 0; j < actions.cols(); ++j) {
    if (DoTryStep(state, actions.col(j), &next).ok) {
      next_states->col(j) = next;
    } else {
      next_states->col(j).setConstant(std::numeric_limits<double>::quiet_NaN());
    }
  }
}

StepStatus Dynamics::StepWithActionJacobian(CRef state, CRef action, Eigen::VectorXd* next_state,
                                            Eigen::MatrixXd* jacobian) const {
  CheckArguments("StepWithActionJacobian", state, action, next_state);
  VFA_THROW_UNLESS(jacobian != nullptr, "Dynamics::StepWithActionJacobian(): jacobian is null");
  jacobian->resize(state_size_, action_size_);
  return DoStepWithActionJacobian(state, action, next_state, jacobian);
}

StepStatus Dynamics::DoStepWithActionJacobian(CRef state, CRef action,
                                              Eigen::VectorXd* next_state,
                                              Eigen::MatrixXd* jacobian) const {
  StepStatus status = DoTryStep(state, action, next_state);
  if (!status.ok) return status;
  Eigen::VectorXd perturbed = action;
  Eigen::VectorXd plus(state_size_), minus(state_size_);
  for (int k = 0; k < action_size_; ++k) {
    const double lo = action_bounds_.lower[k], hi = action_bounds_.upper[k];
    const double h = 1e-6 * (hi - lo);
    if (h == 0.0) {  // A fixed action component: nothing to differentiate.
      jacobian->col(k).setZero();
      continue;
    }
    // Stay inside the bounds: the model may be undefined outside them.
    const double a_plus = std::min(action[k] + h, hi);
    const double a_minus = std::max(action[k] - h, lo);
    perturbed[k] = a_plus;
    status = DoTryStep(state, perturbed, &plus);
    if (!status.ok) return status;
    perturbed[k] = a_minus;
    status = DoTryStep(state, perturbed, &minus);
    if (!status.ok) return status;
    perturbed[k] = action[k];
    jacobian->col(k) = (plus - minus) / (a_plus - a_minus);
  }
  return {true, ""};
}

StepBackResult Dynamics::StepBack(CRef next_state, CRef action, Eigen::VectorXd* state) const {
  CheckArguments("StepBack", next_state, action, state);
  VFA_THROW_LOGIC_UNLESS(can_step_back(),
                         "Dynamics::StepBack(): this model has no inverse state projection");
  return DoStepBack(next_state, action, state);
}

StepBackResult Dynamics::DoStepBack(CRef, CRef, Eigen::VectorXd*) const {
  return {false, "not implemented"};
}

}  // namespace vfa
