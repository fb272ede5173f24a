#include "pathplan/planner_policy.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

#include "pathplan/grid_turn.h"
#include "pathplan/v1_training.h"
#include "vfa/assert.h"
#include "vfa/solvers/candidate_set_maximizer.h"

namespace vfa::experiments::pathplan {
namespace {

using dynamics::kPi;

double Wrap(double angle) {
  angle = std::remainder(angle, 2.0 * kPi);
  return angle <= -kPi ? angle + 2.0 * kPi : angle;
}

}  // namespace

bool PlannerOptions::IsValid(std::string* error) const {
  std::ostringstream out;
  if (candidates < 2) {
    out << "candidates is " << candidates << ", expected >= 2";
  } else if (generator != "grid" && generator != "grid+previous" && generator != "random") {
    out << "generator is '" << generator << "', expected grid, grid+previous or random";
  } else if (prediction != "static" && prediction != "constant-velocity" &&
             prediction != "oracle") {
    out << "prediction is '" << prediction << "', expected static, constant-velocity or oracle";
  } else if (unknown_velocity != "static" && unknown_velocity != "towards-robot" &&
             unknown_velocity != "inflate") {
    out << "unknown_velocity is '" << unknown_velocity
        << "', expected static, towards-robot or inflate";
  } else if (!(inflate_margin >= 0.0 && inflate_margin <= 5.0)) {
    out << "inflate_margin is " << inflate_margin << ", expected in [0, 5] m";
  } else if (goal_term != "product" && goal_term != "additive" && goal_term != "none") {
    out << "goal_term is '" << goal_term << "', expected product, additive or none";
  } else if (!(goal_gamma > 0.0 && goal_gamma <= 1.0)) {
    out << "goal_gamma is " << goal_gamma << ", expected in (0, 1]";
  } else if (!(goal_weight >= 0.0 && std::isfinite(goal_weight))) {
    out << "goal_weight is " << goal_weight << ", expected >= 0";
  } else if (depth < 1 || depth > 4 || lookahead_candidates < 1) {
    out << "depth must be in [1, 4] and lookahead_candidates >= 1";
  } else if (survival_depth < 0 || survival_depth > 8 || survival_budget < 1) {
    out << "survival_depth must be in [0, 8] and survival_budget >= 1";
  } else if (memory < 0) {
    out << "memory is " << memory << ", expected >= 0 cycles";
  } else if (!(extra_prediction_cycles >= 0.0 && extra_prediction_cycles <= 10.0)) {
    out << "extra_prediction_cycles is " << extra_prediction_cycles << ", expected in [0, 10]";
  } else {
    return true;
  }
  if (error != nullptr) *error = out.str();
  return false;
}

V1Table::V1Table(const RbfNetwork& v1, double d_min, double d_max, double d_step,
                 double angle_step)
    : d_min_(d_min), d_max_(d_max), d_step_(d_step), angle_step_(angle_step) {
  VFA_THROW_UNLESS(v1.dim() == 2 && d_step > 0.0 && angle_step > 0.0 && d_max > d_min,
                   "V1Table::V1Table(): expected a 2-D network, steps > 0 and d_max > d_min");
  nd_ = static_cast<int>(std::ceil((d_max - d_min) / d_step)) + 1;
  na_ = static_cast<int>(std::ceil(2.0 * kPi / angle_step)) + 1;
  angle_step_ = 2.0 * kPi / (na_ - 1);
  d_step_ = (d_max - d_min) / (nd_ - 1);
  values_.resize(static_cast<size_t>(nd_) * na_);
  for (int i = 0; i < na_; ++i) {
    for (int j = 0; j < nd_; ++j) {
      // Unwrapped: EvaluateV1 would wrap -pi to +pi, and the network is not periodic in alpha.
      values_[static_cast<size_t>(i) * nd_ + j] =
          EvaluateV1Unwrapped(v1, d_min_ + j * d_step_, std::min(kPi, -kPi + i * angle_step_));
    }
  }
}

double V1Table::operator()(double distance, double angle) const {
  const double u = (std::clamp(distance, d_min_, d_max_) - d_min_) / d_step_;
  const double v = (Wrap(angle) + kPi) / angle_step_;
  const int j = std::min(nd_ - 2, static_cast<int>(u));
  const int i = std::clamp(static_cast<int>(v), 0, na_ - 2);
  const double fu = u - j;
  const double fv = v - i;
  const double* row0 = &values_[static_cast<size_t>(i) * nd_];
  const double* row1 = row0 + nd_;
  return (1 - fv) * ((1 - fu) * row0[j] + fu * row0[j + 1]) +
         fv * ((1 - fu) * row1[j] + fu * row1[j + 1]);
}

ObstacleMinValue::ObstacleMinValue(const RbfNetwork& v1, const V1Table* table,
                                   const dynamics::Room::Options& room,
                                   const PlannerOptions& options, const Eigen::Vector2d& position,
                                   double heading, const Eigen::Vector2d& goal,
                                   std::vector<PredictedObstacle> obstacles)
    : v1_(v1),
      table_(table),
      room_(room),
      options_(options),
      position_(position),
      heading_(heading),
      goal_(goal),
      obstacles_(std::move(obstacles)),
      bounds_(Eigen::VectorXd::Constant(1, -room.max_turn),
              Eigen::VectorXd::Constant(1, room.max_turn)) {
  const int n = options_.lookahead_candidates;
  for (int i = 0; i < n; ++i) {
    lookahead_turns_.push_back(GridTurn(room.max_turn, i, n));
  }
  survival_turns_ = lookahead_turns_;
  std::stable_sort(survival_turns_.begin(), survival_turns_.end(),
                   [](double a, double b) { return std::abs(a) < std::abs(b); });
}

double ObstacleMinValue::ObstacleValue(double turn) const {
  double value = 0.0;
  Score(position_, heading_, turn, 0, &value);
  return value;
}

double ObstacleMinValue::V1(double gap, double angle) const {
  return table_ != nullptr ? (*table_)(gap, angle) : EvaluateV1(v1_, gap, angle);
}

double ObstacleMinValue::DoomedScore(int level) {
  // Below every surviving branch (scores >= 0); among doomed branches the later failure wins,
  // so a robot with no safe continuation still buys time (obstacles move, views change).
  return -1.0 + 0.1 * level;
}

ObstacleMinValue::CycleOutcome ObstacleMinValue::Cycle(const Eigen::Vector2d& position,
                                                       double heading, int level,
                                                       Eigen::Vector2d* end) const {
  *end = position + room_.step_length * Eigen::Vector2d(std::cos(heading), std::sin(heading));
  const double radii = 0.5 * (room_.robot_diameter + room_.obstacle_diameter);
  const dynamics::ClosestApproach goal_approach =
      dynamics::ComputeClosestApproach(position, *end, goal_, goal_);
  const bool reaches_goal = goal_approach.distance <= room_.goal_radius;
  double collision_tau = 2.0;
  for (const PredictedObstacle& o : obstacles_) {
    const Eigen::Vector2d v = o.end - o.start;
    const Eigen::Vector2d a = o.start + level * v;
    const dynamics::ClosestApproach c =
        dynamics::ComputeCollisionApproach(position, *end, a, a + v, room_.continuous_collisions);
    if (c.distance < radii + o.margin) collision_tau = std::min(collision_tau, c.tau);
  }
  // The room's order: a collision counts unless the goal was passed earlier in the cycle.
  if (collision_tau <= 1.0 && !(reaches_goal && goal_approach.tau < collision_tau)) {
    return CycleOutcome::kDoomed;
  }
  if (reaches_goal) return CycleOutcome::kGoal;
  const double half = 0.5 * room_.robot_diameter;
  if (options_.avoid_walls &&
      (end->minCoeff() < half || end->maxCoeff() > room_.room_size - half)) {
    return CycleOutcome::kDoomed;
  }
  return CycleOutcome::kFree;
}

int ObstacleMinValue::Survival(const Eigen::Vector2d& position, double heading, int level,
                               int remaining, int* budget) const {
  if (remaining <= 0) return 0;
  int longest = 0;
  for (double turn : survival_turns_) {
    if (--*budget < 0) return remaining;  // Unknown counts as surviving.
    Eigen::Vector2d end;
    const CycleOutcome outcome = Cycle(position, heading + turn, level, &end);
    if (outcome == CycleOutcome::kGoal) return remaining;
    if (outcome == CycleOutcome::kDoomed) continue;
    longest = std::max(longest, 1 + Survival(end, heading + turn, level + 1, remaining - 1, budget));
    if (longest == remaining) break;
  }
  return longest;
}

double ObstacleMinValue::Score(const Eigen::Vector2d& position, double heading, double turn,
                               int level, double* obstacle_value) const {
  heading += turn;
  Eigen::Vector2d end;
  const CycleOutcome outcome = Cycle(position, heading, level, &end);
  if (outcome == CycleOutcome::kDoomed) {
    *obstacle_value = 0.0;
    return DoomedScore(level);
  }
  if (outcome == CycleOutcome::kGoal) {
    *obstacle_value = 1.0;
    return kReachGoal - 0.01 * level;  // Sooner is better.
  }
  if (level == 0 && options_.survival_depth > 0) {
    int budget = options_.survival_budget;
    const int lasts = Survival(end, heading, 1, options_.survival_depth, &budget);
    if (lasts < options_.survival_depth) {
      *obstacle_value = 0.0;
      return DoomedScore(1 + lasts);
    }
  }
  if (level + 1 >= options_.depth) return Leaf(end, heading, level + 1, obstacle_value);
  double best = -2.0;
  for (double next_turn : lookahead_turns_) {
    double value = 0.0;
    const double score = Score(end, heading, next_turn, level + 1, &value);
    if (score > best) {
      best = score;
      *obstacle_value = value;
    }
  }
  return best;
}

double ObstacleMinValue::Leaf(const Eigen::Vector2d& end, double heading, int level,
                              double* obstacle_value) const {
  const double radii = 0.5 * (room_.robot_diameter + room_.obstacle_diameter);
  auto perceived = [&](double gap, double angle) {
    return !options_.successor_perception || gap <= room_.near_range ||
           (gap <= room_.view_range && std::abs(angle) <= room_.view_half_angle);
  };
  double value = 1.0;  // No obstacle perceived: the target value of eq. 2.
  for (const PredictedObstacle& o : obstacles_) {
    const Eigen::Vector2d v = o.end - o.start;
    const Eigen::Vector2d seen = o.start + (level + options_.extra_prediction_cycles) * v;
    const Eigen::Vector2d offset = seen - end;
    const double gap = offset.norm() - radii - o.margin;
    const double angle = Wrap(std::atan2(offset.y(), offset.x()) - heading);
    if (perceived(gap, angle)) value = std::min(value, V1(gap, angle));
  }
  if (options_.walls_as_obstacles) {
    const double r = 0.5 * room_.obstacle_diameter;
    const double size = room_.room_size;
    for (int wall = 0; wall < 4; ++wall) {
      const int axis = wall / 2;           // 0: x = const walls, 1: y = const walls
      const double at = wall % 2 == 0 ? -r : size + r;
      const double distance = std::abs(end(axis) - at);
      if (distance - radii > std::max(room_.near_range, room_.view_range)) continue;
      for (int k = -2; k <= 2; ++k) {
        Eigen::Vector2d point = end;
        point(axis) = at;
        point(1 - axis) += k;
        const Eigen::Vector2d offset = point - end;
        const double gap = offset.norm() - radii;
        const double angle = Wrap(std::atan2(offset.y(), offset.x()) - heading);
        if (perceived(gap, angle)) value = std::min(value, V1(gap, angle));
      }
    }
  }
  *obstacle_value = value;
  const double distance = (goal_ - end).norm();
  if (options_.goal_term == "product") return value * std::pow(options_.goal_gamma, distance);
  if (options_.goal_term == "additive") {
    return value + options_.goal_weight * ((goal_ - position_).norm() - distance);
  }
  return value;
}

void ObstacleMinValue::DoValues(const Eigen::MatrixXd& actions, Eigen::VectorXd* values) const {
  double unused = 0.0;
  for (Eigen::Index j = 0; j < actions.cols(); ++j) {
    (*values)(j) = Score(position_, heading_, actions(0, j), 0, &unused);
  }
}

bool ObstacleMinValue::DoValueAndGradient(CRef /*action*/, double* value,
                                          Eigen::VectorXd* /*gradient*/) const {
  *value = kUndefined;  // Piecewise (min, collisions): no gradient; candidate sets only.
  return false;
}

ValueFunctionPolicy::ValueFunctionPolicy(std::shared_ptr<const RbfNetwork> v1,
                                         PlannerOptions options)
    : v1_(std::move(v1)), options_(std::move(options)) {
  std::string error;
  VFA_THROW_UNLESS(options_.IsValid(&error),
                   "ValueFunctionPolicy::ValueFunctionPolicy(): invalid options: " << error);
  VFA_THROW_UNLESS(v1_ != nullptr && v1_->dim() == 2 && v1_->num_neurons() > 0,
                   "ValueFunctionPolicy::ValueFunctionPolicy(): V1 must be a non-empty 2-D "
                   "network over <d, alpha>");
  solvers::CandidateSetMaximizer::Options m;
  m.count = options_.candidates;
  m.generator = solvers::CandidateGeneratorFromString(options_.generator);
  maximizer_ = std::make_unique<solvers::CandidateSetMaximizer>(m);
  if (options_.v1_table) {
    // Gaps from -1 m (collisions) to 10 m (beyond any perception range in use).
    table_ = std::make_shared<V1Table>(*v1_, -1.0, 10.0, V1Table::kDistanceStep,
                                       dynamics::DegreesToRadians(V1Table::kAngleStepDegrees));
  }
}

ValueFunctionPolicy::ValueFunctionPolicy(std::shared_ptr<const RbfNetwork> v1,
                                         PlannerOptions options,
                                         std::shared_ptr<const V1Table> table)
    : ValueFunctionPolicy(std::move(v1), [&] {
        options.v1_table = false;  // Do not build a second table.
        return options;
      }()) {
  options_.v1_table = table != nullptr;
  table_ = std::move(table);
}

void ValueFunctionPolicy::Reset() {
  last_seen_.clear();
  memory_.clear();
  last_step_ = -1;
  previous_turn_.clear();
}

std::unique_ptr<dynamics::RoomPolicy> ValueFunctionPolicy::Clone() const {
  return std::make_unique<ValueFunctionPolicy>(v1_, options_, table_);
}

std::vector<PredictedObstacle> ValueFunctionPolicy::Predict(const dynamics::Room& room) {
  const dynamics::Room::Options& o = room.options();
  const double radii = 0.5 * (o.robot_diameter + o.obstacle_diameter);
  const Eigen::Vector2d position = room.robot_position();
  const double heading = room.robot_heading();
  const bool consecutive = last_step_ >= 0 && room.steps() == last_step_ + 1;
  std::unordered_map<int, Eigen::Vector2d> seen_now;
  std::vector<PredictedObstacle> predicted;
  for (const dynamics::PerceivedObstacle& p : room.Perceive()) {
    const double bearing = heading + p.angle;
    const Eigen::Vector2d at =
        position + (p.distance + radii) * Eigen::Vector2d(std::cos(bearing), std::sin(bearing));
    Eigen::Vector2d next = at;
    double margin = 0.0;
    if (options_.prediction == "oracle" && o.moving_obstacles) {
      // The room's own rule: step_length towards the target, stopping on it.
      const Eigen::Vector2d target = room.obstacle_targets()[static_cast<size_t>(p.index)];
      const Eigen::Vector2d to_target = target - at;
      const double distance = to_target.norm();
      next = distance <= o.step_length ? target : Eigen::Vector2d(at + to_target * (o.step_length / distance));
    } else if (options_.prediction == "constant-velocity") {
      const auto previous = consecutive ? last_seen_.find(p.index) : last_seen_.end();
      if (previous != last_seen_.end()) {
        next = at + (at - previous->second);
      } else if (options_.unknown_velocity == "towards-robot" && o.moving_obstacles) {
        // First sight: assume the worst, a full step straight at the robot.
        const Eigen::Vector2d to_robot = position - at;
        next = at + to_robot * (o.step_length / std::max(to_robot.norm(), 1e-9));
      } else if (options_.unknown_velocity == "inflate" && o.moving_obstacles) {
        margin = options_.inflate_margin;
      }
    }
    predicted.push_back({at, next, margin});
    seen_now[p.index] = at;
    if (options_.memory > 0) memory_[p.index] = {at, next - at, margin, room.steps()};
  }
  if (options_.memory > 0) {
    for (auto it = memory_.begin(); it != memory_.end();) {
      const int age = room.steps() - it->second.step;
      if (age > options_.memory || age < 0) {
        it = memory_.erase(it);
        continue;
      }
      if (age > 0) {
        const Remembered& r = it->second;
        const Eigen::Vector2d now = r.position + age * r.displacement;
        predicted.push_back({now, now + r.displacement, r.margin});
      }
      ++it;
    }
  }
  last_seen_ = std::move(seen_now);
  last_step_ = room.steps();
  return predicted;
}

double ValueFunctionPolicy::DoAct(const dynamics::Room& room, std::mt19937_64* /*rng*/) {
  std::vector<PredictedObstacle> predicted = Predict(room);
  const ObstacleMinValue q(*v1_, table_.get(), room.options(), options_, room.robot_position(),
                           room.robot_heading(), room.goal(), std::move(predicted));
  Eigen::VectorXd previous;
  if (!previous_turn_.empty()) previous = Eigen::VectorXd::Constant(1, previous_turn_.back());
  const ActionChoice choice = maximizer_->Maximize(q, previous_turn_.empty() ? nullptr : &previous);
  const double turn = choice.ok ? choice.action(0) : 0.0;
  previous_turn_.assign(1, turn);
  return turn;
}

}  // namespace vfa::experiments::pathplan
