#include "projections/learn_projections.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>
#include <vector>

#include "common/config_archive.h"
#include "common/output.h"
#include "vfa/dynamics/aircraft_controllers.h"
#include "vfa/dynamics/aircraft_dynamics.h"
#include "vfa/dynamics/autoland.h"
#include "vfa/dynamics/autoland_episodes.h"
#include "vfa/forward_exploration.h"
#include "vfa/learned_projection.h"
#include "vfa/solvers/make_trainer.h"
#include "vfa/statistics.h"

namespace vfa::experiments {
namespace {

using dynamics::AircraftStateToPaperUnits;
using Clock = std::chrono::steady_clock;

const char* const kDimensionNames[] = {"d_x [km]", "d_h [km]", "alpha [deg]", "V_x [km/h]",
                                       "V_h [km/h]"};

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

std::vector<int> ParseHidden(const std::string& text, std::string* error) {
  std::vector<int> sizes;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    try {
      std::size_t used = 0;
      const int size = std::stoi(item, &used);
      if (used != item.size() || size < 1) throw std::invalid_argument(item);
      sizes.push_back(size);
    } catch (const std::exception&) {
      if (error != nullptr) *error = "hidden is '" + text + "', expected sizes >= 1 like 48,48";
      return {};
    }
  }
  if (sizes.empty() && error != nullptr) *error = "hidden is empty, expected sizes like 48,48";
  return sizes;
}

// The landing region of the issue: table 1's start region down to its target region, i.e. the
// union of both boxes, with d_h from the ground (0 km) to the top of the start region. Paper units.
Box LandingRegionPaperUnits() {
  const Box start = dynamics::AutolandTask::PaperStartRegion();
  const Box target = dynamics::AutolandTask::PaperTargetRegion();
  Eigen::VectorXd lower = AircraftStateToPaperUnits(start.lower.cwiseMin(target.lower));
  Eigen::VectorXd upper = AircraftStateToPaperUnits(start.upper.cwiseMax(target.upper));
  lower(dynamics::kDh) = 0.0;
  upper(dynamics::kDh) = AircraftStateToPaperUnits(start.upper)(dynamics::kDh);
  return Box(lower, upper);
}

// Converts SI state differences (columns) to paper units (the conversion is linear).
Eigen::MatrixXd ErrorsToPaperUnits(const Eigen::MatrixXd& errors_si) {
  Eigen::MatrixXd out(errors_si.rows(), errors_si.cols());
  for (Eigen::Index j = 0; j < errors_si.cols(); ++j) {
    out.col(j) = AircraftStateToPaperUnits(errors_si.col(j));
  }
  return out;
}

// Per dimension: RMSE, 99th percentile and maximum of |error| (paper units, one column each).
nlohmann::json ErrorStats(const Eigen::MatrixXd& errors) {
  std::vector<double> rmse, p99, max;
  for (Eigen::Index k = 0; k < errors.rows(); ++k) {
    std::vector<double> abs(errors.cols());
    for (Eigen::Index j = 0; j < errors.cols(); ++j) abs[j] = std::abs(errors(k, j));
    std::sort(abs.begin(), abs.end());
    const double n = static_cast<double>(abs.size());
    rmse.push_back(abs.empty() ? 0.0 : std::sqrt(errors.row(k).squaredNorm() / n));
    // Nearest-rank 99th percentile.
    const std::size_t rank = abs.empty() ? 0 : static_cast<std::size_t>(std::ceil(0.99 * n)) - 1;
    p99.push_back(abs.empty() ? 0.0 : abs[rank]);
    max.push_back(abs.empty() ? 0.0 : abs.back());
  }
  return {{"rmse", rmse}, {"p99", p99}, {"max", max}, {"count", errors.cols()}};
}

struct Aircraft {
  std::unique_ptr<dynamics::AircraftDynamics> model;
  dynamics::AutolandTask task;
};

TransitionDataset Explore(const LearnProjectionsConfig& config, const Aircraft& aircraft, int count,
                          std::uint64_t seed, ForwardExplorationSummary* summary) {
  const dynamics::AircraftDynamics& model = *aircraft.model;
  TransitionDataset data(model.state_size(), model.action_size(), model.time_step(),
                         model.action_bounds());
  ForwardExplorationOptions options;
  options.num_transitions = count;
  options.seed = seed;
  options.actions_per_state = config.actions_per_state;
  options.explore_every = config.explore_every;
  options.record_policy_steps = config.record_policy_steps;
  options.uniform_action_probability = config.uniform_action_probability;
  options.action_noise_fraction = config.action_noise_fraction;
  options.state_jitter = config.state_jitter * dynamics::AircraftStateFromPaperUnits(
                                                   (Eigen::VectorXd(5) << 0.5, 0.2, 2, 20, 20)
                                                       .finished());
  options.max_episode_steps = aircraft.task.options().max_steps;
  auto controller = std::make_shared<dynamics::ReferenceController>(model.model());
  const dynamics::AutolandTask& task = aircraft.task;
  *summary = ExploreAlongEpisodes(
      model,
      [controller, &task](Rng* rng) {
        controller->Reset();
        return task.SampleStart(rng);
      },
      [controller](CRef state, Rng* rng, Eigen::VectorXd* action) {
        controller->Act(state, rng, action);
      },
      [&task](CRef state, int steps) {
        return task.Classify(state, steps) != dynamics::AutolandOutcome::kInFlight;
      },
      options, &data);
  return data;
}

nlohmann::json TrainingJson(const TrainerSummary& summary, double seconds) {
  return {{"report", summary.BriefReport()},
          {"termination", ToString(summary.termination)},
          {"initial_cost", summary.initial_cost},
          {"final_cost", summary.final_cost},
          {"epochs", summary.iterations},
          {"seconds", seconds}};
}

// One-step errors (to - truth) of a projection on held-out data, paper units.
Eigen::MatrixXd OneStepErrors(const ProjectionNetwork& net, const TransitionDataset& test) {
  const bool forward = net.direction() == ProjectionNetwork::Direction::kForward;
  const Eigen::MatrixXd from = forward ? test.states() : test.next_states();
  const Eigen::MatrixXd truth = forward ? test.next_states() : test.states();
  Eigen::MatrixXd predicted;
  net.PredictBatch(from, test.actions(), &predicted);
  return ErrorsToPaperUnits(predicted - truth);
}

nlohmann::json OneStepJson(const Eigen::MatrixXd& errors, const Eigen::VectorXd& target) {
  nlohmann::json stats = ErrorStats(errors);
  std::vector<bool> meets;
  for (int k = 0; k < target.size(); ++k) meets.push_back(stats["rmse"][k].get<double>() < target(k));
  stats["rmse_below_target"] = meets;
  return stats;
}

// Drift of the learned P+ replaying the true episodes' actions (open loop), and landings of the
// reference controller flown through the learned P+ (closed loop) against the true model.
nlohmann::json Rollouts(const LearnProjectionsConfig& config, const Aircraft& aircraft,
                        const LearnedProjection& learned) {
  dynamics::ReferenceController controller(aircraft.model->model());
  std::vector<Eigen::VectorXd> drift_100, drift_end;
  std::vector<int> end_steps;
  int true_landed = 0, both_landed = 0, learned_landed = 0, same_outcome = 0;
  nlohmann::json learned_outcomes = nlohmann::json::object();
  for (int k = 0; k < config.rollout_episodes; ++k) {
    // Starts independent of the exploration seeds (seed_seq {seed, 7919, k}).
    std::seed_seq seeds{static_cast<std::uint32_t>(config.seed),
                        static_cast<std::uint32_t>(config.seed >> 32), 7919u,
                        static_cast<std::uint32_t>(k)};
    Rng rng(seeds);
    const Eigen::VectorXd start = aircraft.task.SampleStart(&rng);
    Rng true_rng(rng), learned_rng(rng);
    const dynamics::AutolandEpisode truth = dynamics::RunAutolandEpisode(
        *aircraft.model, aircraft.task, &controller, start, &true_rng, true);
    Eigen::VectorXd state = start, next(5);
    bool finite = true;
    for (int t = 0; t < truth.steps && finite; ++t) {
      finite = learned.TryStep(state, truth.actions.col(t), &next).ok;
      state = next;
      if (t + 1 == 100 && finite) {
        drift_100.push_back(AircraftStateToPaperUnits(state - truth.states.col(t + 1)));
      }
    }
    if (finite) {
      drift_end.push_back(AircraftStateToPaperUnits(state - truth.final_state));
      end_steps.push_back(truth.steps);
    }
    const dynamics::AutolandEpisode flown = dynamics::RunAutolandEpisode(
        learned, aircraft.task, &controller, start, &learned_rng, false);
    const bool t_landed = truth.outcome == dynamics::AutolandOutcome::kLanded;
    const bool l_landed = flown.outcome == dynamics::AutolandOutcome::kLanded;
    true_landed += t_landed;
    learned_landed += l_landed;
    both_landed += t_landed && l_landed;
    same_outcome += truth.outcome == flown.outcome;
    const std::string name = dynamics::ToString(flown.outcome);
    learned_outcomes[name] = learned_outcomes.value(name, 0) + 1;
  }
  auto to_matrix = [](const std::vector<Eigen::VectorXd>& columns) {
    Eigen::MatrixXd m(5, static_cast<Eigen::Index>(columns.size()));
    for (std::size_t j = 0; j < columns.size(); ++j) m.col(static_cast<Eigen::Index>(j)) = columns[j];
    return m;
  };
  const Interval interval = WilsonInterval95(both_landed, std::max(true_landed, 1));
  nlohmann::json touchdown = ErrorStats(to_matrix(drift_end));
  if (!end_steps.empty()) {
    touchdown["min_steps"] = *std::min_element(end_steps.begin(), end_steps.end());
    touchdown["max_steps"] = *std::max_element(end_steps.begin(), end_steps.end());
  }
  return {{"episodes", config.rollout_episodes},
          {"drift_100_steps", ErrorStats(to_matrix(drift_100))},
          {"drift_at_true_touchdown", touchdown},
          {"true_landed", true_landed},
          {"learned_landed", learned_landed},
          {"learned_landed_when_true_landed", both_landed},
          {"landing_agreement", true_landed > 0 ? double(both_landed) / true_landed : -1.0},
          {"landing_agreement_wilson95", {interval.lower, interval.upper}},
          {"same_outcome", same_outcome},
          {"learned_outcomes", learned_outcomes}};
}

// The trainer of both networks by name (LearnProjectionsConfig::fitter).
bool FitterNameIsValid(const std::string& name, std::string* error) {
  try {
    solvers::MakeTrainer(name, solvers::TrainerSettings());
    return true;
  } catch (const std::invalid_argument& e) {
    *error = e.what();
    return false;
  }
}

}  // namespace

std::unique_ptr<Trainer> LearnProjectionsConfig::MakeFitter() const {
  solvers::TrainerSettings settings;
  settings.max_iterations = epochs;
  settings.callbacks.push_back(PrintProgress(std::max(1, epochs / 5)));
  return solvers::MakeTrainer(fitter == "rprop" ? variant : fitter, settings);
}

ProjectionNetwork::TrainingOptions LearnProjectionsConfig::TrainingOptions() const {
  ProjectionNetwork::TrainingOptions training;
  training.hidden_layers = ParseHidden(hidden, nullptr);
  training.hidden_activation = ActivationFromString(activation);
  training.seed = seed;
  if (exact_pitch_update) {
    training.known_action_coupling = Eigen::MatrixXd::Zero(5, 2);
    training.known_action_coupling(dynamics::kAlpha, dynamics::kPitchRate) = 1.0;  // eq. 18
  }
  return training;
}

bool LearnProjectionsConfig::IsValid(std::string* error) const {
  std::ostringstream out;
  std::string detail;
  dynamics::AircraftIntegrator unused{};
  if (samples < 1) {
    out << "samples is " << samples << ", expected >= 1";
  } else if (test_samples < 1) {
    out << "test_samples is " << test_samples << ", expected >= 1";
  } else if (ParseHidden(hidden, &detail).empty()) {
    out << detail;
  } else if (activation != "tanh" && activation != "logistic") {
    out << "activation is '" << activation << "', expected tanh or logistic";
  } else if (variant != "rprop+" && variant != "rprop-" && variant != "irprop+" &&
             variant != "irprop-") {
    out << "variant is '" << variant << "', expected rprop+, rprop-, irprop+ or irprop-";
  } else if (fitter != "rprop" && !FitterNameIsValid(fitter, &detail)) {
    out << "fitter is '" << fitter << "': " << detail;
  } else if (epochs < 1) {
    out << "epochs is " << epochs << ", expected >= 1";
  } else if (actions_per_state < 0) {
    out << "actions_per_state is " << actions_per_state << ", expected >= 0";
  } else if (explore_every < 1) {
    out << "explore_every is " << explore_every << ", expected >= 1";
  } else if (actions_per_state == 0 && !record_policy_steps) {
    out << "nothing to record: actions_per_state is 0 and record_policy_steps is false";
  } else if (!(uniform_action_probability >= 0 && uniform_action_probability <= 1)) {
    out << "uniform_action_probability must lie in [0, 1]";
  } else if (!(action_noise_fraction >= 0 && action_noise_fraction <= 1)) {
    out << "action_noise_fraction must lie in [0, 1]";
  } else if (!(state_jitter >= 0 && std::isfinite(state_jitter))) {
    out << "state_jitter must be finite and >= 0";
  } else if (rollout_episodes < 0) {
    out << "rollout_episodes is " << rollout_episodes << ", expected >= 0";
  } else if (!dynamics::FromString(integrator, &unused)) {
    out << "integrator is '" << integrator << "', expected euler or cvode";
  } else {
    return true;
  }
  if (error != nullptr) *error = out.str();
  return false;
}

nlohmann::json RunLearnProjections(const LearnProjectionsConfig& config, const std::string& out_dir) {
  std::string error;
  if (!config.IsValid(&error)) throw std::invalid_argument("learn-projections: " + error);
  EnsureDirectory(out_dir);
  const Clock::time_point begin = Clock::now();
  Aircraft aircraft{dynamics::MakeAircraftDynamics(config.integrator), dynamics::AutolandTask()};

  ForwardExplorationSummary train_summary, test_summary;
  const TransitionDataset train = Explore(config, aircraft, config.samples, config.seed, &train_summary);
  // Held-out data: other episodes (other start states) and other explored actions.
  const TransitionDataset test =
      Explore(config, aircraft, config.test_samples, config.seed ^ 0x9e3779b97f4a7c15ULL, &test_summary);
  std::fprintf(stderr, "exploration: train %s; test %s (%.1f s)\n", train_summary.message.c_str(),
               test_summary.message.c_str(), Seconds(begin));
  if (config.save_data) {
    train.Save(out_dir + "/train.csv");
    test.Save(out_dir + "/test.csv");
  }

  const ProjectionNetwork::TrainingOptions training = config.TrainingOptions();
  const std::unique_ptr<Trainer> fitter = config.MakeFitter();
  const Trainer& trainer = *fitter;
  TrainerSummary forward_summary, inverse_summary;
  Clock::time_point t0 = Clock::now();
  ProjectionNetwork forward = ProjectionNetwork::Train(
      train, ProjectionNetwork::Direction::kForward, training, trainer, &forward_summary);
  const double forward_seconds = Seconds(t0);
  std::fprintf(stderr, "P+: %s\n", forward_summary.BriefReport().c_str());
  t0 = Clock::now();
  ProjectionNetwork inverse = ProjectionNetwork::Train(
      train, ProjectionNetwork::Direction::kInverse, training, trainer, &inverse_summary);
  const double inverse_seconds = Seconds(t0);
  std::fprintf(stderr, "P-: %s\n", inverse_summary.BriefReport().c_str());
  forward.Save(out_dir + "/p_plus.txt");
  inverse.Save(out_dir + "/p_minus.txt");
  const LearnedProjection learned(forward, inverse);

  const Box region = LandingRegionPaperUnits();
  const Eigen::VectorXd target = 0.01 * (region.upper - region.lower);
  const Eigen::MatrixXd forward_errors = OneStepErrors(forward, test);
  const Eigen::MatrixXd inverse_errors = OneStepErrors(inverse, test);
  Eigen::MatrixXd successors, recovered;
  forward.PredictBatch(test.states(), test.actions(), &successors);
  inverse.PredictBatch(successors, test.actions(), &recovered);
  const Eigen::MatrixXd consistency = ErrorsToPaperUnits(recovered - test.states());

  t0 = Clock::now();
  const nlohmann::json rollouts = Rollouts(config, aircraft, learned);
  std::fprintf(stderr, "rollouts: %.1f s\n", Seconds(t0));

  std::vector<std::string> names(std::begin(kDimensionNames), std::end(kDimensionNames));
  const nlohmann::json results = {
      {"experiment", "learn_projections_aircraft"},
      {"seed", config.seed},
      {"dimensions", names},
      {"landing_region_lower", std::vector<double>(region.lower.data(), region.lower.data() + 5)},
      {"landing_region_upper", std::vector<double>(region.upper.data(), region.upper.data() + 5)},
      {"target_rmse", std::vector<double>(target.data(), target.data() + 5)},
      {"exploration",
       {{"train", {{"recorded", train_summary.recorded}, {"failed_steps", train_summary.failed_steps},
                   {"episodes", train_summary.episodes}, {"message", train_summary.message}}},
        {"test", {{"recorded", test_summary.recorded}, {"failed_steps", test_summary.failed_steps},
                  {"episodes", test_summary.episodes}, {"message", test_summary.message}}}}},
      {"training", {{"p_plus", TrainingJson(forward_summary, forward_seconds)},
                    {"p_minus", TrainingJson(inverse_summary, inverse_seconds)},
                    {"parameters", forward.mlp().num_parameters()},
                    {"fitter", std::string(trainer.name())},
                    {"exact_pitch_update", config.exact_pitch_update}}},
      {"one_step", {{"p_plus", OneStepJson(forward_errors, target)},
                    {"p_minus", OneStepJson(inverse_errors, target)}}},
      {"consistency", ErrorStats(consistency)},
      {"rollouts", rollouts},
      {"seconds", Seconds(begin)}};
  WriteJson(out_dir + "/results.json", results);
  LearnProjectionsConfig copy = config;
  JsonWriter writer;
  copy.Serialize(&writer);
  WriteJson(out_dir + "/config.json", {{"config", writer.json()}, {"build", BuildInfo()}});
  return results;
}

std::string ProjectionErrorTable(const nlohmann::json& r) {
  std::ostringstream out;
  char line[256];
  const nlohmann::json& p = r["one_step"]["p_plus"];
  const nlohmann::json& m = r["one_step"]["p_minus"];
  const nlohmann::json& c = r["consistency"];
  const nlohmann::json& d = r["rollouts"]["drift_100_steps"];
  const nlohmann::json& e = r["rollouts"]["drift_at_true_touchdown"];
  out << "held-out one-step error (" << p["count"].get<int>() << " transitions), consistency "
      << "|P-(P+(z,a),a) - z|, open-loop drift (" << d["count"].get<int>() << " episodes):\n";
  std::snprintf(line, sizeof(line), "%-12s %8s | %9s %9s | %9s %9s | %9s %9s | %9s %9s\n",
                "dimension", "1% range", "P+ RMSE", "P+ p99", "P- RMSE", "P- p99", "cons RMSE",
                "cons p99", "drift@100", "drift@TD");
  out << line;
  for (int k = 0; k < 5; ++k) {
    std::snprintf(line, sizeof(line), "%-12s %8.3f | %9.4f %9.4f | %9.4f %9.4f | %9.4f %9.4f | "
                  "%9.4f %9.4f\n",
                  r["dimensions"][k].get<std::string>().c_str(), r["target_rmse"][k].get<double>(),
                  p["rmse"][k].get<double>(), p["p99"][k].get<double>(), m["rmse"][k].get<double>(),
                  m["p99"][k].get<double>(), c["rmse"][k].get<double>(), c["p99"][k].get<double>(),
                  d["rmse"][k].get<double>(), e["rmse"][k].get<double>());
    out << line;
  }
  const nlohmann::json& ro = r["rollouts"];
  std::snprintf(line, sizeof(line),
                "landing agreement: learned P+ lands in %d of %d episodes the true model lands "
                "(%.3f, 95%% [%.3f, %.3f]); same outcome in %d of %d\n",
                ro["learned_landed_when_true_landed"].get<int>(), ro["true_landed"].get<int>(),
                ro["landing_agreement"].get<double>(),
                ro["landing_agreement_wilson95"][0].get<double>(),
                ro["landing_agreement_wilson95"][1].get<double>(), ro["same_outcome"].get<int>(),
                ro["episodes"].get<int>());
  out << line;
  return out.str();
}

}  // namespace vfa::experiments
