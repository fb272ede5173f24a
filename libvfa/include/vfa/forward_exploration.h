#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include <Eigen/Core>

#include "vfa/dynamics.h"
#include "vfa/random.h"
#include "vfa/transition_dataset.h"
#include "vfa/types.h"

namespace vfa {

/// Forward exploration (paper section 2: P+ and P- are "trained ... with data acquired by
/// forward exploration"): record transitions (z, a, z') of the true model. Three sources of z:
/// - ExploreBox: z uniform in a box;
/// - ExploreAtStates: z drawn from a given set of states (e.g. where backward exploration went,
///   so the projections learn most where they are used);
/// - ExploreAlongEpisodes: the states a given policy visits on the true model (the region its
///   trajectories pass through), optionally jittered.
/// At each source state, `actions_per_state` actions are tried: with probability
/// uniform_action_probability uniform in the action bounds, otherwise the policy's action plus
/// noise uniform in +-action_noise_fraction of each bound's width (clamped into the bounds), so
/// the data cover the whole action space and are densest around the actions flown. Steps that
/// fail (TryStep !ok) are dropped and counted.
struct ForwardExplorationOptions {
  int num_transitions = 10000;  ///< Transitions to record (the data set's size).
  std::uint64_t seed = 1;       ///< Drives states, actions and the policy's rng.
  int actions_per_state = 4;    ///< Recorded transitions per source state.
  double uniform_action_probability = 0.5;  ///< Episodes only; ExploreBox is always uniform.
  double action_noise_fraction = 0.1;       ///< Of each action bound's width [-].
  /// Episodes only: each recorded transition starts from the visited state plus noise uniform
  /// in +-state_jitter (componentwise, the state's units); empty = no jitter.
  Eigen::VectorXd state_jitter;
  /// Episodes only: the policy's own step is also recorded (it continues the episode either way).
  bool record_policy_steps = true;
  /// Episodes only: explore (try actions_per_state actions) at every explore_every-th visited
  /// state only, so a data set of a given size spans more episodes (more start states).
  int explore_every = 1;
  int max_episode_steps = 2000;  ///< An episode is cut after this many steps.
  /// Give up (Summary::message says so) after this many times num_transitions attempted steps.
  int max_attempts_factor = 10;

  bool IsValid(std::string* error) const;
};

/// What an exploration run did.
struct ForwardExplorationSummary {
  int attempted_steps = 0;  ///< TryStep calls for recorded candidates (policy steps included).
  int recorded = 0;         ///< Transitions in the data set.
  int failed_steps = 0;     ///< Dropped because TryStep reported failure.
  int episodes = 0;         ///< Episodes started (ExploreAlongEpisodes).
  bool complete = false;    ///< recorded == num_transitions.
  std::string message = "Explore*() was not called.";
};

/// A state feedback policy: writes the action for `state` (it must lie in the action bounds).
using ExplorationPolicy = std::function<void(CRef state, Rng* rng, Eigen::VectorXd* action)>;
/// Draws an episode's start state.
using StartSampler = std::function<Eigen::VectorXd(Rng* rng)>;
/// True when the episode has ended after `steps` steps at `state`.
using EpisodeDone = std::function<bool(CRef state, int steps)>;

/// States uniform in `region`, actions uniform in dynamics.action_bounds().
/// @throws std::invalid_argument on invalid options, a null output or a region of the wrong size.
ForwardExplorationSummary ExploreBox(const Dynamics& dynamics, const Box& region,
                                     const ForwardExplorationOptions& options,
                                     TransitionDataset* data);

/// States drawn uniformly, with replacement, from the columns of `states` (state_size x n, n >=
/// 1, finite), actions uniform in dynamics.action_bounds(). @throws std::invalid_argument on
/// invalid options, a null output or bad states.
ForwardExplorationSummary ExploreAtStates(const Dynamics& dynamics, const Eigen::MatrixXd& states,
                                          const ForwardExplorationOptions& options,
                                          TransitionDataset* data);

/// Episodes of `policy` from `start` until `done` (or max_episode_steps), as described above.
/// @throws std::invalid_argument on invalid options, null arguments or size mismatches.
ForwardExplorationSummary ExploreAlongEpisodes(const Dynamics& dynamics, const StartSampler& start,
                                               const ExplorationPolicy& policy,
                                               const EpisodeDone& done,
                                               const ForwardExplorationOptions& options,
                                               TransitionDataset* data);

}  // namespace vfa
