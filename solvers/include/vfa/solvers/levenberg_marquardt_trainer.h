#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "vfa/trainer.h"

namespace vfa::solvers {

/// vfa's own Levenberg-Marquardt on the objective's normal equations
/// (LeastSquaresObjective::EvaluateNormalEquations): each step solves
/// (J^T J + lambda D) delta = -J^T r by a dense Cholesky factorisation, D = diag(J^T J) clamped
/// below (Marquardt's scaling), and adapts lambda by the ratio of actual to predicted decrease
/// (Nielsen's rule). Where CeresTrainer hands Ceres the Jacobian, this trainer lets the objective
/// form J^T J itself: an RBF fit accumulates it over each pattern's nearby neurons only, and
/// the factorisation runs in vfa's own (native-ISA) Eigen. See docs/fitter_comparison.md.
/// The cost and gradient are the objective's exact ones, so a step is accepted only if the
/// true cost falls; theta returns the best point found.
class LevenbergMarquardtTrainer final : public Trainer {
 public:
  /// How each damped step is solved: exactly (dense Cholesky), or approximately by
  /// diagonally preconditioned conjugate gradients, stopped after max_cg_iterations or at
  /// relative residual cg_tolerance (an inexact, truncated step, as Ceres' CGNR takes).
  enum class LinearSolver { kCholesky, kConjugateGradient };

  struct Options {
    int max_iterations = 100;           ///< Steps tried (accepted or not).
    /// kConjugateGradient by default: on the RBF fits measured (docs/fitter_comparison.md)
    /// truncated steps make much faster progress than exact ones.
    LinearSolver linear_solver = LinearSolver::kConjugateGradient;
    int max_cg_iterations = 50;
    double cg_tolerance = 0.1;
    double initial_lambda = 1e-3;       ///< lambda_0, relative to D.
    double min_diagonal = 1e-12;        ///< Lower clamp of D's entries (relative to max D).
    double function_tolerance = 1e-10;  ///< Stop when |delta C| / C falls below on an accepted step.
    double gradient_tolerance = 1e-12;  ///< Stop when max |J^T r| falls to this.
    double parameter_tolerance = 1e-12; ///< Stop when |delta| <= tol (|theta| + tol).
    double cost_tolerance = 0.0;        ///< Stop when the cost falls to this or below.
    double max_seconds = 1e9;           ///< Wall-time budget.
    std::vector<IterationCallback> callbacks;  ///< After every step.

    bool IsValid(std::string* error) const;
  };

  /// @throws std::invalid_argument if the options are invalid.
  LevenbergMarquardtTrainer();
  explicit LevenbergMarquardtTrainer(Options options);
  const Options& options() const { return options_; }
  std::string_view name() const override { return "lm"; }

 private:
  TrainerSummary DoTrain(const LeastSquaresObjective& objective,
                         Eigen::VectorXd* theta) const override;
  Options options_;
};

}  // namespace vfa::solvers
