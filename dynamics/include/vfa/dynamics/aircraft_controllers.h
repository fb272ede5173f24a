#pragma once

#include <memory>
#include <random>
#include <string>
#include <string_view>

#include <Eigen/Core>

#include "vfa/dynamics/aircraft_model.h"
#include "vfa/types.h"

namespace vfa::dynamics {

/// A policy for the autoland aircraft: action <p [N], r [rad/step]> from the state (SI units).
/// Act validates its input, calls DoAct and clamps the result into action_bounds() (so a
/// controller can never produce an action Step rejects). Not thread-safe: Clone() per thread.
class AircraftController {
 public:
  virtual ~AircraftController() = default;

  virtual std::string name() const = 0;
  const Box& action_bounds() const { return action_bounds_; }

  /// Called before each episode.
  virtual void Reset() {}

  /// Writes the action for `state` to *action (size 2). `rng` drives stochastic controllers.
  /// @throws std::invalid_argument on a wrong size, a non-finite state or a null pointer.
  void Act(CRef state, std::mt19937_64* rng, Eigen::VectorXd* action);

  virtual std::unique_ptr<AircraftController> Clone() const = 0;

 protected:
  explicit AircraftController(Box action_bounds);

 private:
  virtual void DoAct(CRef state, std::mt19937_64* rng, Eigen::VectorXd* action) = 0;

  Box action_bounds_;
};

/// The hand-made `reference` controller: fly a straight glide path towards an aim point on the
/// ground while slowing down on a distance schedule, then flare with an exponential sink law.
/// Each step it turns the desired velocity into a desired acceleration and picks the pitch
/// alpha_{t+1} (from a grid within the pitch-rate limit) and thrust that achieve it best under
/// the model's forces (thrust is linear in p, so p is a clamped least-squares solve per pitch).
class ReferenceController final : public AircraftController {
 public:
  struct Options {
    double aim_distance = 3500.0;     ///< d_x of the glide path's aim point [m].
    double touchdown_speed = 75.0;    ///< V_x at the end of the approach [m/s] (270 km/h).
    double speed_gain = 0.003;        ///< Extra V_x per metre to the aim point [1/s].
    double max_speed = 200.0;         ///< Upper limit of the V_x schedule [m/s].
    double max_sink_rate = 40.0;      ///< Steepest commanded descent [m/s].
    /// Flare: V_h >= -(final_sink_rate + d_h / this) [s]. 11 s, not 10: with 10 the flare
    /// saturates (alpha 15 deg, full thrust) and lands only under Euler, whose position update
    /// with the new velocity gives each flare step about a_h dt^2 / 2 of extra height; under
    /// CVODE 26% of touchdowns were too hard (docs/dynamics.md, "closed loop").
    double flare_time_constant = 11.0;
    double final_sink_rate = 1.0;     ///< Flare floor [m/s] (the target allows up to 6.9).
    double horizontal_time_constant = 5.0;  ///< Time to correct a V_x error [s].
    double vertical_time_constant = 2.0;    ///< Time to correct a V_h error [s].
    double vertical_weight = 3.0;    ///< Weight of a_h over a_x errors in the allocation [-].
    double overspeed_scale = 50.0;    ///< The vertical weight falls to 5% this much too fast [m/s].
    double min_alpha = DegreesToRadians(-10.0);  ///< Pitch range used [rad]:
    double max_alpha = DegreesToRadians(15.0);   ///< below the 16 deg stall.
    int num_pitch_candidates = 41;    ///< Grid of alpha_{t+1} within the pitch-rate limit.

    bool IsValid(std::string* error) const;
  };

  explicit ReferenceController(AircraftModel model);
  ReferenceController(AircraftModel model, Options options);

  std::string name() const override { return "reference"; }
  std::unique_ptr<AircraftController> Clone() const override;

 private:
  void DoAct(CRef state, std::mt19937_64* rng, Eigen::VectorXd* action) override;

  AircraftModel model_;
  Options options_;
};

/// `random`: actions uniform in the action bounds.
class RandomController final : public AircraftController {
 public:
  explicit RandomController(Box action_bounds);
  std::string name() const override { return "random"; }
  std::unique_ptr<AircraftController> Clone() const override;

 private:
  void DoAct(CRef state, std::mt19937_64* rng, Eigen::VectorXd* action) override;
};

/// `constant`: the same action every step.
class ConstantController final : public AircraftController {
 public:
  /// @throws std::invalid_argument unless action lies in action_bounds.
  ConstantController(Box action_bounds, Eigen::VectorXd action);
  std::string name() const override { return "constant"; }
  std::unique_ptr<AircraftController> Clone() const override;

 private:
  void DoAct(CRef state, std::mt19937_64* rng, Eigen::VectorXd* action) override;

  Eigen::VectorXd action_;
};

/// "reference" (with reference_options), "random" or "constant" (which uses constant_action,
/// SI units) for `model`.
/// @throws std::invalid_argument on an unknown name, invalid options or an invalid constant action.
std::unique_ptr<AircraftController> MakeAircraftController(
    std::string_view name, const AircraftModel& model, CRef constant_action,
    const ReferenceController::Options& reference_options = {});

}  // namespace vfa::dynamics
