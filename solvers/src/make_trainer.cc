#include "vfa/solvers/make_trainer.h"

#include "vfa/assert.h"
#include "vfa/solvers/ceres_trainer.h"
#include "vfa/solvers/levenberg_marquardt_trainer.h"
#include "vfa/solvers/rprop_trainer.h"

namespace vfa::solvers {

std::vector<std::string> TrainerNames() {
  return {"rprop+", "rprop-", "irprop+", "irprop-", "lm", "ceres-lm", "ceres-dogleg"};
}

std::unique_ptr<Trainer> MakeTrainer(const std::string& name, const TrainerSettings& settings) {
  const std::string::size_type colon = name.find(':');
  const std::string base = name.substr(0, colon);
  if (base == "ceres-lm" || base == "ceres-dogleg") {
    CeresTrainer::Options options;
    options.strategy = base == "ceres-lm" ? CeresTrainer::Strategy::kLevenbergMarquardt
                                          : CeresTrainer::Strategy::kDogleg;
    if (colon != std::string::npos) {
      const std::string rest = name.substr(colon + 1);
      const std::string::size_type second = rest.find(':');
      options.linear_solver = CeresLinearSolverFromString(rest.substr(0, second));
      if (second != std::string::npos) options.layout = CeresLayoutFromString(rest.substr(second + 1));
    }
    options.max_iterations = settings.max_iterations;
    options.cost_tolerance = settings.cost_tolerance;
    options.max_seconds = settings.max_seconds;
    options.num_threads = settings.num_threads;
    options.initial_trust_region_radius = settings.ceres_initial_trust_region_radius;
    options.max_linear_solver_iterations = settings.ceres_max_linear_solver_iterations;
    options.structure_update_iterations = settings.ceres_structure_update_iterations;
    options.callbacks = settings.callbacks;
    return std::make_unique<CeresTrainer>(std::move(options));
  }
  if (name == "lm") {
    LevenbergMarquardtTrainer::Options options;
    options.max_iterations = settings.max_iterations;
    options.cost_tolerance = settings.cost_tolerance;
    options.max_seconds = settings.max_seconds;
    options.callbacks = settings.callbacks;
    return std::make_unique<LevenbergMarquardtTrainer>(std::move(options));
  }
  VFA_THROW_UNLESS(colon == std::string::npos,
                   "MakeTrainer(): only the ceres trainers take a linear solver, not '" << name
                                                                                        << "'");
  if (name == "rprop+" || name == "rprop-" || name == "irprop+" || name == "irprop-") {
    RpropTrainer::Options options;
    options.variant = RpropVariantFromString(name);
    options.max_iterations = settings.max_iterations;
    options.cost_tolerance = settings.cost_tolerance;
    options.callbacks = settings.callbacks;
    if (settings.max_seconds < 1e9) options.callbacks.push_back(StopAfterSeconds(settings.max_seconds));
    return std::make_unique<RpropTrainer>(std::move(options));
  }
  std::string accepted;
  for (const std::string& n : TrainerNames()) accepted += (accepted.empty() ? "" : ", ") + n;
  VFA_THROW_UNLESS(false, "MakeTrainer(): unknown trainer '" << name << "', expected one of "
                                                               << accepted);
  return nullptr;  // unreachable
}

}  // namespace vfa::solvers
