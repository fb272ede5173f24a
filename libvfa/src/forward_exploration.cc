#include "vfa/forward_exploration.h"

#include <random>
#include <sstream>

#include "vfa/assert.h"

namespace vfa {
namespace {

void CheckData(const char* method, const Dynamics& dynamics, const TransitionDataset* data) {
  VFA_THROW_UNLESS(data != nullptr, method << "(): data is null");
  VFA_THROW_UNLESS(data->state_size() == dynamics.state_size() &&
                       data->action_size() == dynamics.action_size(),
                   method << "(): the data set's sizes do not match the dynamics");
}

void Finish(const ForwardExplorationOptions& options, ForwardExplorationSummary* summary) {
  summary->complete = summary->recorded >= options.num_transitions;
  std::ostringstream out;
  out << summary->recorded << " transitions recorded from " << summary->attempted_steps
      << " steps (" << summary->failed_steps << " failed and dropped)";
  if (summary->episodes > 0) out << " over " << summary->episodes << " episodes";
  if (!summary->complete) out << "; gave up after max_attempts_factor * num_transitions steps";
  summary->message = out.str();
}

// Records (z, a, Step(z, a)) for z from `sample_state` and a uniform in the action bounds
// until options.num_transitions are recorded or the attempts run out.
template <typename StateSampler>
ForwardExplorationSummary ExploreUniformActions(const Dynamics& dynamics,
                                                const StateSampler& sample_state,
                                                const ForwardExplorationOptions& options,
                                                TransitionDataset* data) {
  Rng rng(options.seed);
  ForwardExplorationSummary summary;
  const long long max_attempts =
      static_cast<long long>(options.max_attempts_factor) * options.num_transitions;
  Eigen::VectorXd next(dynamics.state_size());
  data->Reserve(data->size() + options.num_transitions);
  while (summary.recorded < options.num_transitions && summary.attempted_steps < max_attempts) {
    const Eigen::VectorXd state = sample_state(&rng);
    const Eigen::VectorXd action = UniformPoints(dynamics.action_bounds(), 1, &rng).col(0);
    ++summary.attempted_steps;
    if (!dynamics.TryStep(state, action, &next).ok) {
      ++summary.failed_steps;
      continue;
    }
    data->Add(state, action, next);
    ++summary.recorded;
  }
  Finish(options, &summary);
  return summary;
}

}  // namespace

bool ForwardExplorationOptions::IsValid(std::string* error) const {
  std::ostringstream out;
  if (num_transitions < 1) {
    out << "num_transitions is " << num_transitions << ", expected >= 1";
  } else if (actions_per_state < 0) {
    out << "actions_per_state is " << actions_per_state << ", expected >= 0";
  } else if (!(uniform_action_probability >= 0 && uniform_action_probability <= 1)) {
    out << "uniform_action_probability must lie in [0, 1]";
  } else if (!(action_noise_fraction >= 0 && action_noise_fraction <= 1)) {
    out << "action_noise_fraction must lie in [0, 1]";
  } else if (!state_jitter.allFinite() || (state_jitter.array() < 0).any()) {
    out << "state_jitter must be finite and >= 0";
  } else if (explore_every < 1) {
    out << "explore_every is " << explore_every << ", expected >= 1";
  } else if (max_episode_steps < 1) {
    out << "max_episode_steps is " << max_episode_steps << ", expected >= 1";
  } else if (max_attempts_factor < 1) {
    out << "max_attempts_factor is " << max_attempts_factor << ", expected >= 1";
  } else {
    return true;
  }
  if (error != nullptr) *error = out.str();
  return false;
}

ForwardExplorationSummary ExploreBox(const Dynamics& dynamics, const Box& region,
                                     const ForwardExplorationOptions& options,
                                     TransitionDataset* data) {
  std::string error;
  VFA_THROW_UNLESS(options.IsValid(&error), "ExploreBox(): invalid options: " << error);
  CheckData("ExploreBox", dynamics, data);
  VFA_THROW_UNLESS(region.IsValid(&error) && region.dim() == dynamics.state_size(),
                   "ExploreBox(): the region must be a valid box of dimension "
                       << dynamics.state_size());
  return ExploreUniformActions(
      dynamics, [&region](Rng* rng) { return Eigen::VectorXd(UniformPoints(region, 1, rng).col(0)); },
      options, data);
}

ForwardExplorationSummary ExploreAtStates(const Dynamics& dynamics, const Eigen::MatrixXd& states,
                                          const ForwardExplorationOptions& options,
                                          TransitionDataset* data) {
  std::string error;
  VFA_THROW_UNLESS(options.IsValid(&error), "ExploreAtStates(): invalid options: " << error);
  CheckData("ExploreAtStates", dynamics, data);
  VFA_THROW_UNLESS(states.rows() == dynamics.state_size() && states.cols() >= 1,
                   "ExploreAtStates(): states is " << states.rows() << " x " << states.cols()
                                                   << ", expected " << dynamics.state_size()
                                                   << " rows and at least one column");
  VFA_THROW_UNLESS(states.allFinite(), "ExploreAtStates(): states are not all finite");
  const Eigen::Index n = states.cols();
  return ExploreUniformActions(
      dynamics,
      [&states, n](Rng* rng) {
        std::uniform_int_distribution<Eigen::Index> pick(0, n - 1);
        return Eigen::VectorXd(states.col(pick(*rng)));
      },
      options, data);
}

ForwardExplorationSummary ExploreAlongEpisodes(const Dynamics& dynamics, const StartSampler& start,
                                               const ExplorationPolicy& policy,
                                               const EpisodeDone& done,
                                               const ForwardExplorationOptions& options,
                                               TransitionDataset* data) {
  std::string error;
  VFA_THROW_UNLESS(options.IsValid(&error), "ExploreAlongEpisodes(): invalid options: " << error);
  CheckData("ExploreAlongEpisodes", dynamics, data);
  VFA_THROW_UNLESS(start && policy && done, "ExploreAlongEpisodes(): a callback is empty");
  const int s = dynamics.state_size();
  VFA_THROW_UNLESS(options.state_jitter.size() == 0 || options.state_jitter.size() == s,
                   "ExploreAlongEpisodes(): state_jitter has size " << options.state_jitter.size()
                                                                    << ", expected 0 or " << s);
  VFA_THROW_UNLESS(options.actions_per_state > 0 || options.record_policy_steps,
                   "ExploreAlongEpisodes(): nothing to record (actions_per_state is 0 and "
                   "record_policy_steps is false)");
  const Box& bounds = dynamics.action_bounds();
  const Eigen::VectorXd noise = options.action_noise_fraction * (bounds.upper - bounds.lower);
  Rng rng(options.seed);
  ForwardExplorationSummary summary;
  const long long max_attempts =
      static_cast<long long>(options.max_attempts_factor) * options.num_transitions;
  data->Reserve(data->size() + options.num_transitions);
  Eigen::VectorXd action(dynamics.action_size()), candidate(dynamics.action_size());
  Eigen::VectorXd next(s), from(s);
  auto full = [&] {
    return summary.recorded >= options.num_transitions || summary.attempted_steps >= max_attempts;
  };
  while (!full()) {
    Eigen::VectorXd state = start(&rng);
    VFA_THROW_UNLESS(state.size() == s, "ExploreAlongEpisodes(): the start sampler returned size "
                                            << state.size() << ", expected " << s);
    ++summary.episodes;
    for (int step = 0; step < options.max_episode_steps && !full(); ++step) {
      policy(state, &rng, &action);
      const int tries = step % options.explore_every == 0 ? options.actions_per_state : 0;
      for (int j = 0; j < tries && !full(); ++j) {
        if (Uniform01(&rng) < options.uniform_action_probability) {
          candidate = UniformPoints(bounds, 1, &rng).col(0);
        } else {
          for (int k = 0; k < candidate.size(); ++k) {
            candidate(k) = action(k) + Uniform(-noise(k), noise(k), &rng);
          }
          candidate = bounds.Clamp(candidate);
        }
        from = state;
        for (int k = 0; k < options.state_jitter.size(); ++k) {
          from(k) += Uniform(-options.state_jitter(k), options.state_jitter(k), &rng);
        }
        ++summary.attempted_steps;
        if (dynamics.TryStep(from, candidate, &next).ok) {
          data->Add(from, candidate, next);
          ++summary.recorded;
        } else {
          ++summary.failed_steps;
        }
      }
      if (full()) break;
      ++summary.attempted_steps;
      if (!dynamics.TryStep(state, action, &next).ok) {
        ++summary.failed_steps;
        break;  // The episode cannot go on.
      }
      if (options.record_policy_steps) {
        data->Add(state, action, next);
        ++summary.recorded;
      }
      state = next;
      if (done(state, step + 1)) break;
    }
  }
  Finish(options, &summary);
  return summary;
}

}  // namespace vfa
