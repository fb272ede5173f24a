#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "vfa/trainer.h"

namespace vfa::solvers {

/// Full-batch resilient backpropagation (Riedmiller & Braun 1993, the paper's [13]) in the four
/// variants of Igel & Huesken (2000). Each parameter has its own step size Delta_j, adapted by the
/// sign of successive gradient components g_j = dC/dtheta_j:
/// - same sign: Delta_j = min(eta+ Delta_j, Delta_max); opposite sign: max(eta- Delta_j, Delta_min);
/// - Rprop+: on a sign change, undo the previous step of that parameter (weight backtracking);
/// - Rprop-: no backtracking;
/// - iRprop+: backtrack only if the cost went up, and skip the step after a sign change;
/// - iRprop-: no backtracking, skip the step after a sign change.
/// Each iteration evaluates the cost and gradient once (LeastSquaresObjective::
/// EvaluateCostAndGradient). theta returns the last iterate; `keep_best` returns the best one seen.
class RpropTrainer final : public Trainer {
 public:
  enum class Variant { kRpropPlus, kRpropMinus, kIRpropPlus, kIRpropMinus };

  struct Options {
    Variant variant = Variant::kIRpropPlus;  ///< Igel & Huesken's recommended variant.
    double increase = 1.2;       ///< eta+ (Riedmiller & Braun 1993).
    double decrease = 0.5;       ///< eta- (Riedmiller & Braun 1993).
    double initial_step = 0.1;   ///< Delta_0.
    double min_step = 1e-6;      ///< Delta_min.
    double max_step = 50.0;      ///< Delta_max.
    int max_iterations = 1000;   ///< Epochs.
    /// Stop (kConvergence) when max_j |g_j| falls to this or below.
    double gradient_tolerance = 1e-12;
    /// Stop (kConvergence) when the cost falls to this or below (0: off in practice).
    double cost_tolerance = 0.0;
    bool keep_best = true;  ///< Return the lowest-cost iterate rather than the last.
    std::vector<IterationCallback> callbacks;  ///< Called after every epoch.

    bool IsValid(std::string* error) const;
  };

  /// @throws std::invalid_argument if the options are invalid.
  RpropTrainer();  ///< Default options.
  explicit RpropTrainer(Options options);
  const Options& options() const { return options_; }
  std::string_view name() const override;

 private:
  TrainerSummary DoTrain(const LeastSquaresObjective& objective,
                         Eigen::VectorXd* theta) const override;
  Options options_;
};

const char* ToString(RpropTrainer::Variant variant);
/// Parses "rprop+", "rprop-", "irprop+" or "irprop-". @throws std::invalid_argument otherwise.
RpropTrainer::Variant RpropVariantFromString(const std::string& name);

}  // namespace vfa::solvers
