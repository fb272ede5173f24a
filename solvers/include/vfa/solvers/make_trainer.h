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
///   CeresLayoutFromString names); what is left out keeps CeresTrainer::Options' default.
/// @throws std::invalid_argument naming the accepted names for an unknown one, or if the
/// settings are invalid for that trainer.
std::unique_ptr<Trainer> MakeTrainer(const std::string& name, const TrainerSettings& settings);

/// The base names MakeTrainer accepts (without linear-solver suffixes).
std::vector<std::string> TrainerNames();

}  // namespace vfa::solvers
