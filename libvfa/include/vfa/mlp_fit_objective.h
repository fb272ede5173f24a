#pragma once

#include <Eigen/Core>

#include "vfa/least_squares_objective.h"
#include "vfa/mlp.h"

namespace vfa {

/// Fits an Mlp to (input, target) pairs: residual r_i = (f(x_i) - y_i) / output_scale, in the
/// network's normalised output units (mlp.h), over all parameters theta = Mlp::parameters().
/// residual_size() is the output size. EvaluateCostAndGradient is one batched forward and
/// backward pass over all samples (what full-batch Rprop calls); EvaluateSample gives the same
/// residual and its exact per-sample Jacobian, EvaluateResiduals all of them batched (Ceres).
/// Thread-safe (const methods do not mutate).
class MlpFitObjective final : public LeastSquaresObjective {
 public:
  /// `mlp` gives the structure and normalisation (its parameters are ignored); inputs are
  /// input_size x n and targets output_size x n, raw units. The objective keeps copies.
  /// @throws std::invalid_argument on size mismatches, n < 1 or non-finite data.
  MlpFitObjective(const Mlp& mlp, Eigen::MatrixXd inputs, Eigen::MatrixXd targets);

  int num_parameters() const override { return mlp_.num_parameters(); }
  int num_samples() const override { return static_cast<int>(inputs_.cols()); }
  int residual_size() const override { return mlp_.output_size(); }
  bool EvaluateSample(int i, CRef theta, Eigen::Ref<Eigen::VectorXd> residual,
                      Eigen::MatrixXd* jacobian) const override;
  bool EvaluateCostAndGradient(CRef theta, double* cost, Eigen::VectorXd* gradient) const override;
  /// All residuals and the row-major Jacobian in one batched pass (Mlp::NormalizedResiduals);
  /// equal to the base class's EvaluateSample loop. What the Ceres dense-block layout calls.
  bool EvaluateResiduals(CRef theta, Eigen::Ref<Eigen::VectorXd> residuals,
                         Eigen::Ref<RowMajorMatrix>* jacobian) const override;

  const Mlp& mlp() const { return mlp_; }
  const Eigen::MatrixXd& inputs() const { return inputs_; }
  const Eigen::MatrixXd& targets() const { return targets_; }

 private:
  Mlp mlp_;
  Eigen::MatrixXd inputs_;
  Eigen::MatrixXd targets_;
};

}  // namespace vfa
