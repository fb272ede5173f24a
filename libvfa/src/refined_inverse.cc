#include "vfa/refined_inverse.h"

#include <cmath>
#include <sstream>
#include <utility>

#include <Eigen/QR>

#include "vfa/assert.h"

namespace vfa {

bool RefinedInverse::Options::IsValid(std::string* error) const {
  std::ostringstream why;
  if (max_iterations < 0 || max_iterations > 100) {
    why << "max_iterations must be in [0, 100], got " << max_iterations;
  } else if (!(tolerance > 0.0) || !std::isfinite(tolerance)) {
    why << "tolerance must be finite and > 0, got " << tolerance;
  } else if (!(jacobian_step > 0.0) || !(jacobian_step < 1.0)) {
    why << "jacobian_step must be in (0, 1), got " << jacobian_step;
  } else if (!scale.allFinite() || (scale.size() > 0 && !(scale.minCoeff() > 0.0))) {
    why << "every scale must be finite and > 0";
  }
  if (error != nullptr) *error = why.str();
  return why.str().empty();
}

RefinedInverse::RefinedInverse(const Dynamics& model, Options options)
    : Dynamics(model.state_size(), model.action_size(), model.time_step(), model.action_bounds()),
      model_(model.Clone()),
      options_(std::move(options)) {
  std::string error;
  VFA_THROW_UNLESS(options_.IsValid(&error), "RefinedInverse::RefinedInverse(): " << error);
  VFA_THROW_UNLESS(options_.scale.size() == 0 || options_.scale.size() == state_size(),
                   "RefinedInverse::RefinedInverse(): scale has " << options_.scale.size()
                       << " entries, the model's state has " << state_size());
  scale_ = options_.scale.size() > 0 ? options_.scale : Eigen::VectorXd::Ones(state_size());
}

std::unique_ptr<Dynamics> RefinedInverse::Clone() const {
  return std::make_unique<RefinedInverse>(*model_, options_);
}

void RefinedInverse::DoStep(CRef state, CRef action, Eigen::VectorXd* next_state) const {
  model_->Step(state, action, next_state);
}

StepStatus RefinedInverse::DoTryStep(CRef state, CRef action, Eigen::VectorXd* next_state) const {
  return model_->TryStep(state, action, next_state);
}

void RefinedInverse::DoStepMany(CRef state, const Eigen::MatrixXd& actions,
                                Eigen::MatrixXd* next_states) const {
  model_->StepMany(state, actions, next_states);
}

StepStatus RefinedInverse::DoStepWithActionJacobian(CRef state, CRef action,
                                                    Eigen::VectorXd* next_state,
                                                    Eigen::MatrixXd* jacobian) const {
  return model_->StepWithActionJacobian(state, action, next_state, jacobian);
}

bool RefinedInverse::DoHasAnalyticActionJacobian() const {
  return model_->has_analytic_action_jacobian();
}

StepBackResult RefinedInverse::DoStepBack(CRef next_state, CRef action,
                                          Eigen::VectorXd* state) const {
  const int n = state_size();
  Eigen::VectorXd z = next_state;
  if (model_->can_step_back()) {
    const StepBackResult guess = model_->StepBack(next_state, action, &z);
    if (!guess.ok) return guess;
  }
  Eigen::VectorXd forward(n), shifted(n), shifted_forward(n);
  // The Jacobian in scaled units on both sides, J_s = S^-1 J S, so that no dimension's unit
  // dominates the least-squares solve.
  Eigen::MatrixXd jacobian(n, n);
  double residual = 0.0;
  for (int iteration = 0;; ++iteration) {
    if (!z.allFinite()) return {false, "the refined predecessor is not finite"};
    const StepStatus step = model_->TryStep(z, action, &forward);
    if (!step.ok) return {false, "P+ failed on the refined predecessor: " + step.message};
    const Eigen::VectorXd scaled_residual = (forward - next_state).cwiseQuotient(scale_);
    residual = scaled_residual.cwiseAbs().maxCoeff();
    if (residual <= options_.tolerance) {
      *state = z;
      return {true, ""};
    }
    if (iteration == options_.max_iterations) break;
    for (int d = 0; d < n; ++d) {
      shifted = z;
      shifted(d) += options_.jacobian_step * scale_(d);
      const StepStatus probe = model_->TryStep(shifted, action, &shifted_forward);
      if (!probe.ok) return {false, "P+ failed near the refined predecessor: " + probe.message};
      jacobian.col(d) = (shifted_forward - forward).cwiseQuotient(scale_) / options_.jacobian_step;
    }
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(jacobian);
    if (qr.rank() < n) return {false, "P+ is singular at the refined predecessor"};
    z -= scale_.cwiseProduct(qr.solve(scaled_residual));
  }
  std::ostringstream why;
  why << "the round trip P+(P-(z', a), a) = z' left a residual of " << residual
      << " scale units after " << options_.max_iterations << " Gauss-Newton iterations (tolerance "
      << options_.tolerance << ")";
  return {false, why.str()};
}

}  // namespace vfa
