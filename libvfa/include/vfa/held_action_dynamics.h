#pragma once

#include <memory>

#include <Eigen/Core>

#include "vfa/dynamics.h"
#include "vfa/types.h"

namespace vfa {

/// A model's step repeated `steps` times with the same action: x+ = P+(...P+(x, u)..., u), the
/// model of a decision held for `steps` time steps. A greedy policy over this model
/// (ProjectedValue with it) looks `steps` steps ahead along each candidate action, where one
/// step may move the state too little for V to tell the candidates apart.
///
/// The intermediate states are not checked for the task's endings (only the last one is, if the
/// caller does so). A failed intermediate step gives a NaN successor. There is no inverse
/// (can_step_back() is false), and the action Jacobian is the base class's finite difference.
/// Thread safety: as the base model's; Clone() clones it.
class HeldActionDynamics final : public Dynamics {
 public:
  /// Clones `base`. @throws std::invalid_argument unless steps >= 1.
  HeldActionDynamics(const Dynamics& base, int steps);

  int steps() const { return steps_; }
  const Dynamics& base() const { return *base_; }
  std::unique_ptr<Dynamics> Clone() const override;

 private:
  void DoStep(CRef state, CRef action, Eigen::VectorXd* next_state) const override;
  // The first step is one batched base StepMany; later steps go column by column.
  void DoStepMany(CRef state, const Eigen::MatrixXd& actions,
                  Eigen::MatrixXd* next_states) const override;

  std::unique_ptr<Dynamics> base_;
  int steps_;
};

}  // namespace vfa
