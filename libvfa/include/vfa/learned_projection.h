#pragma once

#include <memory>
#include <optional>
#include <string>

#include "vfa/dynamics.h"
#include "vfa/projection_network.h"

namespace vfa {

/// Learned projections as a vfa::Dynamics, so experiments can use the learned or the true model
/// by name: Step is the learned P+ (a forward ProjectionNetwork) and, when an inverse network is
/// given, StepBack is the learned P- and can_step_back() is true. This pairing is what both
/// consumers want: backward exploration calls StepBack from the target, the greedy policy calls
/// StepMany / StepWithActionJacobian on candidate actions.
///
/// Step never fails by itself (an MLP is defined everywhere); a non-finite prediction is
/// reported by TryStep / StepBack as !ok. StepMany is one batched MLP pass;
/// StepWithActionJacobian is analytic. Immutable and thread-safe.
class LearnedProjection final : public Dynamics {
 public:
  /// @throws std::invalid_argument if `forward` is not kForward, `inverse` is not kInverse, or
  /// their sizes, time steps or action bounds differ.
  explicit LearnedProjection(ProjectionNetwork forward,
                             std::optional<ProjectionNetwork> inverse = std::nullopt);

  /// Loads P+ from forward_path and, unless inverse_path is empty, P- from inverse_path.
  /// @throws std::runtime_error on a file error, std::invalid_argument if they do not match.
  static LearnedProjection Load(const std::string& forward_path,
                                const std::string& inverse_path = "");

  const ProjectionNetwork& forward() const { return forward_; }
  bool has_inverse() const { return inverse_.has_value(); }
  /// @throws std::logic_error unless has_inverse().
  const ProjectionNetwork& inverse() const;

  std::unique_ptr<Dynamics> Clone() const override;

 private:
  void DoStep(CRef state, CRef action, Eigen::VectorXd* next_state) const override;
  void DoStepMany(CRef state, const Eigen::MatrixXd& actions,
                  Eigen::MatrixXd* next_states) const override;
  StepStatus DoStepWithActionJacobian(CRef state, CRef action, Eigen::VectorXd* next_state,
                                      Eigen::MatrixXd* jacobian) const override;
  bool DoHasAnalyticActionJacobian() const override { return true; }
  bool DoCanStepBack() const override { return inverse_.has_value(); }
  StepBackResult DoStepBack(CRef next_state, CRef action, Eigen::VectorXd* state) const override;

  ProjectionNetwork forward_;
  std::optional<ProjectionNetwork> inverse_;
};

}  // namespace vfa
