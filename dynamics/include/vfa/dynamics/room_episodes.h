#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "vfa/dynamics/room.h"
#include "vfa/dynamics/room_policies.h"

namespace vfa::dynamics {

/// One room episode.
struct RoomEpisode {
  RoomOutcome outcome = RoomOutcome::kRunning;
  int steps = 0;
  double start_goal_distance = 0.0;  ///< [m]
  /// Only when traced: robot positions 2 x (steps + 1), one per column [m], and the goal.
  Eigen::MatrixXd path;
  Eigen::Vector2d goal = Eigen::Vector2d::Zero();
};

/// Runs one episode in `room` (already Reset) with `policy` (Reset here) until it ends.
/// `world_rng` drives the room (obstacle targets), `policy_rng` the policy: two streams, so the
/// obstacles move the same whatever the policy does with its random numbers.
/// @throws std::invalid_argument on null pointers.
RoomEpisode RunRoomEpisode(Room* room, RoomPolicy* policy, std::mt19937_64* world_rng,
                           std::mt19937_64* policy_rng, bool record_path);

/// Seeded trials of one policy in the room.
struct RoomRunOptions {
  Room::Options room;       ///< The room (paper defaults; moving_obstacles picks the variant).
  int trials = 1000;        ///< Episodes.
  /// Trial k seeds its world with std::seed_seq{seed, seed >> 32, k, 0} and its policy with
  /// {..., k, 1}: the same seed gives the same rooms, starts, goals and obstacle motion for
  /// every policy (baselines on the same seeds), and results do not depend on num_threads.
  std::uint64_t seed = 1;
  int num_threads = 1;      ///< Trials run in parallel on this many threads (>= 1).
  int num_traces = 0;       ///< Trials 0..num_traces-1 keep their paths.
  bool IsValid(std::string* error) const;
};

/// The result of RunRoomEpisodes.
struct RoomSummary {
  std::string policy;
  int trials = 0;
  int successes = 0;             ///< Reached the goal without a collision.
  double success_rate = -1.0;
  double wilson_lower = -1.0;    ///< 95% Wilson score interval of the success rate.
  double wilson_upper = -1.0;
  /// Trials per ending, keyed by ToString(RoomOutcome): reached-goal, collision, left-room,
  /// step-limit (all present).
  std::map<std::string, int> outcomes;
  double mean_steps = -1.0;
  double mean_success_steps = -1.0;  ///< -1 if none reached the goal.
  std::vector<RoomOutcome> trial_outcomes;  ///< Per trial, in trial order.
  std::vector<int> trial_steps;
  std::vector<RoomEpisode> traces;   ///< The first num_traces trials.
  std::string BriefReport() const;
};

/// Runs options.trials seeded episodes of `policy` (cloned per thread).
/// @throws std::invalid_argument unless options.IsValid().
RoomSummary RunRoomEpisodes(const RoomRunOptions& options, const RoomPolicy& policy);

}  // namespace vfa::dynamics
