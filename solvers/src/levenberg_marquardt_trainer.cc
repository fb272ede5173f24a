#include "vfa/solvers/levenberg_marquardt_trainer.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/IterativeLinearSolvers>

#include "vfa/assert.h"

namespace vfa::solvers {

bool LevenbergMarquardtTrainer::Options::IsValid(std::string* error) const {
  auto fail = [error](const char* why) {
    *error = std::string("LevenbergMarquardtTrainer::Options: ") + why;
    return false;
  };
  if (max_iterations < 0) return fail("max_iterations must be >= 0");
  if (!(initial_lambda > 0) || !std::isfinite(initial_lambda)) {
    return fail("initial_lambda must be finite and > 0");
  }
  if (!(min_diagonal > 0)) return fail("min_diagonal must be > 0");
  if (max_cg_iterations < 1) return fail("max_cg_iterations must be >= 1");
  if (!(cg_tolerance > 0 && cg_tolerance < 1)) return fail("cg_tolerance must be in (0, 1)");
  if (!(function_tolerance >= 0) || !(gradient_tolerance >= 0) || !(parameter_tolerance >= 0) ||
      !(cost_tolerance >= 0)) {
    return fail("tolerances must be >= 0");
  }
  if (!(max_seconds > 0)) return fail("max_seconds must be > 0");
  for (const auto& callback : callbacks) {
    if (!callback) return fail("a callback is empty");
  }
  return true;
}

LevenbergMarquardtTrainer::LevenbergMarquardtTrainer() : LevenbergMarquardtTrainer(Options{}) {}

LevenbergMarquardtTrainer::LevenbergMarquardtTrainer(Options options)
    : options_(std::move(options)) {
  std::string error;
  VFA_THROW_UNLESS(options_.IsValid(&error),
                   "LevenbergMarquardtTrainer::LevenbergMarquardtTrainer(): " << error);
}

TrainerSummary LevenbergMarquardtTrainer::DoTrain(const LeastSquaresObjective& objective,
                                                  Eigen::VectorXd* theta) const {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  auto elapsed = [&start] { return std::chrono::duration<double>(Clock::now() - start).count(); };
  TrainerSummary summary;
  const Eigen::Index p = theta->size();
  double cost = 0;
  Eigen::VectorXd gradient(p);
  Eigen::MatrixXd normal(p, p);
  if (!objective.EvaluateNormalEquations(*theta, &cost, &gradient, &normal)) {
    summary.termination = TerminationType::kFailure;
    summary.message = "the objective could not be evaluated at the initial theta";
    summary.total_seconds = elapsed();
    return summary;
  }
  summary.initial_cost = cost;
  summary.records.push_back({0, cost, gradient.lpNorm<Eigen::Infinity>(), elapsed()});
  summary.termination = TerminationType::kMaxIterations;
  summary.message = "reached max_iterations";

  double lambda = options_.initial_lambda;
  double nu = 2.0;
  Eigen::MatrixXd damped(p, p);
  Eigen::LLT<Eigen::MatrixXd> cholesky(p);
  Eigen::ConjugateGradient<Eigen::MatrixXd, Eigen::Lower | Eigen::Upper,
                           Eigen::DiagonalPreconditioner<double>>
      cg;
  Eigen::VectorXd step(p), trial(p);
  for (int iteration = 1; iteration <= options_.max_iterations; ++iteration) {
    if (gradient.lpNorm<Eigen::Infinity>() <= options_.gradient_tolerance) {
      summary.termination = TerminationType::kConvergence;
      summary.message = "gradient max-norm below gradient_tolerance";
      break;
    }
    if (cost <= options_.cost_tolerance) {
      summary.termination = TerminationType::kConvergence;
      summary.message = "cost below cost_tolerance";
      break;
    }
    if (elapsed() >= options_.max_seconds) {
      summary.termination = TerminationType::kMaxIterations;
      summary.message = "reached max_seconds";
      break;
    }
    summary.iterations = iteration;
    const Eigen::VectorXd diagonal =
        normal.diagonal().cwiseMax(options_.min_diagonal * std::max(normal.diagonal().maxCoeff(), 1e-300));
    damped = normal;
    damped.diagonal() += lambda * diagonal;
    bool solved = false;
    if (options_.linear_solver == LinearSolver::kCholesky) {
      cholesky.compute(damped);
      solved = cholesky.info() == Eigen::Success;
      if (solved) step = cholesky.solve(-gradient);
    } else {
      cg.setMaxIterations(options_.max_cg_iterations);
      cg.setTolerance(options_.cg_tolerance);
      cg.compute(damped);
      step = cg.solve(-gradient);
      solved = step.allFinite();
    }
    bool accepted = false;
    if (solved) {
      trial = *theta + step;
      double trial_cost = 0;
      // The model's predicted decrease: -(g.step + 1/2 step' J'J step).
      const double predicted = -(gradient.dot(step) + 0.5 * step.dot(normal * step));
      if (objective.EvaluateCostAndGradient(trial, &trial_cost, nullptr) && predicted > 0) {
        const double rho = (cost - trial_cost) / predicted;
        if (rho > 0) {
          const double relative_change = (cost - trial_cost) / std::max(cost, 1e-300);
          const bool small_step =
              step.norm() <= options_.parameter_tolerance * (theta->norm() + options_.parameter_tolerance);
          Eigen::VectorXd new_gradient(p);
          double new_cost = 0;
          if (objective.EvaluateNormalEquations(trial, &new_cost, &new_gradient, &normal)) {
            *theta = trial;
            cost = new_cost;
            gradient = new_gradient;
            accepted = true;
            lambda *= std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3));
            nu = 2.0;
            if (relative_change <= options_.function_tolerance) {
              summary.termination = TerminationType::kConvergence;
              summary.message = "relative cost change below function_tolerance";
            } else if (small_step) {
              summary.termination = TerminationType::kConvergence;
              summary.message = "step below parameter_tolerance";
            }
          } else {
            // The normal equations failed where the cost did not: keep the old point.
            objective.EvaluateNormalEquations(*theta, &cost, &gradient, &normal);
          }
        }
      }
    }
    if (!accepted) {
      lambda *= nu;
      nu *= 2.0;
      if (!std::isfinite(lambda) || lambda > 1e32) {
        summary.termination = TerminationType::kConvergence;
        summary.message = "no step lowers the cost (lambda overflow)";
      }
    }
    const IterationRecord record{iteration, cost, gradient.lpNorm<Eigen::Infinity>(), elapsed()};
    summary.records.push_back(record);
    if (summary.termination == TerminationType::kConvergence) break;
    if (ApplyCallbackVerdict(RunCallbacks(options_.callbacks, record), &summary)) break;
  }
  summary.final_cost = cost;
  summary.total_seconds = elapsed();
  return summary;
}

}  // namespace vfa::solvers
