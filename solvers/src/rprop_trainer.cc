#include "vfa/solvers/rprop_trainer.h"

#include <chrono>
#include <cmath>

#include "vfa/assert.h"
#include "enum_names.h"

namespace vfa::solvers {

const char* ToString(RpropTrainer::Variant variant) {
  switch (variant) {
    case RpropTrainer::Variant::kRpropPlus: return "rprop+";
    case RpropTrainer::Variant::kRpropMinus: return "rprop-";
    case RpropTrainer::Variant::kIRpropPlus: return "irprop+";
    case RpropTrainer::Variant::kIRpropMinus: return "irprop-";
  }
  return "unknown";
}

RpropTrainer::Variant RpropVariantFromString(const std::string& name) {
  using V = RpropTrainer::Variant;
  return internal::EnumFromString("RpropVariantFromString", name,
                                  {V::kRpropPlus, V::kRpropMinus, V::kIRpropPlus, V::kIRpropMinus});
}

bool RpropTrainer::Options::IsValid(std::string* error) const {
  auto fail = [error](const char* why) {
    *error = std::string("RpropTrainer::Options: ") + why;
    return false;
  };
  if (!(increase > 1.0) || !std::isfinite(increase)) return fail("increase (eta+) must be > 1");
  if (!(decrease > 0.0 && decrease < 1.0)) return fail("decrease (eta-) must be in (0, 1)");
  if (!(min_step > 0.0)) return fail("min_step must be > 0");
  if (!(max_step >= min_step) || !std::isfinite(max_step)) {
    return fail("max_step must be finite and >= min_step");
  }
  if (!(initial_step >= min_step && initial_step <= max_step)) {
    return fail("initial_step must lie in [min_step, max_step]");
  }
  if (max_iterations < 0) return fail("max_iterations must be >= 0");
  if (!(gradient_tolerance >= 0.0)) return fail("gradient_tolerance must be >= 0");
  if (!(cost_tolerance >= 0.0)) return fail("cost_tolerance must be >= 0");
  for (const auto& callback : callbacks) {
    if (!callback) return fail("a callback is empty");
  }
  return true;
}

RpropTrainer::RpropTrainer() : RpropTrainer(Options{}) {}

RpropTrainer::RpropTrainer(Options options) : options_(std::move(options)) {
  std::string error;
  VFA_THROW_UNLESS(options_.IsValid(&error), "RpropTrainer::RpropTrainer(): " << error);
}

std::string_view RpropTrainer::name() const { return ToString(options_.variant); }

TrainerSummary RpropTrainer::DoTrain(const LeastSquaresObjective& objective,
                                     Eigen::VectorXd* theta) const {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  auto elapsed = [&start] { return std::chrono::duration<double>(Clock::now() - start).count(); };
  const Variant variant = options_.variant;
  const bool backtracking = variant == Variant::kRpropPlus || variant == Variant::kIRpropPlus;
  const bool skip_after_sign_change = variant != Variant::kRpropMinus;

  TrainerSummary summary;
  const Eigen::Index n = theta->size();
  Eigen::VectorXd gradient(n), previous_gradient = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd step = Eigen::VectorXd::Constant(n, options_.initial_step);
  Eigen::VectorXd last_change = Eigen::VectorXd::Zero(n);
  double cost = 0.0;
  if (!objective.EvaluateCostAndGradient(*theta, &cost, &gradient)) {
    summary.termination = TerminationType::kFailure;
    summary.message = "the objective could not be evaluated at the initial theta";
    summary.total_seconds = elapsed();
    return summary;
  }
  summary.initial_cost = cost;
  summary.records.push_back({0, cost, gradient.lpNorm<Eigen::Infinity>(), elapsed()});
  Eigen::VectorXd best_theta = *theta;
  double best_cost = cost;
  double previous_cost = cost;
  summary.termination = TerminationType::kMaxIterations;
  summary.message = "reached max_iterations";

  for (int iteration = 1; iteration <= options_.max_iterations; ++iteration) {
    const double gmax = gradient.lpNorm<Eigen::Infinity>();
    if (gmax <= options_.gradient_tolerance) {
      summary.termination = TerminationType::kConvergence;
      summary.message = "gradient max-norm below gradient_tolerance";
      break;
    }
    if (cost <= options_.cost_tolerance) {
      summary.termination = TerminationType::kConvergence;
      summary.message = "cost below cost_tolerance";
      break;
    }
    // Rprop+ backtracks on every sign change; iRprop+ only when the cost went up (Igel &
    // Huesken 2000, eq. 4).
    const bool cost_increased = cost > previous_cost;
    for (Eigen::Index j = 0; j < n; ++j) {
      const double product = gradient(j) * previous_gradient(j);
      if (product > 0) {
        step(j) = std::min(step(j) * options_.increase, options_.max_step);
      } else if (product < 0) {
        step(j) = std::max(step(j) * options_.decrease, options_.min_step);
        if (backtracking && (variant == Variant::kRpropPlus || cost_increased)) {
          (*theta)(j) -= last_change(j);
          last_change(j) = 0;
          gradient(j) = 0;
          continue;
        }
        if (skip_after_sign_change) {
          gradient(j) = 0;
          last_change(j) = 0;
          continue;
        }
      }
      const double change = gradient(j) > 0 ? -step(j) : (gradient(j) < 0 ? step(j) : 0.0);
      (*theta)(j) += change;
      last_change(j) = change;
    }
    previous_gradient = gradient;
    previous_cost = cost;
    if (!objective.EvaluateCostAndGradient(*theta, &cost, &gradient)) {
      summary.termination = TerminationType::kFailure;
      summary.message = "the objective could not be evaluated at iteration " +
                        std::to_string(iteration);
      summary.iterations = iteration;
      break;
    }
    summary.iterations = iteration;
    if (cost < best_cost) {
      best_cost = cost;
      best_theta = *theta;
    }
    const IterationRecord record{iteration, cost, gradient.lpNorm<Eigen::Infinity>(), elapsed()};
    summary.records.push_back(record);
    if (ApplyCallbackVerdict(RunCallbacks(options_.callbacks, record), &summary)) break;
  }
  if (summary.termination == TerminationType::kFailure) {
    // The last step made the objective fail; the best point is still valid.
    *theta = best_theta;
    summary.final_cost = best_cost;
  } else if (options_.keep_best && best_cost < cost) {
    *theta = best_theta;
    summary.final_cost = best_cost;
  } else {
    summary.final_cost = cost;
  }
  summary.total_seconds = elapsed();
  return summary;
}

}  // namespace vfa::solvers
