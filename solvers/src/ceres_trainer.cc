#include "vfa/solvers/ceres_trainer.h"

#include <chrono>
#include <cmath>
#include <exception>
#include <memory>
#include <algorithm>
#include <vector>
#include <utility>

#include <ceres/ceres.h>

#include "enum_names.h"
#include "vfa/assert.h"

namespace vfa::solvers {
namespace {

using RowMajorMatrix = LeastSquaresObjective::RowMajorMatrix;

// Ceres sees theta permuted block by block (the objective's ParameterBlocks need not be
// contiguous in theta): block k lives at x[offsets[k] .. offsets[k] + blocks[k].size()).
struct BlockLayout {
  explicit BlockLayout(std::vector<std::vector<int>> parameter_blocks)
      : blocks(std::move(parameter_blocks)) {
    int offset = 0;
    for (const auto& block : blocks) {
      offsets.push_back(offset);
      offset += static_cast<int>(block.size());
    }
    x.resize(offset);
  }
  void Gather(const Eigen::VectorXd& theta) {
    for (size_t k = 0; k < blocks.size(); ++k) {
      for (size_t c = 0; c < blocks[k].size(); ++c) x(offsets[k] + c) = theta(blocks[k][c]);
    }
  }
  void Scatter(Eigen::VectorXd* theta) const {
    for (size_t k = 0; k < blocks.size(); ++k) {
      for (size_t c = 0; c < blocks[k].size(); ++c) (*theta)(blocks[k][c]) = x(offsets[k] + c);
    }
  }
  double* block_data(int k) { return x.data() + offsets[k]; }

  std::vector<std::vector<int>> blocks;
  std::vector<int> offsets;
  Eigen::VectorXd x;
};

// Copies the columns of a full Jacobian (rows x P, any layout) that belong to `block` into
// Ceres' row-major rows x block.size() array.
template <typename Matrix>
void ScatterJacobian(const Matrix& full, const std::vector<int>& block, double* out) {
  const Eigen::Index rows = full.rows();
  const Eigen::Index width = static_cast<Eigen::Index>(block.size());
  for (Eigen::Index r = 0; r < rows; ++r) {
    for (Eigen::Index c = 0; c < width; ++c) out[r * width + c] = full(r, block[c]);
  }
}

// Layout kDenseBlock: every residual in one block over all parameter blocks, so the
// objective's batched EvaluateResiduals runs once per Ceres evaluation.
class DenseBlockCost final : public ceres::CostFunction {
 public:
  DenseBlockCost(const LeastSquaresObjective& objective, const BlockLayout& layout)
      : objective_(objective), layout_(layout) {
    set_num_residuals(objective.num_samples() * objective.residual_size());
    for (const auto& block : layout.blocks) {
      mutable_parameter_block_sizes()->push_back(static_cast<int>(block.size()));
    }
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const int rows = num_residuals();
    thread_local Eigen::VectorXd theta;
    theta.resize(objective_.num_parameters());
    for (size_t k = 0; k < layout_.blocks.size(); ++k) {
      for (size_t c = 0; c < layout_.blocks[k].size(); ++c) theta(layout_.blocks[k][c]) = parameters[k][c];
    }
    Eigen::Map<Eigen::VectorXd> r(residuals, rows);
    if (jacobians == nullptr) return objective_.EvaluateResiduals(theta, r, nullptr);
    if (layout_.blocks.size() == 1 && jacobians[0] != nullptr &&
        layout_.blocks[0].size() == static_cast<size_t>(objective_.num_parameters()) &&
        IsIdentity(layout_.blocks[0])) {
      Eigen::Map<RowMajorMatrix> jacobian(jacobians[0], rows, objective_.num_parameters());
      Eigen::Ref<RowMajorMatrix> jacobian_ref(jacobian);
      return objective_.EvaluateResiduals(theta, r, &jacobian_ref);
    }
    thread_local RowMajorMatrix full;
    full.resize(rows, objective_.num_parameters());
    Eigen::Ref<RowMajorMatrix> full_ref(full);
    if (!objective_.EvaluateResiduals(theta, r, &full_ref)) return false;
    for (size_t k = 0; k < layout_.blocks.size(); ++k) {
      if (jacobians[k] != nullptr) ScatterJacobian(full, layout_.blocks[k], jacobians[k]);
    }
    return true;
  }

 private:
  static bool IsIdentity(const std::vector<int>& block) {
    for (size_t c = 0; c < block.size(); ++c) {
      if (block[c] != static_cast<int>(c)) return false;
    }
    return true;
  }
  const LeastSquaresObjective& objective_;
  const BlockLayout& layout_;
};

// Layouts kPerSample and kSparse: one block per sample over `support` (all blocks, or those
// the objective names in SampleSupport). Blocks outside the support keep their values of
// `base_theta` (the point where the support was computed): r_i depends on them negligibly.
class SampleCost final : public ceres::CostFunction {
 public:
  SampleCost(const LeastSquaresObjective& objective, const BlockLayout& layout,
             const Eigen::VectorXd& base_theta, int sample, std::vector<int> support)
      : objective_(objective),
        layout_(layout),
        base_theta_(base_theta),
        sample_(sample),
        support_(std::move(support)) {
    set_num_residuals(objective.residual_size());
    for (int k : support_) {
      mutable_parameter_block_sizes()->push_back(static_cast<int>(layout.blocks[k].size()));
    }
  }
  const std::vector<int>& support() const { return support_; }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    thread_local Eigen::VectorXd theta;
    theta = base_theta_;
    for (size_t j = 0; j < support_.size(); ++j) {
      const std::vector<int>& block = layout_.blocks[support_[j]];
      for (size_t c = 0; c < block.size(); ++c) theta(block[c]) = parameters[j][c];
    }
    Eigen::Map<Eigen::VectorXd> r(residuals, num_residuals());
    if (jacobians == nullptr) return objective_.EvaluateSample(sample_, theta, r, nullptr);
    thread_local Eigen::MatrixXd jacobian;
    if (!objective_.EvaluateSample(sample_, theta, r, &jacobian)) return false;
    if (jacobian.rows() != num_residuals() || jacobian.cols() != objective_.num_parameters()) {
      return false;
    }
    for (size_t j = 0; j < support_.size(); ++j) {
      if (jacobians[j] != nullptr) ScatterJacobian(jacobian, layout_.blocks[support_[j]], jacobians[j]);
    }
    return true;
  }

 private:
  const LeastSquaresObjective& objective_;
  const BlockLayout& layout_;
  const Eigen::VectorXd& base_theta_;
  int sample_;
  std::vector<int> support_;
};

// Forwards Ceres' iterations to vfa's records and callbacks. Exceptions must not cross Ceres:
// a throwing callback aborts the solve and its message is kept.
class CallbackAdapter final : public ceres::IterationCallback {
 public:
  using Clock = std::chrono::steady_clock;
  CallbackAdapter(const CeresTrainer::Options& options, TrainerSummary* summary,
                  Clock::time_point start)
      : options_(options), summary_(summary), start_(start) {}

  // Iterations of the next Solve are numbered from `offset` + 1; only the first round's
  // iteration 0 is recorded (as vfa's record 0, the start).
  void BeginRound(int offset, bool first_round) {
    offset_ = offset;
    first_round_ = first_round;
  }

  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    // On a rejected step Ceres reports the trial point's cost; vfa's records hold the iterate's.
    if (s.iteration == 0 || s.step_is_successful) accepted_cost_ = s.cost;
    trust_region_radius_ = s.trust_region_radius;
    if (s.iteration == 0) {
      if (first_round_) summary_->records.push_back({0, s.cost, s.gradient_max_norm, elapsed});
      return ceres::SOLVER_CONTINUE;
    }
    const IterationRecord record{offset_ + s.iteration, accepted_cost_, s.gradient_max_norm,
                                 elapsed};
    summary_->records.push_back(record);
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
  double trust_region_radius() const { return trust_region_radius_; }
  const std::string& callback_error() const { return callback_error_; }

 private:
  const CeresTrainer::Options& options_;
  TrainerSummary* summary_;
  Clock::time_point start_;
  CallbackResult verdict_ = CallbackResult::kContinue;
  double accepted_cost_ = 0.0;
  int offset_ = 0;
  bool first_round_ = true;
  double trust_region_radius_ = 0.0;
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
    case CeresTrainer::Layout::kSparse: return "sparse";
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
                                  {L::kDenseBlock, L::kPerSample, L::kSparse});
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
  if (structure_update_iterations < 1) return fail("structure_update_iterations must be >= 1");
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
  auto elapsed = [&start] {
    return std::chrono::duration<double>(CallbackAdapter::Clock::now() - start).count();
  };
  TrainerSummary summary;
  BlockLayout layout(objective.ParameterBlocks());
  CallbackAdapter adapter(options_, &summary, start);

  // kSparse solves in rounds of structure_update_iterations, each on the support at its
  // starting point; the other layouts in one round.
  const bool sparse = options_.layout == Layout::kSparse;
  int iterations_left = options_.max_iterations;
  bool first_round = true;
  ceres::Solver::Summary ceres_summary;
  do {
    const Eigen::VectorXd base_theta = *theta;
    layout.Gather(base_theta);
    ceres::Problem problem;
    for (size_t k = 0; k < layout.blocks.size(); ++k) {
      problem.AddParameterBlock(layout.block_data(static_cast<int>(k)),
                                static_cast<int>(layout.blocks[k].size()));
    }
    std::vector<double*> all_blocks;
    for (size_t k = 0; k < layout.blocks.size(); ++k) {
      all_blocks.push_back(layout.block_data(static_cast<int>(k)));
    }
    if (options_.layout == Layout::kDenseBlock) {
      problem.AddResidualBlock(new DenseBlockCost(objective, layout), nullptr, all_blocks);
    } else {
      std::vector<int> all(layout.blocks.size());
      for (size_t k = 0; k < all.size(); ++k) all[k] = static_cast<int>(k);
      for (int i = 0; i < objective.num_samples(); ++i) {
        std::vector<int> support = sparse ? objective.SampleSupport(i, base_theta) : all;
        std::vector<double*> blocks;
        for (int k : support) blocks.push_back(layout.block_data(k));
        problem.AddResidualBlock(
            new SampleCost(objective, layout, base_theta, i, std::move(support)), nullptr, blocks);
      }
    }
    ceres::Solver::Options solver_options = ToCeres(options_);
    const int round_iterations =
        sparse ? std::min(iterations_left, options_.structure_update_iterations) : iterations_left;
    solver_options.max_num_iterations = round_iterations;
    // A rebuilt problem continues with the last round's trust region, not a fresh one.
    if (!first_round && adapter.trust_region_radius() > 0) {
      solver_options.initial_trust_region_radius = adapter.trust_region_radius();
    }
    solver_options.max_solver_time_in_seconds = std::max(options_.max_seconds - elapsed(), 1e-3);
    solver_options.callbacks.push_back(&adapter);
    adapter.BeginRound(summary.iterations, first_round);
    ceres::Solve(solver_options, &problem, &ceres_summary);
    layout.Scatter(theta);
    if (first_round) summary.initial_cost = ceres_summary.initial_cost;
    first_round = false;
    summary.iterations += ceres_summary.num_successful_steps + ceres_summary.num_unsuccessful_steps;
    iterations_left = options_.max_iterations - summary.iterations;
    // Another round only if this one used its whole budget and time remains.
    if (ceres_summary.termination_type != ceres::NO_CONVERGENCE ||
        ceres_summary.num_successful_steps + ceres_summary.num_unsuccessful_steps <
            round_iterations) {
      break;
    }
  } while (sparse && iterations_left > 0 && elapsed() < options_.max_seconds);

  summary.termination = FromCeres(ceres_summary.termination_type);
  summary.message = ceres_summary.message;
  if (adapter.reached_cost_tolerance()) {
    summary.termination = TerminationType::kConvergence;
    summary.message = "cost below cost_tolerance";
  } else if (!adapter.callback_error().empty()) {
    summary.termination = TerminationType::kUserAbort;
    summary.message = adapter.callback_error();
  }
  summary.final_cost = ceres_summary.final_cost;
  if (sparse && summary.IsUsable()) {
    // The last round's cost froze the blocks outside each support; report the exact cost.
    double cost = 0;
    if (objective.EvaluateCostAndGradient(*theta, &cost, nullptr)) summary.final_cost = cost;
  }
  summary.total_seconds = elapsed();
  return summary;
}

}  // namespace vfa::solvers
