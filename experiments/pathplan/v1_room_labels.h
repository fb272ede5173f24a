#pragma once

// Room patterns for V1 (v1.room_episodes > 0, docs/pathplan.md): per-obstacle <d, alpha> patterns
// labelled by what happened to the robot among the OTHER obstacles too, in episodes of the
// planner under the current V1 in the static paper's room (the paper explored with static
// obstacles only). The single-obstacle labels say what an obstacle is worth alone; in a room
// with 250 of them, an obstacle ahead that is easy to avoid alone often is not.

#include <Eigen/Core>

#include "pathplan/v1_training.h"
#include "vfa/dynamics/room.h"
#include "vfa/rbf_network.h"

namespace vfa::experiments::pathplan {

struct V1RoomPatterns {
  int episodes = 0;
  int patterns = 0;            ///< Patterns added (before mirroring).
  double success_rate = 0.0;   ///< Episodes that reached the goal.
  double seconds = 0.0;
};

/// Runs options.room_episodes episodes of the planner (depth options.room_depth; with
/// probability options.greedy_epsilon a uniform random turn instead) in the static room `room`
/// under `v1`, generators from (options.seed, round). Each obstacle perceived at cycle t gets a
/// pattern <d, alpha> with label gamma^k if it is first no longer perceived at cycle t + k with no
/// collision before (reaching the goal counts as leaving it behind), 0 if the robot hit THAT
/// obstacle before; otherwise (the robot hit another one, left the room or ran out of cycles
/// while it was still perceived) no pattern: its value is unknown. At most
/// options.room_patterns patterns, drawn uniformly from all, are appended to data (and their
/// mirrors with options.mirror).
/// @throws std::invalid_argument on invalid options or room, a null data or an empty V1.
V1RoomPatterns AddV1RoomPatterns(const dynamics::Room::Options& room, const V1DataOptions& options,
                                 const RbfNetwork& v1, int round, V1Data* data);

}  // namespace vfa::experiments::pathplan
