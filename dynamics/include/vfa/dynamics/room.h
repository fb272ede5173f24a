#pragma once

#include <random>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "vfa/dynamics/angles.h"

namespace vfa::dynamics {

/// Closest approach of two points moving linearly over tau in [0, 1] from a0 to a1 and from b0 to
/// b1 (the room's continuous collision check): the minimum distance and the tau where it occurs.
struct ClosestApproach {
  double distance = 0.0;  ///< [m]
  double tau = 0.0;       ///< Fraction of the step in [0, 1].
};
/// The closest approach of two points moving along a0 -> a1 and b0 -> b1 over one cycle; with
/// `continuous` false only their end positions count (distance |a1 - b1| at tau = 1).
ClosestApproach ComputeCollisionApproach(const Eigen::Vector2d& a0, const Eigen::Vector2d& a1,
                                         const Eigen::Vector2d& b0, const Eigen::Vector2d& b1,
                                         bool continuous);
ClosestApproach ComputeClosestApproach(const Eigen::Vector2d& a0, const Eigen::Vector2d& a1,
                                       const Eigen::Vector2d& b0, const Eigen::Vector2d& b1);

/// One perceived obstacle: the per-obstacle state <d, alpha> of paper eq. 9.
struct PerceivedObstacle {
  int index = -1;        ///< Obstacle index in Room::obstacles().
  double distance = 0;   ///< d [m]: centre-to-centre distance minus both radii (surface gap).
  double angle = 0;      ///< alpha [rad] in (-pi, pi]: bearing relative to the robot heading.
};

/// What a moving obstacle does when it reaches its target (the paper: "They move to randomly
/// defined targets", no more).
enum class ObstacleMotion {
  kRetarget,  ///< It gets a new random target and moves on (default).
  kStop,      ///< It stays on its target for the rest of the episode (one random target each).
};
std::string ToString(ObstacleMotion value);  ///< "retarget" | "stop"
bool FromString(std::string_view name, ObstacleMotion* value);

/// How a room episode stands.
enum class RoomOutcome { kRunning, kReachedGoal, kCollision, kLeftRoom, kStepLimit };
std::string ToString(RoomOutcome value);  ///< "running" | "reached-goal" | "collision" | ...
bool FromString(std::string_view name, RoomOutcome* value);

/// The path planning room of paper section 4.1: a robot that must move step_length per cycle and
/// turns by at most max_turn (eq. 8) among circular obstacles that stand still or move
/// step_length per cycle towards random targets. Positions in metres, x and y in
/// [0, room_size], angles in radians (heading 0 = +x, counter-clockwise). Not thread-safe
/// (mutable episode state); copy it per thread.
class Room {
 public:
  struct Options {
    double room_size = 40.0;          ///< Side of the square room [m] (paper: 40 x 40 m).
    double robot_diameter = 1.0;      ///< [m] (paper).
    double obstacle_diameter = 1.0;   ///< [m] (paper).
    double step_length = 1.0;         ///< Robot and obstacle motion per cycle [m] (paper).
    double max_turn = DegreesToRadians(45.0);  ///< |heading change| per cycle [rad] (eq. 8).
    int num_obstacles = 250;          ///< (paper)
    bool moving_obstacles = true;     ///< false: the paper's static variant.
    double near_range = 1.0;          ///< Perceived all around up to this gap [m] (paper).
    double view_range = 4.0;          ///< Perceived in the view up to this gap [m] (paper text;
                                      ///< its figure 4 says 3 m).
    double view_half_angle = DegreesToRadians(90.0);  ///< View [-90, 90] deg (paper).
    /// The goal is reached when the robot centre comes within this distance of the goal point
    /// [m] (the paper does not say; one robot diameter).
    double goal_radius = 1.0;
    /// Start and goal are at least this far apart [m].
    double min_start_goal_distance = 10.0;
    /// Start and goal have at least this clearance (gap) to every obstacle [m].
    double start_clearance = 1.0;
    int max_steps = 200;              ///< The episode fails after this many cycles.
    /// How collisions are detected (the paper does not say). true (default): continuously over
    /// the cycle, robot and obstacles moving along straight segments, so passing through each
    /// other mid-cycle counts. false: only at the cycle's end positions, as a simulator that
    /// checks positions once per cycle would (a diagnostic variant: docs/pathplan.md).
    bool continuous_collisions = true;
    /// Moving obstacles at their target: retarget (default) or stop (a diagnostic variant of the
    /// paper's ambiguous text: docs/pathplan.md).
    ObstacleMotion obstacle_motion = ObstacleMotion::kRetarget;

    bool IsValid(std::string* error) const;
  };

  Room();
  /// @throws std::invalid_argument unless options.IsValid().
  explicit Room(Options options);

  const Options& options() const { return options_; }

  /// Starts an episode: obstacles (uniform, inside the room) with their targets, then a free
  /// start, heading and goal. Same generator state, same episode.
  /// @throws std::invalid_argument if rng is null, std::runtime_error if no free start is found.
  void Reset(std::mt19937_64* rng);

  /// One cycle: the robot turns by `turn` [rad] and moves step_length; obstacles move. Checks
  /// collisions continuously over the cycle, then the goal, then the room walls, then the step
  /// limit. `rng` draws new obstacle targets (obstacle_motion = retarget).
  /// @throws std::invalid_argument if |turn| > max_turn, turn is not finite or rng is null;
  /// std::logic_error if the episode is over or Reset was not called.
  RoomOutcome Step(double turn, std::mt19937_64* rng);

  /// The obstacles the robot perceives from its current pose.
  std::vector<PerceivedObstacle> Perceive() const;
  /// The obstacles perceived from a hypothetical pose (e.g. a candidate successor).
  std::vector<PerceivedObstacle> PerceiveFrom(const Eigen::Vector2d& position,
                                              double heading) const;
  /// Perceive() as a 2 x n matrix, one <d, alpha> per column (the value function's input).
  Eigen::MatrixXd PerceivedStates() const;

  const Eigen::Vector2d& robot_position() const { return robot_position_; }
  double robot_heading() const { return robot_heading_; }
  const Eigen::Vector2d& goal() const { return goal_; }
  const std::vector<Eigen::Vector2d>& obstacles() const { return obstacles_; }
  const std::vector<Eigen::Vector2d>& obstacle_targets() const { return targets_; }
  RoomOutcome outcome() const { return outcome_; }
  int steps() const { return steps_; }

  /// Replaces the episode state (tests, replays). @throws std::invalid_argument on size
  /// mismatches.
  void SetState(const Eigen::Vector2d& robot_position, double robot_heading,
                const Eigen::Vector2d& goal, std::vector<Eigen::Vector2d> obstacles,
                std::vector<Eigen::Vector2d> targets);

 private:
  Eigen::Vector2d RandomInside(std::mt19937_64* rng) const;
  double Clearance(const Eigen::Vector2d& point) const;

  Options options_;
  Eigen::Vector2d robot_position_ = Eigen::Vector2d::Zero();
  double robot_heading_ = 0.0;
  Eigen::Vector2d goal_ = Eigen::Vector2d::Zero();
  std::vector<Eigen::Vector2d> obstacles_;
  std::vector<Eigen::Vector2d> targets_;
  RoomOutcome outcome_ = RoomOutcome::kRunning;
  int steps_ = 0;
  bool has_episode_ = false;
};

}  // namespace vfa::dynamics
