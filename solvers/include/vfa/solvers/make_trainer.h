#pragma once

#include <memory>
#include <string>
#include <vector>

#include "vfa/trainer.h"

namespace vfa::solvers {

/// What every trainer built by name shares; the rest are each trainer's documented defaults.
struct TrainerSettings {
  int max_iterations = 200;   ///< Rprop epochs, or Ceres iterations.
  double cost_tolerance = 0;  ///< Stop once the cost is at or below this.
  /// Wall-time budget: Ceres' own limit, a StopAfterSeconds callback for Rprop.
  double max_seconds = 1e9;
  int num_threads = 1;        ///< Ceres only.
  /// Ceres only: CeresTrainer::Options::initial_trust_region_radius,
  /// max_linear_solver_iterations and structure_update_iterations (their defaults).
  double ceres_initial_trust_region_radius = 1e4;
  int ceres_max_linear_solver_iterations = 50;
  int ceres_structure_update_iterations = 10;
  std::vector<IterationCallback> callbacks;
};

/// A trainer by name, as experiments select them (`--set fitter=...`):
/// - "rprop+", "rprop-", "irprop+", "irprop-": RpropTrainer variants;
/// - "lm": LevenbergMarquardtTrainer (vfa's own, on the objective's normal equations);
/// - "ceres-lm", "ceres-dogleg": CeresTrainer, optionally with the linear solver and the layout
///   after colons, e.g. "ceres-lm:cgnr", "ceres-dogleg:dense-qr" or
///   "ceres-lm:sparse-normal-cholesky:sparse" (CeresLinearSolverFromString and
///   CeresLayoutFromString names); what is left out keeps CeresTrainer::Options' default;
/// - stages joined by '>', each optionally with its own iteration budget after '@' (else
///   settings.max_iterations): a SequenceTrainer, e.g. "irprop+@300>lm@6" or
///   "rprop+@200>ceres-lm:cgnr@5" (quote it on a shell command line);
/// - "rprop-lm": the configuration that meets the solvers issue's 2 s target
///   (docs/fitter_comparison.md, "The 2 s target"): kRpropLmEpochs irprop+ epochs with
///   RpropTrainer's default options, then kRpropLmSteps steps of "lm" with initial lambda
///   kRpropLmInitialLambda; settings.max_iterations does not apply (the budgets are part of the
///   configuration), max_seconds, cost_tolerance and callbacks apply to each stage. Give its
///   RbfFitObjective a support cutoff of about 1e-3 (the LM stage's normal equations; at the
///   default 1e-9 they are nearly dense).
/// @throws std::invalid_argument naming the accepted names for an unknown one, or if the
/// settings are invalid for that trainer.
std::unique_ptr<Trainer> MakeTrainer(const std::string& name, const TrainerSettings& settings);

/// "rprop-lm"'s budgets and LM damping, tuned on the problem with data seeds 3 and 7
/// (docs/fitter_comparison.md).
inline constexpr int kRpropLmEpochs = 300;
inline constexpr int kRpropLmSteps = 8;
inline constexpr double kRpropLmInitialLambda = 1e-2;

/// The base names MakeTrainer accepts (without linear-solver suffixes).
std::vector<std::string> TrainerNames();

}  // namespace vfa::solvers
