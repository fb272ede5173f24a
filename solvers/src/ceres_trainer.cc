#include "vfa/solvers/ceres_trainer.h"

#include <chrono>
#include <cmath>
#include <exception>
#include <memory>
#include <utility>

#include <ceres/ceres.h>

#include "enum_names.h"
#include "vfa/assert.h"

namespace vfa::solvers {
namespace {

using RowMajorMatrix = LeastSquaresObjective::RowMajorMatrix;

// Layout kDenseBlock: every residual in one block over the whole theta, so the objective's
// batched EvaluateResiduals runs once per Ceres evaluation.
class DenseBlockCost final : public ceres::CostFunction {
 public:
  explicit DenseBlockCost(const LeastSquaresObjective& objective) : objective_(objective) {
    set_num_residuals(objective.num_samples() * objective.residual_size());
    mutable_parameter_block_sizes()->push_back(objective.num_parameters());
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const int p = objective_.num_parameters();
    const int rows = num_residuals();
    const Eigen::Map<const Eigen::VectorXd> theta(parameters[0], p);
    Eigen::Map<Eigen::VectorXd> r(residuals, rows);
    if (jacobians == nullptr || jacobians[0] == nullptr) {
      return objective_.EvaluateResiduals(theta, r, nullptr);
    }
    Eigen::Map<RowMajorMatrix> jacobian(jacobians[0], rows, p);
    Eigen::Ref<RowMajorMatrix> jacobian_ref(jacobian);
    return objective_.EvaluateResiduals(theta, r, &jacobian_ref);
  }

 private:
  const LeastSquaresObjective& objective_;
};

// Layout kPerSample: one block per sample, which Ceres evaluates in parallel.
class SampleCost final : public ceres::CostFunction {
 public:
  SampleCost(const LeastSquaresObjective& objective, int sample)
      : objective_(objective), sample_(sample) {
    set_num_residuals(objective.residual_size());
    mutable_parameter_block_sizes()->push_back(objective.num_parameters());
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const int p = objective_.num_parameters();
    const int m = num_residuals();
    const Eigen::Map<const Eigen::VectorXd> theta(parameters[0], p);
    Eigen::Map<Eigen::VectorXd> r(residuals, m);
    if (jacobians == nullptr || jacobians[0] == nullptr) {
      return objective_.EvaluateSample(sample_, theta, r, nullptr);
    }
    // EvaluateSample writes a column-major m x p matrix; Ceres wants row-major.
    thread_local Eigen::MatrixXd jacobian;
    if (!objective_.EvaluateSample(sample_, theta, r, &jacobian)) return false;
    if (jacobian.rows() != m || jacobian.cols() != p) return false;
    Eigen::Map<RowMajorMatrix>(jacobians[0], m, p) = jacobian;
    return true;
  }

 private:
  const LeastSquaresObjective& objective_;
  int sample_;
};

// Forwards Ceres' iterations to vfa's records and callbacks. Exceptions must not cross Ceres:
// a throwing callback aborts the solve and its message is kept.
class CallbackAdapter final : public ceres::IterationCallback {
 public:
  using Clock = std::chrono::steady_clock;
  CallbackAdapter(const CeresTrainer::Options& options, TrainerSummary* summary,
                  Clock::time_point start)
      : options_(options), summary_(summary), start_(start) {}

  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    // On a rejected step Ceres reports the trial point's cost; vfa's records hold the iterate's.
    if (s.iteration == 0 || s.step_is_successful) accepted_cost_ = s.cost;
    const IterationRecord record{s.iteration, accepted_cost_, s.gradient_max_norm, elapsed};
    summary_->records.push_back(record);
    if (s.iteration == 0) return ceres::SOLVER_CONTINUE;
    if (accepted_cost_ <= options_.cost_tolerance) {
      reached_cost_tolerance_ = true;
      return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
    }
    try {
      verdict_ = RunCallbacks(options_.callbacks, record);
    } catch (const std::exception& e) {
      callback_error_ = std::string("a callback threw: ") + e.what();
      return ceres::SOLVER_ABORT;
    } catch (...) {
      callback_error_ = "a callback threw an unknown exception";
      return ceres::SOLVER_ABORT;
    }
    if (verdict_ == CallbackResult::kAbort) return ceres::SOLVER_ABORT;
    if (verdict_ == CallbackResult::kStop) return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
    return ceres::SOLVER_CONTINUE;
  }

  bool reached_cost_tolerance() const { return reached_cost_tolerance_; }
  const std::string& callback_error() const { return callback_error_; }

 private:
  const CeresTrainer::Options& options_;
  TrainerSummary* summary_;
  Clock::time_point start_;
  CallbackResult verdict_ = CallbackResult::kContinue;
  double accepted_cost_ = 0.0;
  bool reached_cost_tolerance_ = false;
  std::string callback_error_;
};

ceres::Solver::Options ToCeres(const CeresTrainer::Options& options) {
  ceres::Solver::Options out;
  out.trust_region_strategy_type = options.strategy == CeresTrainer::Strategy::kDogleg
                                       ? ceres::DOGLEG
                                       : ceres::LEVENBERG_MARQUARDT;
  switch (options.linear_solver) {
    case CeresTrainer::LinearSolver::kDenseQr: out.linear_solver_type = ceres::DENSE_QR; break;
    case CeresTrainer::LinearSolver::kDenseNormalCholesky:
      out.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
      break;
    case CeresTrainer::LinearSolver::kSparseNormalCholesky:
      out.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
      break;
    case CeresTrainer::LinearSolver::kCgnr: out.linear_solver_type = ceres::CGNR; break;
  }
  out.max_num_iterations = options.max_iterations;
  out.function_tolerance = options.function_tolerance;
  out.gradient_tolerance = options.gradient_tolerance;
  out.parameter_tolerance = options.parameter_tolerance;
  out.max_solver_time_in_seconds = options.max_seconds;
  out.num_threads = options.num_threads;
  out.max_linear_solver_iterations = options.max_linear_solver_iterations;
  out.initial_trust_region_radius = options.initial_trust_region_radius;
  out.logging_type = ceres::SILENT;
  out.minimizer_progress_to_stdout = false;
  return out;
}

TerminationType FromCeres(ceres::TerminationType type) {
  switch (type) {
    case ceres::CONVERGENCE: return TerminationType::kConvergence;
    case ceres::NO_CONVERGENCE: return TerminationType::kMaxIterations;
    case ceres::USER_SUCCESS: return TerminationType::kUserStop;
    case ceres::USER_FAILURE: return TerminationType::kUserAbort;
    case ceres::FAILURE: return TerminationType::kFailure;
  }
  return TerminationType::kFailure;
}

}  // namespace

const char* ToString(CeresTrainer::Strategy strategy) {
  switch (strategy) {
    case CeresTrainer::Strategy::kLevenbergMarquardt: return "lm";
    case CeresTrainer::Strategy::kDogleg: return "dogleg";
  }
  return "unknown";
}

const char* ToString(CeresTrainer::LinearSolver solver) {
  switch (solver) {
    case CeresTrainer::LinearSolver::kDenseQr: return "dense-qr";
    case CeresTrainer::LinearSolver::kDenseNormalCholesky: return "dense-normal-cholesky";
    case CeresTrainer::LinearSolver::kSparseNormalCholesky: return "sparse-normal-cholesky";
    case CeresTrainer::LinearSolver::kCgnr: return "cgnr";
  }
  return "unknown";
}

const char* ToString(CeresTrainer::Layout layout) {
  switch (layout) {
    case CeresTrainer::Layout::kDenseBlock: return "dense-block";
    case CeresTrainer::Layout::kPerSample: return "per-sample";
  }
  return "unknown";
}

CeresTrainer::Strategy CeresStrategyFromString(const std::string& name) {
  using S = CeresTrainer::Strategy;
  return internal::EnumFromString("CeresStrategyFromString", name,
                                  {S::kLevenbergMarquardt, S::kDogleg});
}

CeresTrainer::LinearSolver CeresLinearSolverFromString(const std::string& name) {
  using L = CeresTrainer::LinearSolver;
  return internal::EnumFromString(
      "CeresLinearSolverFromString", name,
      {L::kDenseQr, L::kDenseNormalCholesky, L::kSparseNormalCholesky, L::kCgnr});
}

CeresTrainer::Layout CeresLayoutFromString(const std::string& name) {
  using L = CeresTrainer::Layout;
  return internal::EnumFromString("CeresLayoutFromString", name,
                                  {L::kDenseBlock, L::kPerSample});
}

bool CeresTrainer::Options::IsValid(std::string* error) const {
  auto fail = [error](const std::string& why) {
    *error = "CeresTrainer::Options: " + why;
    return false;
  };
  if (max_iterations < 0) return fail("max_iterations must be >= 0");
  if (!(function_tolerance >= 0) || !(gradient_tolerance >= 0) || !(parameter_tolerance >= 0)) {
    return fail("tolerances must be >= 0");
  }
  if (!(max_seconds > 0)) return fail("max_seconds must be > 0");
  if (num_threads < 1) return fail("num_threads must be >= 1");
  if (max_linear_solver_iterations < 1) return fail("max_linear_solver_iterations must be >= 1");
  if (!(initial_trust_region_radius > 0) || !std::isfinite(initial_trust_region_radius)) {
    return fail("initial_trust_region_radius must be finite and > 0");
  }
  if (!(cost_tolerance >= 0)) return fail("cost_tolerance must be >= 0");
  if (strategy == Strategy::kDogleg && linear_solver == LinearSolver::kCgnr) {
    return fail("dogleg needs a factorising linear solver (Ceres), not cgnr");
  }
  for (const auto& callback : callbacks) {
    if (!callback) return fail("a callback is empty");
  }
  std::string ceres_error;
  if (!ToCeres(*this).IsValid(&ceres_error)) return fail("Ceres rejects them: " + ceres_error);
  return true;
}

CeresTrainer::CeresTrainer() : CeresTrainer(Options{}) {}

CeresTrainer::CeresTrainer(Options options) : options_(std::move(options)) {
  std::string error;
  VFA_THROW_UNLESS(options_.IsValid(&error), "CeresTrainer::CeresTrainer(): " << error);
}

std::string_view CeresTrainer::name() const {
  return options_.strategy == Strategy::kDogleg ? "ceres-dogleg" : "ceres-lm";
}

TrainerSummary CeresTrainer::DoTrain(const LeastSquaresObjective& objective,
                                     Eigen::VectorXd* theta) const {
  const auto start = CallbackAdapter::Clock::now();
  TrainerSummary summary;

  ceres::Problem::Options problem_options;
  problem_options.enable_fast_removal = false;
  ceres::Problem problem(problem_options);
  if (options_.layout == Layout::kDenseBlock) {
    problem.AddResidualBlock(new DenseBlockCost(objective), nullptr, theta->data());
  } else {
    for (int i = 0; i < objective.num_samples(); ++i) {
      problem.AddResidualBlock(new SampleCost(objective, i), nullptr, theta->data());
    }
  }

  ceres::Solver::Options solver_options = ToCeres(options_);
  CallbackAdapter adapter(options_, &summary, start);
  solver_options.callbacks.push_back(&adapter);
  ceres::Solver::Summary ceres_summary;
  ceres::Solve(solver_options, &problem, &ceres_summary);

  summary.termination = FromCeres(ceres_summary.termination_type);
  summary.message = ceres_summary.message;
  if (adapter.reached_cost_tolerance()) {
    summary.termination = TerminationType::kConvergence;
    summary.message = "cost below cost_tolerance";
  } else if (!adapter.callback_error().empty()) {
    summary.termination = TerminationType::kUserAbort;
    summary.message = adapter.callback_error();
  }
  summary.initial_cost = ceres_summary.initial_cost;
  summary.final_cost = ceres_summary.final_cost;
  summary.iterations = ceres_summary.num_successful_steps + ceres_summary.num_unsuccessful_steps;
  summary.total_seconds =
      std::chrono::duration<double>(CallbackAdapter::Clock::now() - start).count();
  return summary;
}

}  // namespace vfa::solvers
