#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "vfa/trainer.h"

namespace vfa::solvers {

/// Minimises a LeastSquaresObjective with Ceres' trust-region solver (Levenberg-Marquardt or
/// dogleg): the fit of eq. 7 as a nonlinear least-squares problem with one residual per pattern
/// and the objective's analytic Jacobian (for RbfFitObjective, eq. 19-22 chain-ruled to
/// log sigma, so sigma stays positive exactly as under Rprop).
///
/// Two problem layouts (Options::layout):
/// - kDenseBlock: one residual block holding every residual over one parameter block. Ceres calls
///   LeastSquaresObjective::EvaluateResiduals once per iteration, so a batched objective is used
///   at full speed. Suits dense Jacobians and the dense or CGNR linear solvers.
/// - kPerSample: one residual block per sample (EvaluateSample), which Ceres can evaluate on
///   num_threads threads. The Jacobian is still one dense row per sample.
/// - kSparse: one residual block per sample over only the parameter blocks the objective names
///   in SampleSupport (for an RBF fit: the neurons near the pattern, and the thresholds), so
///   the Jacobian is sparse and SPARSE_NORMAL_CHOLESKY or CGNR work on its nonzeros. The
///   support moves with the centres and widths, so the problem is rebuilt every
///   structure_update_iterations iterations; within a round, blocks outside a sample's support
///   are held at the round's starting values in that residual (their derivative is dropped).
///   This is an inexact Gauss-Newton model, exact up to the objective's support cutoff.
/// Parameter blocks come from LeastSquaresObjective::ParameterBlocks (an RBF fit: one per
/// neuron plus one of the thresholds), which also sets the block-Jacobi preconditioner of CGNR.
/// Ceres keeps only steps that lower the cost, so theta returns the best point found.
/// No Ceres header appears here: the problem is built in ceres_trainer.cc.
class CeresTrainer final : public Trainer {
 public:
  enum class Strategy { kLevenbergMarquardt, kDogleg };
  /// Ceres' LinearSolverType values that suit a general (non bundle-adjustment) problem.
  enum class LinearSolver { kDenseQr, kDenseNormalCholesky, kSparseNormalCholesky, kCgnr };
  enum class Layout { kDenseBlock, kPerSample, kSparse };

  struct Options {
    Strategy strategy = Strategy::kLevenbergMarquardt;
    /// Dense normal equations (P x P, built at O(N P^2)) are exact but scale badly with the
    /// parameter count P; CGNR only needs products with J and J^T (measured in
    /// docs/fitter_comparison.md).
    LinearSolver linear_solver = LinearSolver::kDenseNormalCholesky;
    Layout layout = Layout::kDenseBlock;
    int max_iterations = 100;             ///< Ceres' max_num_iterations.
    double function_tolerance = 1e-10;    ///< Ceres' default is 1e-6; fits want more.
    double gradient_tolerance = 1e-12;
    double parameter_tolerance = 1e-10;
    double max_seconds = 1e9;             ///< Wall-time budget (Ceres' max_solver_time_in_seconds).
    int num_threads = 1;                  ///< Ceres' evaluation and linear-algebra threads.
    int max_linear_solver_iterations = 50;  ///< CGNR only.
    /// Ceres' initial trust-region radius (1e4 in Ceres). A large one makes the first LM steps
    /// nearly Gauss-Newton.
    double initial_trust_region_radius = 1e4;
    /// kSparse: iterations between rebuilds of the sparsity structure.
    int structure_update_iterations = 10;
    /// Stop (kConvergence) when the cost falls to this or below.
    double cost_tolerance = 0.0;
    std::vector<IterationCallback> callbacks;  ///< Called after every iteration.

    bool IsValid(std::string* error) const;
  };

  /// @throws std::invalid_argument if the options are invalid.
  CeresTrainer();
  explicit CeresTrainer(Options options);
  const Options& options() const { return options_; }
  /// "ceres-lm" or "ceres-dogleg".
  std::string_view name() const override;

 private:
  TrainerSummary DoTrain(const LeastSquaresObjective& objective,
                         Eigen::VectorXd* theta) const override;
  Options options_;
};

const char* ToString(CeresTrainer::Strategy strategy);
const char* ToString(CeresTrainer::LinearSolver solver);
const char* ToString(CeresTrainer::Layout layout);
/// Parse "lm"/"dogleg", "dense-qr"/"dense-normal-cholesky"/"sparse-normal-cholesky"/"cgnr",
/// "dense-block"/"per-sample"/"sparse". @throws std::invalid_argument naming the accepted values.
CeresTrainer::Strategy CeresStrategyFromString(const std::string& name);
CeresTrainer::LinearSolver CeresLinearSolverFromString(const std::string& name);
CeresTrainer::Layout CeresLayoutFromString(const std::string& name);

}  // namespace vfa::solvers
