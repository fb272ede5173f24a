#pragma once

#include <functional>
#include <memory>
#include <random>
#include <string>
#include <string_view>

#include "vfa/dynamics/room.h"

namespace vfa::dynamics {

/// A robot policy for the room (paper section 4.1): the heading change [rad] for the next cycle.
/// Act checks its input, calls DoAct and clamps the turn into [-max_turn, max_turn] of the room,
/// so a policy can never make Room::Step throw. The baselines below look only at what the robot
/// perceives (Room::Perceive), its own pose and the goal; a policy is free to read more of the
/// room (e.g. to count unavoidable collisions), but should say so. Not thread-safe: Clone() per
/// thread.
class RoomPolicy {
 public:
  virtual ~RoomPolicy() = default;
  virtual std::string name() const = 0;
  /// Called before each episode.
  virtual void Reset() {}
  /// The turn for the room's current state. `rng` drives stochastic policies.
  /// @throws std::invalid_argument if rng is null; std::logic_error if the episode is over.
  double Act(const Room& room, std::mt19937_64* rng);
  virtual std::unique_ptr<RoomPolicy> Clone() const = 0;

 private:
  virtual double DoAct(const Room& room, std::mt19937_64* rng) = 0;
};

/// A policy from a function (tests, quick experiments). The function must be copyable and
/// thread-compatible (Clone copies it).
class FunctionRoomPolicy final : public RoomPolicy {
 public:
  using Function = std::function<double(const Room&, std::mt19937_64*)>;
  /// @throws std::invalid_argument if function is empty.
  FunctionRoomPolicy(std::string name, Function function);
  std::string name() const override { return name_; }
  std::unique_ptr<RoomPolicy> Clone() const override;

 private:
  double DoAct(const Room& room, std::mt19937_64* rng) override;
  std::string name_;
  Function function_;
};

/// `exploration`: random heading changes, the paper's exploration policy (its success rate "was
/// close to zero"). The paper gives no details; each cycle, with probability change_probability,
/// the turn is uniform in [-max_turn, max_turn], otherwise the robot goes straight on.
class ExplorationPolicy final : public RoomPolicy {
 public:
  struct Options {
    double change_probability = 1.0;  ///< Chance of a random turn per cycle [-]; 1: every cycle.
    bool IsValid(std::string* error) const;
  };
  ExplorationPolicy();
  explicit ExplorationPolicy(Options options);
  std::string name() const override { return "exploration"; }
  std::unique_ptr<RoomPolicy> Clone() const override;

 private:
  double DoAct(const Room& room, std::mt19937_64* rng) override;
  Options options_;
};

/// `straight`: turn towards the goal as fast as allowed, ignoring obstacles.
class StraightToGoalPolicy final : public RoomPolicy {
 public:
  std::string name() const override { return "straight"; }
  std::unique_ptr<RoomPolicy> Clone() const override;

 private:
  double DoAct(const Room& room, std::mt19937_64* rng) override;
};

/// `potential-field`: the classical reactive avoider (Khatib's artificial potential field) on the
/// perceived obstacles: a unit attraction towards the goal plus, for each perceived obstacle
/// with gap d < influence_range, a repulsion gain * (1/d - 1/influence_range) / d^2 away from
/// it; the robot turns towards the resulting direction (clamped to max_turn). Sees only what
/// Room::Perceive reports, and predicts nothing of the obstacles' motion.
class PotentialFieldPolicy final : public RoomPolicy {
 public:
  struct Options {
    double influence_range = 2.5;  ///< Obstacles with a larger gap are ignored [m].
    double gain = 2.0;             ///< Repulsion gain [m] (1: comparable to the goal at 1 m gap).
    double min_gap = 0.05;         ///< Gaps are floored here to bound the repulsion [m].
    bool IsValid(std::string* error) const;
  };
  PotentialFieldPolicy();
  explicit PotentialFieldPolicy(Options options);
  std::string name() const override { return "potential-field"; }
  std::unique_ptr<RoomPolicy> Clone() const override;

 private:
  double DoAct(const Room& room, std::mt19937_64* rng) override;
  Options options_;
};

/// "exploration", "straight" or "potential-field", with default options.
/// @throws std::invalid_argument on an unknown name (the message lists the names).
std::unique_ptr<RoomPolicy> MakeRoomPolicy(std::string_view name);

/// The heading change [rad, wrapped to (-pi, pi]] that would point `heading` at `direction`.
double TurnTowards(double heading, const Eigen::Vector2d& direction);

}  // namespace vfa::dynamics
