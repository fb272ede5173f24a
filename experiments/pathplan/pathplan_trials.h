#pragma once

// Seeded room trials for the path-planning experiment: the room runner's seeding (so every
// policy meets the same rooms as `vfa simulate room`), plus the count of collisions that no
// candidate action could have avoided.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "vfa/dynamics/room.h"
#include "vfa/dynamics/room_episodes.h"
#include "vfa/dynamics/room_policies.h"

namespace vfa::experiments::pathplan {

/// One trial's path (and, for frame traces, every obstacle at every cycle: the animation).
struct TrialTrace {
  int trial = 0;
  Eigen::Vector2d goal = Eigen::Vector2d::Zero();
  std::vector<Eigen::Vector2d> robot;                   ///< steps + 1 positions [m].
  std::vector<std::vector<Eigen::Vector2d>> obstacles;  ///< Per cycle (frame traces only).
  dynamics::RoomOutcome outcome = dynamics::RoomOutcome::kRunning;
};

struct PathplanRunOptions {
  dynamics::RoomRunOptions run;  ///< Room, trials, seed, threads, num_traces (paths).
  /// Turns tried (an even grid over [-max_turn, max_turn], endpoints included) when a trial ends
  /// in a collision: if none of them, stepped from the state before the colliding cycle with the
  /// obstacles' true next move, avoids a collision, the collision counts as unavoidable.
  int avoidance_candidates = 40;
  /// A failed trial's start counts as doomed when no sequence of `start_check_candidates` turns
  /// per cycle (the grid above) survives `start_check_cycles` cycles from the start state with
  /// the obstacles' true motion: lost before the first decision, whatever the policy (e.g. a
  /// start facing a wall 0.5 m away; the start keeps clearance from obstacles only). 0 = off.
  int start_check_cycles = 4;
  int start_check_candidates = 9;
  int frame_traces = 0;  ///< Of the traced trials, the first this many also keep the obstacles.
  /// Runs trials first_trial .. first_trial + run.trials - 1 (same generators as in a full run:
  /// replaying one trial, e.g. for the animation). Traces count from first_trial.
  int first_trial = 0;
  bool IsValid(std::string* error) const;
};

struct PathplanSummary {
  std::string policy;
  int trials = 0;
  int successes = 0;
  double success_rate = -1.0;
  double ci95_low = -1.0;
  double ci95_high = -1.0;
  std::map<std::string, int> outcomes;  ///< reached-goal, collision, left-room, step-limit.
  int collisions = 0;
  int unavoidable_collisions = 0;       ///< Collisions no tried turn could have avoided.
  int doomed_starts = 0;                ///< Failed trials whose start was doomed (StartDoomed).
  double mean_steps = -1.0;
  std::vector<dynamics::RoomOutcome> trial_outcomes;
  std::vector<int> trial_steps;
  std::vector<char> trial_unavoidable;  ///< 1 if the trial's collision was unavoidable.
  std::vector<char> trial_doomed_start; ///< 1 if the trial failed from a doomed start.
  std::vector<TrialTrace> traces;
  double unavoidable_share() const {
    return collisions > 0 ? static_cast<double>(unavoidable_collisions) / collisions : 0.0;
  }
  std::string BriefReport() const;
};

/// Trial k's generators: world std::seed_seq{seed, seed >> 32, k, 0}, policy {..., k, 1}, as
/// dynamics::RunRoomEpisodes (a test checks the two runners agree trial by trial).
std::mt19937_64 TrialGenerator(std::uint64_t seed, int trial, std::uint32_t stream);

/// True if none of `count` turns (an even grid over [-max_turn, max_turn]) stepped from `before`
/// with the world generator `world_rng` (the obstacles' true next move) avoids a collision.
/// @throws std::logic_error if `before`'s episode is over.
bool CollisionUnavoidable(const dynamics::Room& before, const std::mt19937_64& world_rng,
                          int count);

/// True if no sequence of `count` turns per cycle (an even grid over [-max_turn, max_turn])
/// stepped from `start` with the world generator `world_rng` survives `cycles` cycles: every
/// one collides or leaves the room first (reaching the goal survives). Depth-first, so a start
/// with a way out costs a few steps.
/// @throws std::logic_error if `start`'s episode is over.
bool StartDoomed(const dynamics::Room& start, const std::mt19937_64& world_rng, int count,
                 int cycles);

/// Runs the trials of `policy` (cloned per thread; results do not depend on the thread count).
/// @throws std::invalid_argument on invalid options.
PathplanSummary RunPathplanTrials(const PathplanRunOptions& options,
                                  const dynamics::RoomPolicy& policy);

}  // namespace vfa::experiments::pathplan
