#include "common/room_config.h"

#include <stdexcept>

namespace vfa::experiments {

bool ObstacleModes(const std::string& obstacles, std::vector<std::string>* modes,
                   std::string* error) {
  if (obstacles != "static" && obstacles != "dynamic" && obstacles != "both") {
    if (error != nullptr) {
      *error = "obstacles is '" + obstacles + "', expected static, dynamic or both";
    }
    return false;
  }
  modes->clear();
  if (obstacles != "dynamic") modes->push_back("static");
  if (obstacles != "static") modes->push_back("dynamic");
  return true;
}

bool RoomTrialKeysAreValid(const std::string& obstacles, int trials, int threads, int traces,
                           std::string* error) {
  auto fail = [error](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  std::vector<std::string> modes;
  std::string mode_error;
  if (!ObstacleModes(obstacles, &modes, &mode_error)) return fail(mode_error);
  if (trials < 1) return fail("trials is " + std::to_string(trials) + ", expected >= 1");
  if (threads < 1) return fail("threads is " + std::to_string(threads) + ", expected >= 1");
  if (traces < 0) return fail("traces is " + std::to_string(traces) + ", expected >= 0");
  return true;
}

using dynamics::DegreesToRadians;
using dynamics::RadiansToDegrees;

RoomConfig::RoomConfig() {
  const dynamics::Room::Options o;
  room_size = o.room_size;
  robot_diameter = o.robot_diameter;
  obstacle_diameter = o.obstacle_diameter;
  step_length = o.step_length;
  max_turn_deg = RadiansToDegrees(o.max_turn);
  num_obstacles = o.num_obstacles;
  near_range = o.near_range;
  view_range = o.view_range;
  view_half_angle_deg = RadiansToDegrees(o.view_half_angle);
  goal_radius = o.goal_radius;
  min_start_goal_distance = o.min_start_goal_distance;
  start_clearance = o.start_clearance;
  max_steps = o.max_steps;
  collisions = o.continuous_collisions ? "continuous" : "endpoint";
  obstacle_motion = ToString(o.obstacle_motion);
}

namespace {
dynamics::Room::Options Convert(const RoomConfig& c, bool moving) {
  dynamics::Room::Options o;
  o.room_size = c.room_size;
  o.robot_diameter = c.robot_diameter;
  o.obstacle_diameter = c.obstacle_diameter;
  o.step_length = c.step_length;
  o.max_turn = DegreesToRadians(c.max_turn_deg);
  o.num_obstacles = c.num_obstacles;
  o.moving_obstacles = moving;
  o.near_range = c.near_range;
  o.view_range = c.view_range;
  o.view_half_angle = DegreesToRadians(c.view_half_angle_deg);
  o.goal_radius = c.goal_radius;
  o.min_start_goal_distance = c.min_start_goal_distance;
  o.start_clearance = c.start_clearance;
  o.max_steps = c.max_steps;
  o.continuous_collisions = c.collisions != "endpoint";
  dynamics::FromString(c.obstacle_motion, &o.obstacle_motion);  // validated by IsValid
  return o;
}
}  // namespace

bool RoomConfig::IsValid(std::string* error) const {
  std::string detail;
  if (collisions != "continuous" && collisions != "endpoint") {
    if (error != nullptr) {
      *error = "room: collisions is '" + collisions + "', expected continuous or endpoint";
    }
    return false;
  }
  dynamics::ObstacleMotion motion;
  if (!dynamics::FromString(obstacle_motion, &motion)) {
    if (error != nullptr) {
      *error = "room: obstacle_motion is '" + obstacle_motion + "', expected retarget or stop";
    }
    return false;
  }
  if (Convert(*this, true).IsValid(&detail)) return true;
  if (error != nullptr) *error = "room: " + detail;
  return false;
}

dynamics::Room::Options RoomConfig::ToOptions(bool moving) const {
  std::string error;
  if (!IsValid(&error)) throw std::invalid_argument(error);
  return Convert(*this, moving);
}

}  // namespace vfa::experiments
