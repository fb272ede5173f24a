#pragma once

#include <memory>
#include <string>

#include <Eigen/Core>

#include "vfa/dynamics.h"
#include "vfa/types.h"

namespace vfa {

/// A model whose inverse step agrees with its own forward step: StepBack(z', a) starts from the
/// model's P-(z', a) (or from z' itself if the model has no P-) and takes Gauss-Newton steps on
/// r(z) = P+(z, a) - z' until P+ maps the predecessor back onto z'. Step, StepMany and the action
/// Jacobian are the model's own.
///
/// Why: backward exploration walks back with P- alone and the greedy policy follows the value
/// function through P+. With learned projections the two are separate networks whose errors
/// differ, so the backward trajectories can be ones P+ does not fly; which P- a pair draws
/// decides most of the landings (docs/autoland_sessions.md, "The projection draw"). Refined this way, every
/// backward step is a step of the model the policy plans with.
///
/// The state Jacobian dP+/dz is a forward difference (state_size extra P+ steps per iteration).
/// Convergence is measured per dimension in units of `scale`: max_d |r_d| / scale_d <= tolerance.
/// A predecessor that has not converged after max_iterations (or whose Jacobian is singular)
/// is reported as !ok, like a missing predecessor, so callers treat it as an inadmissible step;
/// with max_iterations = 0 this is a pure round-trip check of the model's P-.
/// Thread safety: as the model's; Clone() clones it.
class RefinedInverse final : public Dynamics {
 public:
  struct Options {
    /// Gauss-Newton iterations after P-'s guess; 0 = only check the round trip.
    int max_iterations = 3;
    /// Accepted round-trip residual, per dimension in units of `scale`.
    double tolerance = 1e-4;
    /// The unit of each state dimension (all > 0), e.g. its range; empty = 1 for every dimension.
    Eigen::VectorXd scale;
    /// The forward-difference step of the Jacobian, in units of `scale`.
    double jacobian_step = 1e-6;

    bool IsValid(std::string* error) const;
  };

  /// Clones `model`. @throws std::invalid_argument unless options.IsValid() and `scale` is empty
  /// or has the model's state size.
  RefinedInverse(const Dynamics& model, Options options);

  const Dynamics& model() const { return *model_; }
  const Options& options() const { return options_; }
  std::unique_ptr<Dynamics> Clone() const override;

 private:
  void DoStep(CRef state, CRef action, Eigen::VectorXd* next_state) const override;
  StepStatus DoTryStep(CRef state, CRef action, Eigen::VectorXd* next_state) const override;
  void DoStepMany(CRef state, const Eigen::MatrixXd& actions,
                  Eigen::MatrixXd* next_states) const override;
  StepStatus DoStepWithActionJacobian(CRef state, CRef action, Eigen::VectorXd* next_state,
                                      Eigen::MatrixXd* jacobian) const override;
  bool DoHasAnalyticActionJacobian() const override;
  bool DoCanStepBack() const override { return true; }
  StepBackResult DoStepBack(CRef next_state, CRef action, Eigen::VectorXd* state) const override;

  std::unique_ptr<Dynamics> model_;
  Options options_;
  Eigen::VectorXd scale_;  // options_.scale, or ones
};

}  // namespace vfa
