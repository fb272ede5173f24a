#include "vfa/rbf_fitter.h"

#include <chrono>
#include <cmath>
#include <sstream>

#include "vfa/assert.h"
#include "vfa/rbf_fit_objective.h"
#include "vfa/structure_adaptation.h"

namespace vfa {
namespace {

double RmseFromCost(double cost, Eigen::Index patterns) {
  return std::sqrt(2.0 * cost / static_cast<double>(patterns));
}

}  // namespace

bool RbfFitter::Options::IsValid(std::string* error) const {
  auto fail = [error](const char* why) {
    *error = std::string("RbfFitter::Options: ") + why;
    return false;
  };
  if (max_rounds < 1) return fail("max_rounds must be >= 1");
  if (!(merge_distance >= 0)) return fail("merge_distance must be >= 0");
  if (!(prune_min_weight >= 0)) return fail("prune_min_weight must be >= 0");
  if (!(prune_max_distance_outside >= 0)) return fail("prune_max_distance_outside must be >= 0");
  if (!(insert_rmse >= 0)) return fail("insert_rmse must be >= 0");
  if (insert_patience < 0) return fail("insert_patience must be >= 0");
  if (max_insertions_per_round < 0) return fail("max_insertions_per_round must be >= 0");
  if (!(insert_sigma > 0) || !std::isfinite(insert_sigma)) return fail("insert_sigma must be > 0");
  if (max_neurons < 1) return fail("max_neurons must be >= 1");
  return true;
}

bool RbfFitter::Summary::IsUsable() const {
  return termination != TerminationType::kFailure && termination != TerminationType::kUserAbort;
}

std::string RbfFitter::Summary::BriefReport() const {
  std::ostringstream out;
  out << ToString(termination) << ": RMSE " << initial_rmse << " -> " << final_rmse << ", "
      << rounds << " rounds, " << epochs << " epochs, neurons " << initial_neurons << " -> "
      << final_neurons << " (merged " << merged << ", pruned " << pruned << ", inserted "
      << inserted << "), " << total_seconds << " s";
  return out.str();
}

RbfFitter::RbfFitter() : RbfFitter(Options{}) {}

RbfFitter::RbfFitter(Options options) : options_(std::move(options)) {
  std::string error;
  VFA_THROW_UNLESS(options_.IsValid(&error), "RbfFitter::RbfFitter(): " << error);
}

RbfFitter::Summary RbfFitter::Fit(const Trainer& trainer, const Eigen::MatrixXd& points,
                                  const Eigen::VectorXd& targets, RbfNetwork* network) const {
  VFA_THROW_UNLESS(network != nullptr, "RbfFitter::Fit(): network is null");
  VFA_THROW_UNLESS(network->num_neurons() > 0,
                   "RbfFitter::Fit(): the network has no neurons (place some first)");
  VFA_THROW_UNLESS(points.rows() == network->dim(), "RbfFitter::Fit(): points have "
                                                        << points.rows()
                                                        << " rows, the network has dimension "
                                                        << network->dim());
  VFA_THROW_UNLESS(points.cols() == targets.size() && targets.size() > 0,
                   "RbfFitter::Fit(): " << points.cols() << " points and " << targets.size()
                                        << " targets");
  VFA_THROW_UNLESS(points.allFinite() && targets.allFinite(),
                   "RbfFitter::Fit(): patterns are not finite");
  const auto start = std::chrono::steady_clock::now();
  const Eigen::Index p = targets.size();
  Summary summary;
  summary.initial_neurons = network->num_neurons();
  summary.initial_rmse = RmseFromCost(network->SquaredError(points, targets), p);
  summary.rmse_history.push_back(summary.initial_rmse);
  const Box data_box = FeatureBoundingBox(*network, points);
  int epochs_above = 0;  // trailing epochs with training RMSE above insert_rmse
  for (int round = 0; round < options_.max_rounds; ++round) {
    const RbfFitObjective objective(*network, points, targets);
    Eigen::VectorXd theta = RbfFitObjective::ThetaFromNetwork(*network);
    TrainerSummary trained = trainer.Train(objective, &theta);
    ++summary.rounds;
    summary.epochs += trained.iterations;
    for (std::size_t r = 1; r < trained.records.size(); ++r) {
      const double rmse = RmseFromCost(trained.records[r].cost, p);
      summary.rmse_history.push_back(rmse);
      epochs_above = rmse > options_.insert_rmse ? epochs_above + 1 : 0;
    }
    summary.termination = trained.termination;
    summary.message = trained.message;
    const bool usable = trained.IsUsable() && objective.ApplyTheta(theta, network);
    summary.round_summaries.push_back(std::move(trained));
    if (!usable) {
      summary.termination = TerminationType::kFailure;
      summary.message = "round " + std::to_string(round + 1) + ": " + summary.message;
      break;
    }
    const TerminationType why = summary.round_summaries.back().termination;
    if (why == TerminationType::kUserStop || round + 1 == options_.max_rounds) break;

    int changes = 0;
    if (options_.merge) {
      const int merged = MergeCloseNeurons(options_.merge_distance, network);
      summary.merged += merged;
      changes += merged;
    }
    if (options_.prune) {
      const int pruned = PruneNeurons(options_.prune_min_weight, data_box,
                                      options_.prune_max_distance_outside, network);
      summary.pruned += pruned;
      changes += pruned;
    }
    if (options_.insert && epochs_above >= options_.insert_patience &&
        network->num_neurons() < options_.max_neurons) {
      Eigen::VectorXd values;
      network->EvaluateBatch(points, &values);
      const int room = options_.max_neurons - network->num_neurons();
      const int inserted = InsertNeuronsAtLargestErrors(
          points, values - targets, options_.insert_rmse,
          std::min(room, options_.max_insertions_per_round), options_.insert_sigma,
          options_.merge ? options_.merge_distance : 0.0, network);
      summary.inserted += inserted;
      changes += inserted;
      if (inserted > 0) epochs_above = 0;
    }
    if (changes == 0 && why == TerminationType::kConvergence) break;
  }
  summary.final_neurons = network->num_neurons();
  summary.final_rmse = RmseFromCost(network->SquaredError(points, targets), p);
  summary.total_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace vfa
