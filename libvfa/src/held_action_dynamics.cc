#include "vfa/held_action_dynamics.h"

#include <memory>

#include "vfa/assert.h"

namespace vfa {
namespace {

int CheckedSteps(int steps) {
  VFA_THROW_UNLESS(steps >= 1, "HeldActionDynamics::HeldActionDynamics(): steps is " << steps
                                                                                     << ", expected >= 1");
  return steps;
}

}  // namespace

HeldActionDynamics::HeldActionDynamics(const Dynamics& base, int steps)
    : Dynamics(base.state_size(), base.action_size(), base.time_step() * CheckedSteps(steps),
               base.action_bounds()),
      base_(base.Clone()),
      steps_(steps) {}

std::unique_ptr<Dynamics> HeldActionDynamics::Clone() const {
  return std::make_unique<HeldActionDynamics>(*base_, steps_);
}

void HeldActionDynamics::DoStep(CRef state, CRef action, Eigen::VectorXd* next_state) const {
  Eigen::VectorXd z = state;
  for (int k = 0; k < steps_; ++k) {
    if (!z.allFinite()) break;  // a failed step: Step would refuse the NaN state
    base_->Step(z, action, next_state);
    z = *next_state;
  }
  *next_state = z;
}

void HeldActionDynamics::DoStepMany(CRef state, const Eigen::MatrixXd& actions,
                                    Eigen::MatrixXd* next_states) const {
  base_->StepMany(state, actions, next_states);
  Eigen::VectorXd next;
  for (int k = 1; k < steps_; ++k) {
    for (Eigen::Index j = 0; j < actions.cols(); ++j) {
      if (!next_states->col(j).allFinite()) continue;
      base_->Step(next_states->col(j), actions.col(j), &next);
      next_states->col(j) = next;
    }
  }
}

}  // namespace vfa
