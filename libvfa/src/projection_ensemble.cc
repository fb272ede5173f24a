#include "vfa/projection_ensemble.h"

#include <stdexcept>
#include <string>
#include <utility>

#include "vfa/assert.h"

namespace vfa {
namespace {

const LearnedProjection& First(const std::vector<std::shared_ptr<const LearnedProjection>>& m) {
  VFA_THROW_UNLESS(!m.empty(), "ProjectionEnsemble::ProjectionEnsemble(): no members");
  VFA_THROW_UNLESS(m.front() != nullptr,
                   "ProjectionEnsemble::ProjectionEnsemble(): member 0 is null");
  return *m.front();
}

}  // namespace

ProjectionEnsemble::ProjectionEnsemble(
    std::vector<std::shared_ptr<const LearnedProjection>> members)
    : Dynamics(First(members).state_size(), First(members).action_size(),
               First(members).time_step(), First(members).action_bounds()),
      members_(std::move(members)) {
  for (std::size_t m = 0; m < members_.size(); ++m) {
    VFA_THROW_UNLESS(members_[m] != nullptr,
                     "ProjectionEnsemble::ProjectionEnsemble(): member " << m << " is null");
    const LearnedProjection& p = *members_[m];
    VFA_THROW_UNLESS(p.state_size() == state_size() && p.action_size() == action_size() &&
                         p.time_step() == time_step() &&
                         p.action_bounds().lower == action_bounds().lower &&
                         p.action_bounds().upper == action_bounds().upper,
                     "ProjectionEnsemble::ProjectionEnsemble(): member "
                         << m << " differs from member 0 in sizes, time step or action bounds");
    can_step_back_ = can_step_back_ && p.has_inverse();
  }
}

const LearnedProjection& ProjectionEnsemble::member(int m) const {
  if (m < 0 || m >= size()) {
    throw std::out_of_range("ProjectionEnsemble::member(): index " + std::to_string(m) +
                            " of " + std::to_string(size()) + " members");
  }
  return *members_[static_cast<std::size_t>(m)];
}

std::unique_ptr<Dynamics> ProjectionEnsemble::Clone() const {
  return std::make_unique<ProjectionEnsemble>(*this);
}

// The hooks call the members' networks, not their public Dynamics methods: the arguments were
// checked once by this ensemble's public method. A member's non-finite prediction makes the mean
// non-finite, which is how a failed step shows.
void ProjectionEnsemble::DoStep(CRef state, CRef action, Eigen::VectorXd* next_state) const {
  next_state->setZero(state_size());
  for (const auto& m : members_) *next_state += m->forward().Predict(state, action);
  *next_state /= static_cast<double>(members_.size());
}

void ProjectionEnsemble::DoStepMany(CRef state, const Eigen::MatrixXd& actions,
                                    Eigen::MatrixXd* next_states) const {
  Eigen::MatrixXd one;
  next_states->setZero(state_size(), actions.cols());
  for (const auto& m : members_) {
    m->forward().PredictMany(state, actions, &one);
    *next_states += one;
  }
  *next_states /= static_cast<double>(members_.size());
}

StepStatus ProjectionEnsemble::DoStepWithActionJacobian(CRef state, CRef action,
                                                        Eigen::VectorXd* next_state,
                                                        Eigen::MatrixXd* jacobian) const {
  Eigen::VectorXd one;
  Eigen::MatrixXd one_jacobian;
  next_state->setZero(state_size());
  jacobian->setZero(state_size(), action_size());
  for (const auto& m : members_) {
    m->forward().PredictWithActionJacobian(state, action, &one, &one_jacobian);
    *next_state += one;
    *jacobian += one_jacobian;
  }
  const double count = static_cast<double>(members_.size());
  *next_state /= count;
  *jacobian /= count;
  if (!next_state->allFinite()) return {false, "the learned successor is not finite"};
  return {true, ""};
}

StepBackResult ProjectionEnsemble::DoStepBack(CRef next_state, CRef action,
                                              Eigen::VectorXd* state) const {
  state->setZero(state_size());
  for (const auto& m : members_) *state += m->inverse().Predict(next_state, action);
  *state /= static_cast<double>(members_.size());
  if (!state->allFinite()) return {false, "the learned predecessor is not finite"};
  return {true, ""};
}

}  // namespace vfa
