#pragma once

// The room's config for --config / --set / --dump-config (Room::Options), angles in degrees.

#include <string>
#include <vector>

#include "vfa/dynamics/room.h"

namespace vfa::experiments {

/// The obstacle modes an `obstacles` key selects: "static", "dynamic" or "both" (static first).
/// Returns false, with a message naming the key's value, for anything else.
bool ObstacleModes(const std::string& obstacles, std::vector<std::string>* modes,
                   std::string* error);

/// The keys every room runner shares: `obstacles` (ObstacleModes), trials >= 1, threads >= 1
/// and traces >= 0. Returns false, with a message naming the first bad key, otherwise.
bool RoomTrialKeysAreValid(const std::string& obstacles, int trials, int threads, int traces,
                           std::string* error);

struct RoomConfig {
  double room_size = 0;
  double robot_diameter = 0;
  double obstacle_diameter = 0;
  double step_length = 0;
  double max_turn_deg = 0;
  int num_obstacles = 0;
  double near_range = 0;
  double view_range = 0;
  double view_half_angle_deg = 0;
  double goal_radius = 0;
  double min_start_goal_distance = 0;
  double start_clearance = 0;
  int max_steps = 0;
  std::string collisions;  ///< continuous | endpoint (Room::Options::continuous_collisions).
  std::string obstacle_motion;  ///< retarget | stop (Room::Options::obstacle_motion).

  RoomConfig();  ///< The library's defaults (the paper's room).

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("room_size", &room_size, "side of the square room [m] (paper 40)");
    a->Visit("robot_diameter", &robot_diameter, "[m] (paper 1)");
    a->Visit("obstacle_diameter", &obstacle_diameter, "[m] (paper 1)");
    a->Visit("step_length", &step_length, "robot and obstacle motion per cycle [m] (paper 1)");
    a->Visit("max_turn_deg", &max_turn_deg, "heading change per cycle [deg] (paper 45, eq. 8)");
    a->Visit("num_obstacles", &num_obstacles, "obstacles (paper 250)");
    a->Visit("near_range", &near_range, "perceived all around up to this gap [m] (paper 1)");
    a->Visit("view_range", &view_range, "perceived in the view up to this gap [m] (text 4, fig. 3)");
    a->Visit("view_half_angle_deg", &view_half_angle_deg, "view [-this, this] deg (paper 90)");
    a->Visit("goal_radius", &goal_radius, "reached when the centre passes this close [m]");
    a->Visit("min_start_goal_distance", &min_start_goal_distance, "start-goal distance [m]");
    a->Visit("start_clearance", &start_clearance, "gap of start and goal to obstacles [m]");
    a->Visit("max_steps", &max_steps, "cycles before the episode fails");
    a->Visit("collisions", &collisions,
             "collision check: continuous (over the cycle, default) or endpoint (end positions "
             "only, a diagnostic variant)");
    a->Visit("obstacle_motion", &obstacle_motion,
             "moving obstacles at their target: retarget (a new random target, default) or stop "
             "(stand on it; a diagnostic variant)");
  }
  bool IsValid(std::string* error) const;
  /// moving: the dynamic variant. @throws std::invalid_argument unless IsValid().
  dynamics::Room::Options ToOptions(bool moving) const;
};

}  // namespace vfa::experiments
