#include "vfa/learned_projection.h"

#include <utility>

#include "vfa/assert.h"

namespace vfa {

LearnedProjection::LearnedProjection(ProjectionNetwork forward,
                                     std::optional<ProjectionNetwork> inverse)
    : Dynamics(forward.state_size(), forward.action_size(), forward.time_step(),
               forward.action_bounds()),
      forward_(std::move(forward)),
      inverse_(std::move(inverse)) {
  VFA_THROW_UNLESS(forward_.direction() == ProjectionNetwork::Direction::kForward,
                   "LearnedProjection::LearnedProjection(): the first network is not a forward "
                   "projection (P+)");
  if (!inverse_) return;
  VFA_THROW_UNLESS(inverse_->direction() == ProjectionNetwork::Direction::kInverse,
                   "LearnedProjection::LearnedProjection(): the second network is not an "
                   "inverse projection (P-)");
  VFA_THROW_UNLESS(inverse_->state_size() == forward_.state_size() &&
                       inverse_->action_size() == forward_.action_size() &&
                       inverse_->time_step() == forward_.time_step() &&
                       inverse_->action_bounds().lower == forward_.action_bounds().lower &&
                       inverse_->action_bounds().upper == forward_.action_bounds().upper,
                   "LearnedProjection::LearnedProjection(): P+ and P- differ in sizes, time "
                   "step or action bounds");
}

LearnedProjection LearnedProjection::Load(const std::string& forward_path,
                                          const std::string& inverse_path) {
  ProjectionNetwork forward = ProjectionNetwork::Load(forward_path);
  if (inverse_path.empty()) return LearnedProjection(std::move(forward));
  return LearnedProjection(std::move(forward), ProjectionNetwork::Load(inverse_path));
}

const ProjectionNetwork& LearnedProjection::inverse() const {
  VFA_THROW_LOGIC_UNLESS(inverse_.has_value(),
                         "LearnedProjection::inverse(): this model has no inverse network");
  return *inverse_;
}

std::unique_ptr<Dynamics> LearnedProjection::Clone() const {
  return std::make_unique<LearnedProjection>(*this);
}

void LearnedProjection::DoStep(CRef state, CRef action, Eigen::VectorXd* next_state) const {
  *next_state = forward_.Predict(state, action);
}

void LearnedProjection::DoStepMany(CRef state, const Eigen::MatrixXd& actions,
                                   Eigen::MatrixXd* next_states) const {
  forward_.PredictMany(state, actions, next_states);
}

StepStatus LearnedProjection::DoStepWithActionJacobian(CRef state, CRef action,
                                                       Eigen::VectorXd* next_state,
                                                       Eigen::MatrixXd* jacobian) const {
  forward_.PredictWithActionJacobian(state, action, next_state, jacobian);
  if (!next_state->allFinite()) return {false, "the learned successor is not finite"};
  return {true, ""};
}

StepBackResult LearnedProjection::DoStepBack(CRef next_state, CRef action,
                                             Eigen::VectorXd* state) const {
  *state = inverse_->Predict(next_state, action);
  if (!state->allFinite()) return {false, "the learned predecessor is not finite"};
  return {true, ""};
}

}  // namespace vfa
