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

/// An obstacle the planner knows, with its predicted motion over the next cycle (world frame);
/// deeper lookahead levels repeat the same displacement.
struct PredictedObstacle {
  Eigen::Vector2d start;  ///< Where it is now [m].
  Eigen::Vector2d end;    ///< Where it is predicted after the cycle [m].
  /// Extra radius [m] for an obstacle whose motion is unknown (unknown_velocity = inflate).
  double margin = 0.0;
};

/// V1 tabulated on a (d, alpha) grid with bilinear interpolation: the planner evaluates V1
/// thousands of times per decision with lookahead. Outside the d range it clamps to the edge.
class V1Table {
 public:
  /// The planner's resolution: 0.02 m x 1 deg over gaps [-1, 10] m (a test bounds the error).
  static constexpr double kDistanceStep = 0.02;
  static constexpr double kAngleStepDegrees = 1.0;
  /// @throws std::invalid_argument unless the network is 2-D and the steps are > 0.
  V1Table(const RbfNetwork& v1, double d_min, double d_max, double d_step, double angle_step);
  double operator()(double distance, double angle) const;  ///< angle wrapped into (-pi, pi]
  double d_min() const { return d_min_; }
  double d_max() const { return d_max_; }

 private:
  double d_min_, d_max_, d_step_, angle_step_;
  int nd_, na_;
  std::vector<double> values_;  // na_ rows (alpha from -pi) x nd_ columns (d from d_min)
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
  /// constant-velocity, for an obstacle seen for the first time (no displacement observed yet)
  /// in a room with moving obstacles: "static" (assume it stands) or "towards-robot" (assume
  /// a full step straight at the robot, the worst case for a head-on approach) or "inflate"
  /// (assume it stands, but grown by `inflate_margin`: anywhere it could be after a cycle).
  std::string unknown_velocity = "inflate";
  double inflate_margin = 0.5;  ///< [m] (tuned on seed 1000, docs/pathplan.md).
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
  /// Cycles of lookahead: 1 = the paper (V at the successor of each candidate); d > 1 also
  /// tries `lookahead_candidates` turns at each further cycle and scores a candidate by its best
  /// continuation (a collision anywhere on a branch ends it with value 0). The obstacles repeat
  /// their predicted displacement every cycle.
  int depth = 3;                 ///< Tuned on seed 1000 (docs/pathplan.md); the paper's rule is 1.
  int lookahead_candidates = 7;
  /// A viability check beyond the scored lookahead, not in the paper: a candidate whose
  /// successor has no collision-free continuation of this many further cycles (depth-first over
  /// the lookahead turns, the obstacles on their predicted motion) is doomed, scored by how long
  /// its longest continuation lasts. 0 = off. Cheap where the way is open (the first branch
  /// survives); `survival_budget` caps the nodes one check may visit, and a check that runs out
  /// of budget counts as surviving (unknown is not doomed). The default, 8, was chosen on the
  /// tuning seed 1000 (docs/pathplan.md, "Memory and the survival check"); at most 8, so that
  /// doomed scores stay below surviving ones.
  int survival_depth = 8;
  int survival_budget = 2000;
  /// Obstacles seen in the last `memory` cycles but not perceived now stay known, moved along
  /// their last observed displacement (0 for a standing one): a local map for the lookahead's
  /// collision checks (V1 at a leaf still sees only what is perceived from it). 0 = off, the
  /// paper's perception-only state. Default 20 (tuning seed 1000, with survival_depth).
  int memory = 20;
  /// The walls enter the min as obstacles: the wall points nearest to the successor and
  /// +-1, +-2 m along each wall, placed one obstacle radius outside it (so the gap is the
  /// robot's distance to the wall), when perceived.
  bool walls_as_obstacles = true;
  /// Evaluate V1 from a table (bilinear, V1Table's resolution) instead of the network: same choices
  /// to within the table error (a test bounds it), much faster with lookahead.
  bool v1_table = true;
  bool IsValid(std::string* error) const;
};

/// q(turn) for one decision: eq. 10 at the successor of `turn`, with the goal term.
/// A candidate whose move passes through the goal before any collision gets kReachGoal (minus
/// 0.01 per lookahead cycle); one that collides or leaves the room on cycle L (0: this cycle)
/// gets -1 + 0.1 L, below every surviving candidate (whose scores are >= 0).
class ObstacleMinValue final : public ActionValue {
 public:
  static constexpr double kReachGoal = 2.0;
  /// `table` may be null (then the network is evaluated).
  ObstacleMinValue(const RbfNetwork& v1, const V1Table* table, const dynamics::Room::Options& room,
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
  // The score of `turn` from pose (position, heading) at lookahead level `level`; obstacles
  // move from start + level * v to start + (level + 1) * v. *obstacle_value gets V at the leaf.
  double Score(const Eigen::Vector2d& position, double heading, double turn, int level,
               double* obstacle_value) const;
  double Leaf(const Eigen::Vector2d& position, double heading, int level,
              double* obstacle_value) const;
  enum class CycleOutcome { kFree, kGoal, kDoomed };
  // One cycle from `position` along `heading` (the turn already applied) at lookahead level
  // `level`, in the room's order: a predicted collision (unless the goal is passed first), the
  // goal, then leaving the room (avoid_walls). *end gets the robot's end position.
  CycleOutcome Cycle(const Eigen::Vector2d& position, double heading, int level,
                     Eigen::Vector2d* end) const;
  // The most cycles (<= remaining) a collision-free continuation from the pose lasts, by
  // depth-first search; `remaining` if *budget runs out first.
  int Survival(const Eigen::Vector2d& position, double heading, int level, int remaining,
               int* budget) const;
  double V1(double gap, double angle) const;
  static double DoomedScore(int level);

  const RbfNetwork& v1_;
  const V1Table* table_;
  std::vector<double> lookahead_turns_;
  std::vector<double> survival_turns_;  // lookahead_turns_, straight on first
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
  /// Shares an existing table (Clone); `table` null means the network is evaluated directly.
  ValueFunctionPolicy(std::shared_ptr<const RbfNetwork> v1, PlannerOptions options,
                      std::shared_ptr<const V1Table> table);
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
  std::shared_ptr<const V1Table> table_;
  std::unordered_map<int, Eigen::Vector2d> last_seen_;  // index -> position one cycle ago
  struct Remembered {
    Eigen::Vector2d position;      // where it was last seen
    Eigen::Vector2d displacement;  // per cycle, as last observed (or predicted)
    double margin = 0.0;
    int step = 0;                  // the cycle it was last seen
  };
  std::unordered_map<int, Remembered> memory_;  // planner.memory: index -> last sighting
  int last_step_ = -1;
  std::vector<double> previous_turn_;
};

}  // namespace vfa::experiments::pathplan
