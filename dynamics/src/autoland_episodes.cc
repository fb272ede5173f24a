#include "vfa/dynamics/autoland_episodes.h"

#include "vfa/random.h"
#include "vfa/statistics.h"

#include <algorithm>
#include <sstream>
#include <utility>

#include "vfa/assert.h"

namespace vfa::dynamics {

AutolandEpisode RunAutolandEpisode(const Dynamics& dynamics, const AutolandTask& task,
                                   AircraftController* controller, CRef start,
                                   std::mt19937_64* rng, bool record_trace) {
  VFA_THROW_UNLESS(controller != nullptr && rng != nullptr,
                   "RunAutolandEpisode(): controller or rng is null");
  VFA_THROW_UNLESS(start.size() == kAircraftStateSize && dynamics.state_size() == kAircraftStateSize,
                   "RunAutolandEpisode(): start has size " << start.size() << ", expected "
                                                           << kAircraftStateSize);
  AutolandEpisode episode;
  episode.start_state = start;
  controller->Reset();
  const int max_steps = task.options().max_steps;
  std::vector<Eigen::VectorXd> states;
  std::vector<Eigen::VectorXd> actions;
  if (record_trace) states.push_back(start);
  Eigen::VectorXd state = start;
  Eigen::VectorXd action(kAircraftActionSize);
  Eigen::VectorXd next(kAircraftStateSize);
  while (episode.outcome == AutolandOutcome::kInFlight && episode.steps < max_steps) {
    controller->Act(state, rng, &action);
    const StepStatus status = dynamics.TryStep(state, action, &next);
    ++episode.steps;
    if (record_trace) {
      actions.push_back(action);
      states.push_back(next);
    }
    state = next;
    if (!status.ok) {
      episode.outcome = AutolandOutcome::kStepFailed;
      episode.message = status.message;
      break;
    }
    episode.outcome = task.Classify(state, episode.steps);
  }
  episode.final_state = state;
  if (record_trace) {
    episode.states.resize(kAircraftStateSize, static_cast<Eigen::Index>(states.size()));
    for (size_t i = 0; i < states.size(); ++i) episode.states.col(static_cast<Eigen::Index>(i)) = states[i];
    episode.actions.resize(kAircraftActionSize, static_cast<Eigen::Index>(actions.size()));
    for (size_t i = 0; i < actions.size(); ++i) episode.actions.col(static_cast<Eigen::Index>(i)) = actions[i];
  }
  return episode;
}

bool AutolandRunOptions::IsValid(std::string* error) const {
  std::string detail;
  std::ostringstream out;
  AircraftIntegrator unused{};
  if (controller != "reference" && controller != "random" && controller != "constant") {
    out << "controller is '" << controller << "', expected reference, random or constant";
  } else if (!FromString(integrator, &unused)) {
    out << "integrator is '" << integrator << "', expected euler or cvode";
  } else if (runs < 1) {
    out << "runs is " << runs << ", expected >= 1";
  } else if (num_traces < 0) {
    out << "num_traces is " << num_traces << ", expected >= 0";
  } else if (constant_action_paper.size() != kAircraftActionSize ||
             !constant_action_paper.allFinite()) {
    out << "constant_action_paper must be 2 finite numbers (p kN, r deg)";
  } else if (!reference.IsValid(&detail)) {
    out << "reference: " << detail;
  } else if (!dynamics.IsValid(&detail)) {
    out << "dynamics: " << detail;
  } else if (!task.IsValid(&detail)) {
    out << "task: " << detail;
  } else {
    return true;
  }
  if (error != nullptr) *error = out.str();
  return false;
}

AutolandSummary RunAutolandEpisodes(const AutolandRunOptions& options) {
  std::string error;
  VFA_THROW_UNLESS(options.IsValid(&error), "RunAutolandEpisodes(): invalid options: " << error);
  AircraftDynamics::Options dynamics_options = options.dynamics;
  FromString(options.integrator, &dynamics_options.integrator);
  const AircraftDynamics dynamics(dynamics_options);
  const AutolandTask task(options.task);
  const std::unique_ptr<AircraftController> controller = MakeAircraftController(
      options.controller, dynamics.model(),
      AircraftActionFromPaperUnits(options.constant_action_paper), options.reference);

  AutolandSummary summary;
  summary.runs = options.runs;
  for (AutolandOutcome ending : kAutolandEndings) summary.outcomes[ToString(ending)] = 0;
  long total_steps = 0;
  long success_steps = 0;
  for (int k = 0; k < options.runs; ++k) {
    Rng rng = TrialRng(options.seed, static_cast<std::uint64_t>(k));
    const Eigen::VectorXd start = task.SampleStart(&rng);
    const bool traced = k < options.num_traces;
    AutolandEpisode episode =
        RunAutolandEpisode(dynamics, task, controller.get(), start, &rng, traced);
    ++summary.outcomes[ToString(episode.outcome)];
    total_steps += episode.steps;
    summary.min_steps = k == 0 ? episode.steps : std::min(summary.min_steps, episode.steps);
    summary.max_steps = std::max(summary.max_steps, episode.steps);
    if (episode.outcome == AutolandOutcome::kLanded) {
      summary.min_success_steps = summary.successes == 0
                                      ? episode.steps
                                      : std::min(summary.min_success_steps, episode.steps);
      summary.max_success_steps = std::max(summary.max_success_steps, episode.steps);
      ++summary.successes;
      success_steps += episode.steps;
    }
    if (traced) summary.traces.push_back(std::move(episode));
  }
  summary.success_rate = static_cast<double>(summary.successes) / summary.runs;
  const Interval wilson = WilsonInterval95(summary.successes, summary.runs);
  summary.wilson_lower = wilson.lower;
  summary.wilson_upper = wilson.upper;
  summary.mean_steps = static_cast<double>(total_steps) / summary.runs;
  if (summary.successes > 0) {
    summary.mean_success_steps = static_cast<double>(success_steps) / summary.successes;
  }
  return summary;
}

std::string AutolandSummary::BriefReport() const {
  std::ostringstream out;
  out.precision(4);
  out << "success rate " << success_rate << " (" << successes << " of " << runs
      << "), 95% Wilson interval [" << wilson_lower << ", " << wilson_upper << "]\n";
  out << "outcomes:";
  for (const auto& [name, count] : outcomes) out << " " << name << "=" << count;
  out << "\nsteps: mean " << mean_steps << ", min " << min_steps << ", max " << max_steps;
  if (successes > 0) {
    out << "; landed: mean " << mean_success_steps << ", min " << min_success_steps << ", max "
        << max_success_steps;
  }
  out << "\n";
  return out.str();
}

std::string AutolandEpisodeCsv(const AutolandEpisode& episode) {
  VFA_THROW_UNLESS(episode.states.cols() == episode.steps + 1 &&
                       episode.actions.cols() == episode.steps,
                   "AutolandEpisodeCsv(): the episode was not traced");
  std::ostringstream out;
  out.precision(10);
  out << "t,d_x_km,d_h_km,alpha_deg,v_x_kmh,v_h_kmh,p_kn,r_deg\n";
  for (int t = 0; t <= episode.steps; ++t) {
    const Eigen::VectorXd state = AircraftStateToPaperUnits(episode.states.col(t));
    out << t;
    for (int i = 0; i < kAircraftStateSize; ++i) out << "," << state[i];
    if (t < episode.steps) {
      const Eigen::VectorXd action = AircraftActionToPaperUnits(episode.actions.col(t));
      out << "," << action[0] << "," << action[1] << "\n";
    } else {
      out << ",,\n";
    }
  }
  return out.str();
}

}  // namespace vfa::dynamics
