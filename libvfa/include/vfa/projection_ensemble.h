#pragma once

#include <memory>
#include <vector>

#include "vfa/dynamics.h"
#include "vfa/learned_projection.h"

namespace vfa {

/// The mean of several independently learned projections as one vfa::Dynamics:
/// P+(z, a) = (1/M) sum_m P+_m(z, a) and, when every member has an inverse network,
/// P-(z', a) = (1/M) sum_m P-_m(z', a).
///
/// Why: a value function built and followed through one learned model is fitted to that model's
/// own errors, and those differ from one training of the networks to the next. Averaging
/// members trained from different seeds keeps what they agree on and shrinks what is particular
/// to one of them (the usual cure for a planner exploiting one model's errors).
///
/// The action Jacobian is the mean of the members' analytic Jacobians. A step fails (TryStep,
/// StepBack: !ok) if any member's prediction is not finite. Immutable and thread-safe.
class ProjectionEnsemble final : public Dynamics {
 public:
  /// @throws std::invalid_argument if `members` is empty, holds a null pointer, or its members
  /// differ in sizes, time step or action bounds.
  explicit ProjectionEnsemble(std::vector<std::shared_ptr<const LearnedProjection>> members);

  int size() const { return static_cast<int>(members_.size()); }
  /// @throws std::out_of_range unless 0 <= m < size().
  const LearnedProjection& member(int m) const;

  std::unique_ptr<Dynamics> Clone() const override;

 private:
  void DoStep(CRef state, CRef action, Eigen::VectorXd* next_state) const override;
  void DoStepMany(CRef state, const Eigen::MatrixXd& actions,
                  Eigen::MatrixXd* next_states) const override;
  StepStatus DoStepWithActionJacobian(CRef state, CRef action, Eigen::VectorXd* next_state,
                                      Eigen::MatrixXd* jacobian) const override;
  bool DoHasAnalyticActionJacobian() const override { return true; }
  bool DoCanStepBack() const override { return can_step_back_; }
  StepBackResult DoStepBack(CRef next_state, CRef action, Eigen::VectorXd* state) const override;

  std::vector<std::shared_ptr<const LearnedProjection>> members_;
  bool can_step_back_ = true;
};

}  // namespace vfa
