#include "pathplan/planner_policy.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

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
  } else if (goal_term != "product" && goal_term != "additive" && goal_term != "none") {
    out << "goal_term is '" << goal_term << "', expected product, additive or none";
  } else if (!(goal_gamma > 0.0 && goal_gamma <= 1.0)) {
    out << "goal_gamma is " << goal_gamma << ", expected in (0, 1]";
  } else if (!(goal_weight >= 0.0 && std::isfinite(goal_weight))) {
    out << "goal_weight is " << goal_weight << ", expected >= 0";
  } else if (!(extra_prediction_cycles >= 0.0 && extra_prediction_cycles <= 10.0)) {
    out << "extra_prediction_cycles is " << extra_prediction_cycles << ", expected in [0, 10]";
  } else {
    return true;
  }
  if (error != nullptr) *error = out.str();
  return false;
}

ObstacleMinValue::ObstacleMinValue(const RbfNetwork& v1, const dynamics::Room::Options& room,
                                   const PlannerOptions& options, const Eigen::Vector2d& position,
                                   double heading, const Eigen::Vector2d& goal,
                                   std::vector<PredictedObstacle> obstacles)
    : v1_(v1),
      room_(room),
      options_(options),
      position_(position),
      heading_(heading),
      goal_(goal),
      obstacles_(std::move(obstacles)),
      bounds_(Eigen::VectorXd::Constant(1, -room.max_turn),
              Eigen::VectorXd::Constant(1, room.max_turn)) {}

double ObstacleMinValue::ObstacleValue(double turn) const {
  double value = 0.0;
  Score(turn, &value);
  return value;
}

double ObstacleMinValue::Score(double turn, double* obstacle_value) const {
  const double heading = heading_ + turn;
  const Eigen::Vector2d end =
      position_ + room_.step_length * Eigen::Vector2d(std::cos(heading), std::sin(heading));
  const double radii = 0.5 * (room_.robot_diameter + room_.obstacle_diameter);
  const dynamics::ClosestApproach goal_approach =
      dynamics::ComputeClosestApproach(position_, end, goal_, goal_);
  const bool reaches_goal = goal_approach.distance <= room_.goal_radius;
  double collision_tau = 2.0;
  for (const PredictedObstacle& o : obstacles_) {
    const dynamics::ClosestApproach a =
        dynamics::ComputeClosestApproach(position_, end, o.start, o.end);
    if (a.distance < radii) collision_tau = std::min(collision_tau, a.tau);
  }
  // The room's order: a collision counts unless the goal was passed earlier in the cycle.
  if (collision_tau <= 1.0 && !(reaches_goal && goal_approach.tau < collision_tau)) {
    *obstacle_value = 0.0;
    return 0.0;
  }
  if (reaches_goal) {
    *obstacle_value = 1.0;
    return kReachGoal;
  }
  const double half = 0.5 * room_.robot_diameter;
  if (options_.avoid_walls &&
      (end.minCoeff() < half || end.maxCoeff() > room_.room_size - half)) {
    *obstacle_value = 0.0;
    return 0.0;
  }
  double value = 1.0;  // No obstacle perceived: the target value of eq. 2.
  for (const PredictedObstacle& o : obstacles_) {
    const Eigen::Vector2d seen = o.end + options_.extra_prediction_cycles * (o.end - o.start);
    const Eigen::Vector2d offset = seen - end;
    const double gap = offset.norm() - radii;
    const double angle = Wrap(std::atan2(offset.y(), offset.x()) - heading);
    if (options_.successor_perception && gap > room_.near_range &&
        !(gap <= room_.view_range && std::abs(angle) <= room_.view_half_angle)) {
      continue;
    }
    value = std::min(value, EvaluateV1(v1_, gap, angle));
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
  for (Eigen::Index j = 0; j < actions.cols(); ++j) (*values)(j) = Score(actions(0, j), &unused);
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
}

void ValueFunctionPolicy::Reset() {
  last_seen_.clear();
  last_step_ = -1;
  previous_turn_.clear();
}

std::unique_ptr<dynamics::RoomPolicy> ValueFunctionPolicy::Clone() const {
  auto copy = std::make_unique<ValueFunctionPolicy>(v1_, options_);
  return copy;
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
    if (options_.prediction == "oracle" && o.moving_obstacles) {
      // The room's own rule: step_length towards the target, stopping on it.
      const Eigen::Vector2d target = room.obstacle_targets()[static_cast<size_t>(p.index)];
      const Eigen::Vector2d to_target = target - at;
      const double distance = to_target.norm();
      next = distance <= o.step_length ? target : Eigen::Vector2d(at + to_target * (o.step_length / distance));
    } else if (options_.prediction == "constant-velocity" && consecutive) {
      const auto previous = last_seen_.find(p.index);
      if (previous != last_seen_.end()) next = at + (at - previous->second);
    }
    predicted.push_back({at, next});
    seen_now[p.index] = at;
  }
  last_seen_ = std::move(seen_now);
  last_step_ = room.steps();
  return predicted;
}

double ValueFunctionPolicy::DoAct(const dynamics::Room& room, std::mt19937_64* /*rng*/) {
  std::vector<PredictedObstacle> predicted = Predict(room);
  const ObstacleMinValue q(*v1_, room.options(), options_, room.robot_position(),
                           room.robot_heading(), room.goal(), std::move(predicted));
  Eigen::VectorXd previous;
  if (!previous_turn_.empty()) previous = Eigen::VectorXd::Constant(1, previous_turn_.back());
  const ActionChoice choice = maximizer_->Maximize(q, previous_turn_.empty() ? nullptr : &previous);
  const double turn = choice.ok ? choice.action(0) : 0.0;
  previous_turn_.assign(1, turn);
  return turn;
}

}  // namespace vfa::experiments::pathplan
