#include "autoland/autoland_value_function.h"

#include "autoland/autoland_evaluation.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <utility>
#include <vector>

#include "common/patterns_csv.h"
#include "common/seeded_subset.h"
#include "vfa/assert.h"
#include "vfa/pattern_value_iteration.h"
#include "vfa/random.h"
#include "vfa/rbf_fitter.h"
#include "vfa/solvers/candidate_set_maximizer.h"
#include "vfa/solvers/make_trainer.h"
#include "vfa/structure_adaptation.h"

namespace vfa::experiments {

Eigen::MatrixXd GridActions(const Box& bounds, int count) {
  return solvers::CandidateSetMaximizer({solvers::CandidateSetMaximizer::Generator::kGrid, count})
      .Candidates(bounds, nullptr);
}

namespace {

// The widths that follow the height profile, each with its own floor (1: it stays sigma). One
// list, so that SetHeightWidths and the choice of a diagonal network cannot disagree.
std::array<std::pair<int, double>, 3> HeightProfileFloors(const AutolandConfig& config) {
  return {{{dynamics::kDh, config.height_width_floor},
           {dynamics::kDx, config.distance_width_floor},
           {dynamics::kVh, config.sink_width_floor}}};
}

}  // namespace

bool HeightWidths(const AutolandConfig& config) {
  const auto floors = HeightProfileFloors(config);
  return config.epochs == 0 &&
         std::any_of(floors.begin(), floors.end(), [](const auto& f) { return f.second < 1.0; });
}

RbfNetwork UntrainedNeurons(const AutolandConfig& config, const Eigen::MatrixXd& points,
                            const Eigen::VectorXd& targets, const Box& scaling, int count) {
  // Diagonal when a width follows the height profile (a floor < 1).
  const bool height_widths = HeightWidths(config);
  const bool diagonal = config.shape == "diagonal" || height_widths;
  RbfNetwork network(5, diagonal ? RbfNetwork::Shape::kDiagonal : RbfNetwork::Shape::kIsotropic);
  network.set_input_scaling(scaling);
  NeuronPlacement placement;
  placement.count = count;
  placement.sigma = config.sigma;
  PlaceNeuronsOnPatterns(placement, points, targets, &network);
  if (height_widths) SetHeightWidths(config, &network);
  return network;
}

void SetHeightWidths(const AutolandConfig& config, RbfNetwork* network) {
  VFA_THROW_UNLESS(network != nullptr && network->shape() == RbfNetwork::Shape::kDiagonal &&
                       network->dim() == 5,
                   "SetHeightWidths(): expected a diagonal 5-D network over the aircraft state");
  Eigen::VectorXd parameters = network->parameters();
  const int per_neuron = network->parameters_per_neuron();
  const double offset = 1000.0 * config.height_width_offset;  // km -> m
  const double scale = 1000.0 * config.height_width_scale;
  for (int i = 0; i < network->num_neurons(); ++i) {
    // The neuron's height, back from feature space (u = (z - offset) .* scale).
    const Eigen::Index at = static_cast<Eigen::Index>(i) * per_neuron;  // [mu, sigma, w, theta]
    const double height = parameters(at + dynamics::kDh) / network->input_scale()(dynamics::kDh) +
                          network->input_offset()(dynamics::kDh);
    const double ratio = (height + offset) / scale;
    for (const auto& [dim, floor] : HeightProfileFloors(config)) {
      parameters(at + network->dim() + dim) *= std::clamp(ratio, floor, 1.0);
    }
  }
  network->set_parameters(parameters);
}

void AddEdgeCorrection(const AutolandConfig& config, const dynamics::AutolandTask& task,
                       const Eigen::MatrixXd& points, const std::vector<int>& levels,
                       RbfNetwork* network, nlohmann::json* info) {
  VFA_THROW_UNLESS(network != nullptr && info != nullptr && network->dim() == 5 &&
                       static_cast<Eigen::Index>(levels.size()) == points.cols(),
                   "AddEdgeCorrection(): expected a 5-D network and one level per point");
  if (config.edge_neurons == 0) return;
  const double edge = task.options().target_region.upper(dynamics::kDx);
  const double near = task.options().target_region.lower(dynamics::kDx);
  std::vector<int> touchdowns;
  for (Eigen::Index j = 0; j < points.cols(); ++j) {
    if (levels[j] == 0 && points(dynamics::kDx, j) > 0.5 * (near + edge)) touchdowns.push_back(j);
  }
  const int count = std::min(config.edge_neurons, static_cast<int>(touchdowns.size()));
  if (count == 0) {  // no touchdown in the far half: nothing to mirror
    *info = {{"neurons", 0}, {"far_edge_km", edge / 1000.0}};
    return;
  }
  Rng rng(config.seed ^ 0xed9eULL);  // a seeded subset, as for max_patterns
  const std::vector<int> order =
      PartialShuffle(static_cast<int>(touchdowns.size()), count, &rng);
  Eigen::MatrixXd mirrored(5, count);
  for (int j = 0; j < count; ++j) {
    mirrored.col(j) = points.col(touchdowns[order[j]]);
    mirrored(dynamics::kDx, j) = 2.0 * edge - mirrored(dynamics::kDx, j);
  }
  // The correction's neurons, shaped as pattern neurons there would be.
  RbfNetwork correction(5, network->shape());
  correction.set_input_scaling(network->input_offset(), network->input_scale());
  NeuronPlacement placement;
  placement.count = count;
  placement.sigma = config.sigma;
  PlaceNeuronsOnPatterns(placement, mirrored, Eigen::VectorXd::Zero(count), &correction);
  if (network->shape() == RbfNetwork::Shape::kDiagonal) SetHeightWidths(config, &correction);
  Eigen::VectorXd before;
  network->EvaluateBatch(mirrored, &before);
  const Eigen::VectorXd weights = -before.cwiseQuotient(NeuronDensity(correction, mirrored));
  for (int j = 0; j < count; ++j) {
    network->AddNeuron(correction.center(j), correction.sigma(j), weights(j), 0.0);
  }
  Eigen::VectorXd after;
  network->EvaluateBatch(mirrored, &after);
  *info = {{"neurons", count},
           {"far_edge_km", edge / 1000.0},
           {"mean_value_before", before.mean()},
           {"mean_value_after", after.mean()}};
  std::fprintf(stderr, "[3/5] edge correction: %d neurons beyond d_x = %g km, mean V there %g -> %g\n",
               count, edge / 1000.0, before.mean(), after.mean());
}

// Terminal failures labelled V = 0 (option failure_patterns): touchdowns (d_h in [-100 m, 0])
// outside table 1's target region, with the other components uniform in the backward patterns'
// bounding box (d_x from 0). By the task's definition such a state ends the episode without
// reaching the target, so its value is 0; without them the fit only ever sees positive values
// and extrapolates "low is good" to fast, steep touchdowns (docs/autoland.md).
void AddFailurePatterns(const AutolandConfig& config, const dynamics::AutolandTask& task,
                        LabelledPatterns* p, nlohmann::json* info) {
  if (config.failure_patterns == 0 || p->size() == 0) return;
  const Eigen::VectorXd low = p->states.rowwise().minCoeff(), high = p->states.rowwise().maxCoeff();
  Rng rng(config.seed ^ 0xfa11ULL);
  const int old = p->size(), added = config.failure_patterns;
  p->states.conservativeResize(5, old + added);
  p->values.conservativeResize(old + added);
  p->steps.conservativeResize(old + added);
  p->trajectory.conservativeResize(old + added);
  for (int j = old; j < old + added;) {
    Eigen::VectorXd z(5);
    for (int i = 0; i < 5; ++i) z(i) = Uniform(low(i), high(i), &rng);
    z(dynamics::kDx) = Uniform(0.0, high(dynamics::kDx), &rng);
    z(dynamics::kDh) = Uniform(-100.0, 0.0, &rng);
    if (task.IsSuccessfulTouchdown(z)) continue;
    p->states.col(j) = z;
    p->values(j) = 0.0;
    p->steps(j) = -1;
    p->trajectory(j) = -1;
    ++j;
  }
  (*info)["failure_patterns"] = added;
}

// Stage 3: neurons on patterns, RbfFitter (merge/prune/insert) with the named trainer.
RbfNetwork FitValueFunction(const AutolandConfig& config, const dynamics::AutolandTask& task,
                            const Dynamics* forward, const LabelledPatterns& all,
                            nlohmann::json* info) {
  if (all.size() == 0) {
    // Nothing to fit (e.g. forward exploration that never landed): V = 0 everywhere, so the
    // greedy policy has no preference. Reported, not an error, so that ablations get a row.
    std::fprintf(stderr, "[3/5] value function: no patterns, V = 0 everywhere\n");
    *info = {{"patterns", 0}, {"fitter", config.fitter}, {"neurons", 0},
             {"report", "no patterns: V = 0"}};
    return RbfNetwork(5);
  }
  // A seeded random subset of max_patterns patterns, in pattern order.
  // Untrained (epochs=0), every neuron sits on a pattern of the subset, so it has `neurons`.
  const int count = std::min({all.size(), config.max_patterns,
                              config.epochs == 0 ? config.neurons : all.size()});
  Rng rng(config.seed ^ 0xf17ULL);
  std::vector<int> index = PartialShuffle(all.size(), count, &rng);
  std::sort(index.begin(), index.begin() + count);
  Eigen::MatrixXd points(5, count);
  Eigen::VectorXd targets(count);
  std::vector<int> levels(count);  // Steps to the target, for the backups and the edge neurons.
  for (int j = 0; j < count; ++j) {
    points.col(j) = all.states.col(index[j]);
    targets(j) = all.values(index[j]);
    levels[j] = all.steps(index[j]);
  }
  const ValueReading reading = config.value_reading();
  const bool height_widths = HeightWidths(config);
  RbfNetwork network = UntrainedNeurons(config, points, targets, PatternScalingBox(points),
                                        std::min(config.neurons, count));
  nlohmann::json iteration_info;
  if (config.epochs == 0 && config.value_iteration > 0) {
    PatternValueIteration::Options vi;
    vi.gamma = config.gamma;
    vi.max_sweeps = config.value_iteration;
    vi.threads = config.threads;
    vi.cutoff_sigmas = config.value_iteration_cutoff;
    vi.clip_sigmas = config.value_iteration_clip;
    vi.reading = reading;
    const Eigen::MatrixXd actions =
        GridActions(forward->action_bounds(), config.value_iteration_actions);
    const TerminalTest terminal = TaskEndings(task, ConfiguredLandingReward(config));
    Eigen::VectorXd values = targets;
    const PatternValueIteration::Summary s =
        PatternValueIteration(vi).Run(*forward, actions, terminal, points, levels, &values,
                                      &network);
    std::fprintf(stderr, "[3/5] value iteration: %s\n", s.BriefReport().c_str());
    iteration_info = {{"report", s.BriefReport()}, {"sweeps", s.sweeps},
                      {"max_change", s.max_change}, {"converged", s.converged},
                      {"mean_value_before", s.mean_value_before},
                      {"mean_value_after", s.mean_value_after},
                      {"terminal_successors", s.terminal_successors},
                      {"rewarded_successors", s.rewarded_successors},
                      {"mean_neighbours", s.mean_neighbours},
                      {"mean_candidates", s.mean_candidates}};
    targets = values;  // the RMSE below is against the backed-up values
  } else if (config.value_iteration > 0) {
    iteration_info = {{"report", "not applied: epochs > 0 (a trained network)"}};
  } else if (config.epochs == 0 && config.value_weights == "density") {
    // With w_i = y_i / D_i a crowd of patterns with equal labels sums to about that label
    // instead of growing with their number.
    network.set_weights(targets.cwiseQuotient(NeuronDensity(network, points, config.Threads())));
  } else if (config.epochs == 0 && reading.needs_density()) {
    // The labels as they are, in the weights of the reading.
    network.set_weights(
        reading.Weights(targets, NeuronDensity(network, points, config.Threads())));
  }
  if (config.epochs == 0) {
    // No training: the neurons on the patterns are the value function (theta_i = 0, w_i = the
    // label or the density-weighted label), a sum of Gaussian attractors.
    nlohmann::json edge_info;
    if (config.edge_neurons > 0) {
      AddEdgeCorrection(config, task, points, levels, &network, &edge_info);
    }
    Eigen::VectorXd values;
    reading.EvaluateBatch(network, points, &values, config.Threads());
    const double rmse = std::sqrt((values - targets).squaredNorm() / std::max(1, count));
    std::fprintf(stderr, "[3/5] value function: %d neurons on %d patterns, no training, RMSE %g\n",
                 network.num_neurons(), count, rmse);
    *info = {{"patterns", count}, {"fitter", "none (epochs=0)"},
             {"shape", network.shape() == RbfNetwork::Shape::kDiagonal ? "diagonal" : "isotropic"},
             {"height_widths", height_widths ? "on" : "off"},
             {"initial_neurons", network.num_neurons()}, {"neurons", network.num_neurons()},
             {"initial_rmse", rmse}, {"final_rmse", rmse}, {"epochs", 0},
             {"value_weights", config.value_weights},
             {"value_average", config.value_average},
             {"report", "neurons on patterns, no training"}};
    if (!iteration_info.is_null()) (*info)["value_iteration"] = iteration_info;
    if (!edge_info.is_null()) (*info)["edge_correction"] = edge_info;
    return network;
  }
  solvers::TrainerSettings settings;
  settings.max_iterations = config.epochs;
  const auto trainer = solvers::MakeTrainer(config.fitter, settings);
  RbfFitter::Options fit;
  fit.max_rounds = config.rounds;
  fit.merge = config.merge;
  fit.prune = config.prune;
  fit.insert = config.insert;
  fit.insert_sigma = config.insert_sigma;
  fit.max_neurons = config.max_neurons;
  const RbfFitter::Summary s = RbfFitter(fit).Fit(*trainer, points, targets, &network);
  std::fprintf(stderr, "[3/5] value function (%s, %d patterns): %s\n", config.fitter.c_str(),
               count, s.BriefReport().c_str());
  *info = {{"patterns", count},          {"fitter", config.fitter},
           {"initial_neurons", s.initial_neurons}, {"neurons", s.final_neurons},
           {"initial_rmse", s.initial_rmse}, {"final_rmse", s.final_rmse},
           {"rounds", s.rounds},         {"epochs", s.epochs},
           {"merged", s.merged},         {"pruned", s.pruned},
           {"inserted", s.inserted},     {"report", s.BriefReport()}};
  if (!iteration_info.is_null()) (*info)["value_iteration"] = iteration_info;
  return network;
}

}  // namespace vfa::experiments
