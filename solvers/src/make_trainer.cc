#include "vfa/solvers/make_trainer.h"

#include "vfa/assert.h"
#include "vfa/solvers/ceres_trainer.h"
#include "vfa/solvers/levenberg_marquardt_trainer.h"
#include "vfa/solvers/rprop_trainer.h"
#include "vfa/solvers/sequence_trainer.h"

namespace vfa::solvers {

std::vector<std::string> TrainerNames() {
  return {"rprop+", "rprop-", "irprop+", "irprop-", "lm", "ceres-lm", "ceres-dogleg", "rprop-lm"};
}

namespace {

// "base@N": the stage's trainer name and its iteration budget (settings' if there is no @).
std::unique_ptr<Trainer> MakeStage(const std::string& stage, const std::string& whole,
                                   TrainerSettings settings) {
  const std::string::size_type at = stage.find('@');
  if (at != std::string::npos) {
    const std::string count = stage.substr(at + 1);
    int iterations = -1;
    try {
      size_t used = 0;
      iterations = std::stoi(count, &used);
      if (used != count.size()) iterations = -1;
    } catch (const std::exception&) {
      iterations = -1;
    }
    VFA_THROW_UNLESS(iterations >= 0, "MakeTrainer(): '" << count << "' in '" << whole
                                                         << "' is not an iteration count >= 0");
    settings.max_iterations = iterations;
  }
  const std::string base = stage.substr(0, at);
  VFA_THROW_UNLESS(!base.empty(), "MakeTrainer(): an empty stage in '" << whole << "'");
  VFA_THROW_UNLESS(base != "rprop-lm", "MakeTrainer(): rprop-lm cannot be a stage of '" << whole
                                                                                        << "'");
  return MakeTrainer(base, settings);
}

}  // namespace

std::unique_ptr<Trainer> MakeTrainer(const std::string& name, const TrainerSettings& settings) {
  if (name == "rprop-lm") {
    RpropTrainer::Options rprop;
    rprop.max_iterations = kRpropLmEpochs;
    rprop.cost_tolerance = settings.cost_tolerance;
    rprop.callbacks = settings.callbacks;
    if (settings.max_seconds < 1e9) rprop.callbacks.push_back(StopAfterSeconds(settings.max_seconds));
    LevenbergMarquardtTrainer::Options lm;
    lm.max_iterations = kRpropLmSteps;
    lm.initial_lambda = kRpropLmInitialLambda;
    lm.cost_tolerance = settings.cost_tolerance;
    lm.max_seconds = settings.max_seconds;
    lm.callbacks = settings.callbacks;
    SequenceTrainer::Options options;
    options.stages = {std::make_shared<RpropTrainer>(std::move(rprop)),
                      std::make_shared<LevenbergMarquardtTrainer>(std::move(lm))};
    options.name = "rprop-lm";
    return std::make_unique<SequenceTrainer>(std::move(options));
  }
  if (name.find('>') != std::string::npos || name.find('@') != std::string::npos) {
    SequenceTrainer::Options options;
    std::string::size_type begin = 0;
    while (true) {
      const std::string::size_type end = name.find('>', begin);
      options.stages.push_back(MakeStage(name.substr(begin, end - begin), name, settings));
      if (end == std::string::npos) break;
      begin = end + 1;
    }
    return std::make_unique<SequenceTrainer>(std::move(options));
  }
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
