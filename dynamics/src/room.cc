#include "vfa/dynamics/room.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "vfa/assert.h"

namespace vfa::dynamics {
namespace {
const char* const kRoomOutcomeNames[] = {"running", "reached-goal", "collision", "left-room",
                                         "step-limit"};

double WrapAngle(double angle) {
  angle = std::remainder(angle, 2.0 * kPi);  // [-pi, pi]
  return angle <= -kPi ? angle + 2.0 * kPi : angle;
}

// Closest approach of the point p0 -> p1 (tau in [0, 1]) to a fixed point.
ClosestApproach PointToSegment(const Eigen::Vector2d& p0, const Eigen::Vector2d& p1,
                               const Eigen::Vector2d& point) {
  return ComputeClosestApproach(p0, p1, point, point);
}
}  // namespace

ClosestApproach ComputeClosestApproach(const Eigen::Vector2d& a0, const Eigen::Vector2d& a1,
                                       const Eigen::Vector2d& b0, const Eigen::Vector2d& b1) {
  // Relative position r(tau) = r0 + tau * v; minimise |r|^2 over tau in [0, 1].
  const Eigen::Vector2d r0 = a0 - b0;
  const Eigen::Vector2d v = (a1 - a0) - (b1 - b0);
  const double vv = v.squaredNorm();
  const double tau = vv > 0.0 ? std::clamp(-r0.dot(v) / vv, 0.0, 1.0) : 0.0;
  return {(r0 + tau * v).norm(), tau};
}

std::string ToString(ObstacleMotion value) {
  return value == ObstacleMotion::kStop ? "stop" : "retarget";
}

bool FromString(std::string_view name, ObstacleMotion* value) {
  if (name == "retarget") {
    *value = ObstacleMotion::kRetarget;
  } else if (name == "stop") {
    *value = ObstacleMotion::kStop;
  } else {
    return false;
  }
  return true;
}

std::string ToString(RoomOutcome value) { return kRoomOutcomeNames[static_cast<int>(value)]; }

bool FromString(std::string_view name, RoomOutcome* value) {
  for (int i = 0; i < 5; ++i) {
    if (name == kRoomOutcomeNames[i]) {
      *value = static_cast<RoomOutcome>(i);
      return true;
    }
  }
  return false;
}

bool Room::Options::IsValid(std::string* error) const {
  std::ostringstream out;
  if (!(room_size > 0 && robot_diameter > 0 && obstacle_diameter > 0 && step_length > 0)) {
    out << "room_size, diameters and step_length must be > 0";
  } else if (!(room_size > 2 * std::max(robot_diameter, obstacle_diameter))) {
    out << "room_size must exceed twice the diameters";
  } else if (!(max_turn >= 0 && max_turn <= kPi)) {
    out << "max_turn must be in [0, pi]";
  } else if (num_obstacles < 0) {
    out << "num_obstacles is " << num_obstacles << ", expected >= 0";
  } else if (!(near_range >= 0 && view_range >= 0 && view_half_angle >= 0 &&
               view_half_angle <= kPi)) {
    out << "perception ranges must be >= 0 and view_half_angle in [0, pi]";
  } else if (!(goal_radius > 0 && min_start_goal_distance >= 0 && start_clearance >= 0)) {
    out << "goal_radius must be > 0, min_start_goal_distance and start_clearance >= 0";
  } else if (max_steps < 1) {
    out << "max_steps is " << max_steps << ", expected >= 1";
  } else if (obstacle_motion != ObstacleMotion::kRetarget &&
             obstacle_motion != ObstacleMotion::kStop) {
    out << "obstacle_motion is " << static_cast<int>(obstacle_motion)
        << ", expected retarget or stop";
  } else {
    return true;
  }
  if (error != nullptr) *error = out.str();
  return false;
}

Room::Room() : Room(Options()) {}

Room::Room(Options options) : options_(std::move(options)) {
  std::string error;
  VFA_THROW_UNLESS(options_.IsValid(&error), "Room::Room(): invalid options: " << error);
}

Eigen::Vector2d Room::RandomInside(std::mt19937_64* rng) const {
  const double margin = 0.5 * std::max(options_.robot_diameter, options_.obstacle_diameter);
  std::uniform_real_distribution<double> coordinate(margin, options_.room_size - margin);
  const double x = coordinate(*rng);
  const double y = coordinate(*rng);
  return Eigen::Vector2d(x, y);
}

double Room::Clearance(const Eigen::Vector2d& point) const {
  double clearance = std::numeric_limits<double>::infinity();
  const double radii = 0.5 * (options_.robot_diameter + options_.obstacle_diameter);
  for (const Eigen::Vector2d& obstacle : obstacles_) {
    clearance = std::min(clearance, (obstacle - point).norm() - radii);
  }
  return clearance;
}

void Room::Reset(std::mt19937_64* rng) {
  VFA_THROW_UNLESS(rng != nullptr, "Room::Reset(): rng is null");
  obstacles_.clear();
  targets_.clear();
  for (int i = 0; i < options_.num_obstacles; ++i) {
    obstacles_.push_back(RandomInside(rng));
    targets_.push_back(RandomInside(rng));
  }
  const int max_attempts = 100000;
  int attempt = 0;
  do {
    robot_position_ = RandomInside(rng);
  } while (Clearance(robot_position_) < options_.start_clearance && ++attempt < max_attempts);
  do {
    goal_ = RandomInside(rng);
  } while ((Clearance(goal_) < options_.start_clearance ||
            (goal_ - robot_position_).norm() < options_.min_start_goal_distance) &&
           ++attempt < max_attempts);
  if (attempt >= max_attempts) {
    throw std::runtime_error("Room::Reset(): no free start and goal found; too many obstacles");
  }
  std::uniform_real_distribution<double> heading(-kPi, kPi);
  robot_heading_ = heading(*rng);
  outcome_ = RoomOutcome::kRunning;
  steps_ = 0;
  has_episode_ = true;
}

void Room::SetState(const Eigen::Vector2d& robot_position, double robot_heading,
                    const Eigen::Vector2d& goal, std::vector<Eigen::Vector2d> obstacles,
                    std::vector<Eigen::Vector2d> targets) {
  VFA_THROW_UNLESS(obstacles.size() == targets.size(),
                   "Room::SetState(): " << obstacles.size() << " obstacles but " << targets.size()
                                        << " targets");
  robot_position_ = robot_position;
  robot_heading_ = WrapAngle(robot_heading);
  goal_ = goal;
  obstacles_ = std::move(obstacles);
  targets_ = std::move(targets);
  outcome_ = RoomOutcome::kRunning;
  steps_ = 0;
  has_episode_ = true;
}

ClosestApproach ComputeCollisionApproach(const Eigen::Vector2d& a0, const Eigen::Vector2d& a1,
                                         const Eigen::Vector2d& b0, const Eigen::Vector2d& b1,
                                         bool continuous) {
  if (continuous) return ComputeClosestApproach(a0, a1, b0, b1);
  return {(a1 - b1).norm(), 1.0};
}

RoomOutcome Room::Step(double turn, std::mt19937_64* rng) {
  VFA_THROW_UNLESS(rng != nullptr, "Room::Step(): rng is null");
  VFA_THROW_UNLESS(std::isfinite(turn) && std::abs(turn) <= options_.max_turn,
                   "Room::Step(): turn is " << turn << " rad, expected |turn| <= "
                                            << options_.max_turn);
  VFA_THROW_LOGIC_UNLESS(has_episode_ && outcome_ == RoomOutcome::kRunning,
                         "Room::Step(): the episode is over or Reset() was not called");
  robot_heading_ = WrapAngle(robot_heading_ + turn);
  const Eigen::Vector2d robot_start = robot_position_;
  const Eigen::Vector2d robot_end =
      robot_start + options_.step_length * Eigen::Vector2d(std::cos(robot_heading_),
                                                           std::sin(robot_heading_));
  const double radii = 0.5 * (options_.robot_diameter + options_.obstacle_diameter);
  double collision_tau = 2.0;  // > 1: none
  for (size_t i = 0; i < obstacles_.size(); ++i) {
    const Eigen::Vector2d start = obstacles_[i];
    Eigen::Vector2d end = start;
    if (options_.moving_obstacles) {
      const Eigen::Vector2d to_target = targets_[i] - start;
      const double distance = to_target.norm();
      if (distance <= options_.step_length) {
        end = targets_[i];
        // A new target when reached; under kStop the target stays, so the obstacle stands on it.
        if (options_.obstacle_motion == ObstacleMotion::kRetarget) targets_[i] = RandomInside(rng);
      } else {
        end = start + to_target * (options_.step_length / distance);
      }
      obstacles_[i] = end;
    }
    const ClosestApproach approach = ComputeCollisionApproach(robot_start, robot_end, start, end,
                                                              options_.continuous_collisions);
    if (approach.distance < radii) collision_tau = std::min(collision_tau, approach.tau);
  }
  robot_position_ = robot_end;
  ++steps_;
  const ClosestApproach goal_approach = PointToSegment(robot_start, robot_end, goal_);
  const bool reached = goal_approach.distance <= options_.goal_radius;
  const double half = 0.5 * options_.robot_diameter;
  const bool outside = robot_end.minCoeff() < half || robot_end.maxCoeff() > options_.room_size - half;
  if (collision_tau <= 1.0 && !(reached && goal_approach.tau < collision_tau)) {
    outcome_ = RoomOutcome::kCollision;
  } else if (reached) {
    outcome_ = RoomOutcome::kReachedGoal;
  } else if (outside) {
    outcome_ = RoomOutcome::kLeftRoom;
  } else if (steps_ >= options_.max_steps) {
    outcome_ = RoomOutcome::kStepLimit;
  }
  return outcome_;
}

std::vector<PerceivedObstacle> Room::Perceive() const {
  return PerceiveFrom(robot_position_, robot_heading_);
}

std::vector<PerceivedObstacle> Room::PerceiveFrom(const Eigen::Vector2d& position,
                                                  double heading) const {
  std::vector<PerceivedObstacle> perceived;
  const double radii = 0.5 * (options_.robot_diameter + options_.obstacle_diameter);
  const double far = std::max(options_.near_range, options_.view_range) + radii;
  for (size_t i = 0; i < obstacles_.size(); ++i) {
    const Eigen::Vector2d offset = obstacles_[i] - position;
    const double centre_distance = offset.norm();
    if (centre_distance > far) continue;
    const double gap = centre_distance - radii;
    const double angle = WrapAngle(std::atan2(offset.y(), offset.x()) - heading);
    if (gap <= options_.near_range ||
        (gap <= options_.view_range && std::abs(angle) <= options_.view_half_angle)) {
      perceived.push_back({static_cast<int>(i), gap, angle});
    }
  }
  return perceived;
}

Eigen::MatrixXd Room::PerceivedStates() const {
  const std::vector<PerceivedObstacle> perceived = Perceive();
  Eigen::MatrixXd states(2, static_cast<Eigen::Index>(perceived.size()));
  for (size_t i = 0; i < perceived.size(); ++i) {
    states(0, static_cast<Eigen::Index>(i)) = perceived[i].distance;
    states(1, static_cast<Eigen::Index>(i)) = perceived[i].angle;
  }
  return states;
}

}  // namespace vfa::dynamics
