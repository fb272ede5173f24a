#include "vfa/dynamics/room_policies.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

#include "vfa/assert.h"

namespace vfa::dynamics {

double TurnTowards(double heading, const Eigen::Vector2d& direction) {
  const double turn = std::remainder(std::atan2(direction.y(), direction.x()) - heading, 2.0 * kPi);
  return turn <= -kPi ? turn + 2.0 * kPi : turn;
}

double RoomPolicy::Act(const Room& room, std::mt19937_64* rng) {
  VFA_THROW_UNLESS(rng != nullptr, "RoomPolicy::Act(): rng is null");
  VFA_THROW_LOGIC_UNLESS(room.outcome() == RoomOutcome::kRunning,
                         "RoomPolicy::Act(): the episode is over");
  const double turn = DoAct(room, rng);
  const double max_turn = room.options().max_turn;
  // A NaN turn (a broken policy) becomes straight on rather than an exception mid-episode.
  return std::isfinite(turn) ? std::clamp(turn, -max_turn, max_turn) : 0.0;
}

FunctionRoomPolicy::FunctionRoomPolicy(std::string name, Function function)
    : name_(std::move(name)), function_(std::move(function)) {
  VFA_THROW_UNLESS(static_cast<bool>(function_),
                   "FunctionRoomPolicy::FunctionRoomPolicy(): the function is empty");
}
std::unique_ptr<RoomPolicy> FunctionRoomPolicy::Clone() const {
  return std::make_unique<FunctionRoomPolicy>(*this);
}
double FunctionRoomPolicy::DoAct(const Room& room, std::mt19937_64* rng) {
  return function_(room, rng);
}

bool ExplorationPolicy::Options::IsValid(std::string* error) const {
  if (change_probability >= 0.0 && change_probability <= 1.0) return true;
  if (error != nullptr) {
    *error = "change_probability is " + std::to_string(change_probability) + ", expected in [0, 1]";
  }
  return false;
}
ExplorationPolicy::ExplorationPolicy() : ExplorationPolicy(Options()) {}
ExplorationPolicy::ExplorationPolicy(Options options) : options_(options) {
  std::string error;
  VFA_THROW_UNLESS(options_.IsValid(&error),
                   "ExplorationPolicy::ExplorationPolicy(): invalid options: " << error);
}
std::unique_ptr<RoomPolicy> ExplorationPolicy::Clone() const {
  return std::make_unique<ExplorationPolicy>(*this);
}
double ExplorationPolicy::DoAct(const Room& room, std::mt19937_64* rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  // Both numbers are always drawn, so the stream does not depend on the branch taken.
  const double change = unit(*rng);
  const double turn = (2.0 * unit(*rng) - 1.0) * room.options().max_turn;
  return change < options_.change_probability ? turn : 0.0;
}

std::unique_ptr<RoomPolicy> StraightToGoalPolicy::Clone() const {
  return std::make_unique<StraightToGoalPolicy>(*this);
}
double StraightToGoalPolicy::DoAct(const Room& room, std::mt19937_64* /*rng*/) {
  return TurnTowards(room.robot_heading(), room.goal() - room.robot_position());
}

bool PotentialFieldPolicy::Options::IsValid(std::string* error) const {
  if (influence_range > 0 && gain >= 0 && min_gap > 0 && std::isfinite(influence_range) &&
      std::isfinite(gain)) {
    return true;
  }
  if (error != nullptr) *error = "expected influence_range > 0, gain >= 0 and min_gap > 0";
  return false;
}
PotentialFieldPolicy::PotentialFieldPolicy() : PotentialFieldPolicy(Options()) {}
PotentialFieldPolicy::PotentialFieldPolicy(Options options) : options_(options) {
  std::string error;
  VFA_THROW_UNLESS(options_.IsValid(&error),
                   "PotentialFieldPolicy::PotentialFieldPolicy(): invalid options: " << error);
}
std::unique_ptr<RoomPolicy> PotentialFieldPolicy::Clone() const {
  return std::make_unique<PotentialFieldPolicy>(*this);
}
double PotentialFieldPolicy::DoAct(const Room& room, std::mt19937_64* /*rng*/) {
  const Eigen::Vector2d to_goal = room.goal() - room.robot_position();
  Eigen::Vector2d force = to_goal / std::max(to_goal.norm(), 1e-9);
  const double heading = room.robot_heading();
  for (const PerceivedObstacle& obstacle : room.Perceive()) {
    const double gap = std::max(obstacle.distance, options_.min_gap);
    if (gap >= options_.influence_range) continue;
    const double bearing = heading + obstacle.angle;  // world frame
    const double magnitude =
        options_.gain * (1.0 / gap - 1.0 / options_.influence_range) / (gap * gap);
    force -= magnitude * Eigen::Vector2d(std::cos(bearing), std::sin(bearing));
  }
  return TurnTowards(heading, force);
}

std::unique_ptr<RoomPolicy> MakeRoomPolicy(std::string_view name) {
  if (name == "exploration") return std::make_unique<ExplorationPolicy>();
  if (name == "straight") return std::make_unique<StraightToGoalPolicy>();
  if (name == "potential-field") return std::make_unique<PotentialFieldPolicy>();
  VFA_THROW_UNLESS(false, "MakeRoomPolicy(): unknown policy '"
                              << name << "', expected exploration, straight or potential-field");
  return nullptr;
}

}  // namespace vfa::dynamics
