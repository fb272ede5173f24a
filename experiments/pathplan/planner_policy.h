#pragma once

// The path planner of paper section 4.1: V = min over perceived obstacles of V1(d, alpha)
// (eq. 10) at the successor state of each candidate action, the best candidate chosen (eq. 3).

#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "vfa/action_maximizer.h"
#include "vfa/dynamics/room.h"
#include "vfa/dynamics/room_policies.h"
#include "vfa/rbf_network.h"

namespace vfa::experiments::pathplan {

/// An obstacle the planner knows, with its predicted motion over the next cycle (world frame).
struct PredictedObstacle {
  Eigen::Vector2d start;  ///< Where it is now [m].
  Eigen::Vector2d end;    ///< Where it is predicted after the cycle [m].
};

struct PlannerOptions {
  /// Candidate actions per decision (the paper's 40) and their generator
  /// (CandidateSetMaximizer: grid | grid+previous | random).
  int candidates = 40;
  std::string generator = "grid";
  /// What is predicted of the obstacles' next move: "static" (they stay where they are, the
  /// training assumption), "constant-velocity" (each repeats its last observed displacement;
  /// obstacles first seen this cycle are taken as static), "oracle" (their true next move,
  /// read from the simulator: an upper bound, not a perception-only policy).
  std::string prediction = "constant-velocity";
  /// How the goal enters the choice: "product" (default): q = V * goal_gamma^(distance from the
  /// successor to the goal [m]), i.e. the value of reaching the goal ~ gamma^(steps left), times
  /// the obstacle value; "additive": q = V + goal_weight * (distance now - distance after) [m];
  /// "none": obstacles only (the robot never heads for the goal).
  std::string goal_term = "product";
  double goal_gamma = 0.9;   ///< Per metre of remaining distance (product).
  double goal_weight = 0.1;  ///< Per metre of progress (additive).
  /// Candidates whose successor disc leaves the room get value 0 (the room's walls are known).
  bool avoid_walls = true;
  /// Only obstacles that would still be perceived from the successor pose enter the min (the
  /// training target is "no longer perceived"); false: every known obstacle enters.
  bool successor_perception = true;
  /// V1 sees each obstacle this many further cycles along its predicted motion (0: at the
  /// successor; V1 was learned with static obstacles and does not know that they move).
  double extra_prediction_cycles = 0.0;
  bool IsValid(std::string* error) const;
};

/// q(turn) for one decision: eq. 10 at the successor of `turn`, with the goal term.
/// A candidate whose move passes through the goal before any collision gets kReachGoal.
class ObstacleMinValue final : public ActionValue {
 public:
  static constexpr double kReachGoal = 2.0;
  ObstacleMinValue(const RbfNetwork& v1, const dynamics::Room::Options& room,
                   const PlannerOptions& options, const Eigen::Vector2d& position, double heading,
                   const Eigen::Vector2d& goal, std::vector<PredictedObstacle> obstacles);
  const Box& action_bounds() const override { return bounds_; }

  /// The obstacle value V (eq. 10, no goal term) at the successor of `turn`; 0 for a collision
  /// during the cycle or (avoid_walls) leaving the room.
  double ObstacleValue(double turn) const;

 private:
  void DoValues(const Eigen::MatrixXd& actions, Eigen::VectorXd* values) const override;
  bool DoHasGradient() const override { return false; }
  bool DoValueAndGradient(CRef action, double* value, Eigen::VectorXd* gradient) const override;
  // V and the goal term for one turn.
  double Score(double turn, double* obstacle_value) const;

  const RbfNetwork& v1_;
  dynamics::Room::Options room_;
  PlannerOptions options_;
  Eigen::Vector2d position_;
  double heading_;
  Eigen::Vector2d goal_;
  std::vector<PredictedObstacle> obstacles_;
  Box bounds_;
};

/// `value-function`: the learned planner as a RoomPolicy. It uses Room::Perceive (obstacle
/// positions are reconstructed from <d, alpha> and the robot's pose; the simulator's obstacle
/// index stands in for a tracker's identity) and, only with prediction = oracle, the obstacles'
/// true targets. Clone() per thread; the network is shared (const).
class ValueFunctionPolicy final : public dynamics::RoomPolicy {
 public:
  /// @throws std::invalid_argument on invalid options or a network that is not 2-D.
  ValueFunctionPolicy(std::shared_ptr<const RbfNetwork> v1, PlannerOptions options);
  std::string name() const override { return "value-function"; }
  void Reset() override;
  std::unique_ptr<dynamics::RoomPolicy> Clone() const override;

  /// The predicted motion of what the robot perceives now (updates the track memory; call once
  /// per cycle, as DoAct does).
  std::vector<PredictedObstacle> Predict(const dynamics::Room& room);

 private:
  double DoAct(const dynamics::Room& room, std::mt19937_64* rng) override;
  std::shared_ptr<const RbfNetwork> v1_;
  PlannerOptions options_;
  std::unique_ptr<ActionMaximizer> maximizer_;
  std::unordered_map<int, Eigen::Vector2d> last_seen_;  // index -> position one cycle ago
  int last_step_ = -1;
  std::vector<double> previous_turn_;
};

}  // namespace vfa::experiments::pathplan
