#pragma once

#include <string>
#include <string_view>

#include <Eigen/Core>

#include "vfa/dynamics/angles.h"
#include "vfa/dynamics/lift_curve.h"
#include "vfa/types.h"

namespace vfa::dynamics {

/// Indices of the aircraft state z = <d_x, d_h, alpha, V_x, V_h> (paper eq. 11), SI units:
/// d_x [m] distance to the end of the strip along the ground (decreases as the aircraft flies
/// towards it), d_h [m] height, alpha [rad] pitch (0 = level), V_x [m/s] horizontal speed
/// towards the strip, V_h [m/s] vertical speed (> 0 climbing).
enum AircraftStateIndex : int { kDx = 0, kDh = 1, kAlpha = 2, kVx = 3, kVh = 4 };
/// Indices of the action a = <p, r> (eq. 12): p [N] thrust, r [rad per step] pitch change.
enum AircraftActionIndex : int { kThrust = 0, kPitchRate = 1 };
inline constexpr int kAircraftStateSize = 5;
inline constexpr int kAircraftActionSize = 2;

/// The paper's constants (appendix A table), SI units.
struct AircraftParameters {
  double air_density = 1.3;       ///< rho [kg/m^3] ("atmospheric pressure" in the paper).
  double drag_coefficient = 2.0;  ///< c_w [-].
  double gravity = 9.81;          ///< g [m/s^2].
  double drag_area = 10.0;        ///< A [m^2], cross section of the vanes.
  double wing_area = 528.2;       ///< A_F [m^2], vane area of a 747.
  double mass = 350000.0;         ///< m [kg], a filled 747.
  double max_thrust = 1030.4e3;   ///< F_smax [N], 4 x 257.6 kN.
  double max_pitch_rate = DegreesToRadians(10.0);  ///< |r| bound [rad per step] (eq. 12: 10 deg).
  double time_step = 1.0;         ///< dt [s] (eq. 16-17).

  /// True if all entries are finite and > 0 (gravity, drag_coefficient >= 0).
  bool IsValid(std::string* error) const;
};

/// Direction of the lift F_a = 1/2 rho c_a(alpha) A_F |V|^2 (the paper does not say).
enum class LiftDirection {
  kFuselageNormal,  ///< Default: perpendicular to the fuselage axis, (-sin alpha, cos alpha).
  kVelocityNormal,  ///< Perpendicular to the velocity, (-V_h, V_x) / |V| (textbook lift).
};
/// Direction of the thrust p.
enum class ThrustDirection {
  kFuselageAxis,  ///< Default: along the fuselage, (cos alpha, sin alpha).
  kHorizontal,    ///< Always horizontal, (1, 0).
};
/// Which pitch the forces of the step t -> t+1 use.
enum class ForcePitch {
  kNext,     ///< Default: alpha_{t+1} = alpha_t + r_t (the issue's choice).
  kCurrent,  ///< alpha_t.
};

std::string ToString(LiftDirection value);   ///< "fuselage-normal" | "velocity-normal"
std::string ToString(ThrustDirection value); ///< "fuselage-axis" | "horizontal"
std::string ToString(ForcePitch value);      ///< "next" | "current"
/// Parse ToString's names; return false (output unchanged) on an unknown name.
bool FromString(std::string_view name, LiftDirection* value);
bool FromString(std::string_view name, ThrustDirection* value);
bool FromString(std::string_view name, ForcePitch* value);

/// The aircraft's forces (paper appendix A, with the choices where the paper is
/// silent), in the ground frame (x towards the strip, h up). Thread-safe (immutable).
class AircraftModel {
 public:
  struct Options {
    AircraftParameters parameters;
    LiftCurve lift_curve = LiftCurve::Default();
    LiftDirection lift_direction = LiftDirection::kFuselageNormal;
    ThrustDirection thrust_direction = ThrustDirection::kFuselageAxis;
    ForcePitch force_pitch = ForcePitch::kNext;

    bool IsValid(std::string* error) const;
  };

  /// @throws std::invalid_argument unless options.IsValid().
  AircraftModel();  ///< The default model.
  explicit AircraftModel(Options options);

  const Options& options() const { return options_; }
  const AircraftParameters& parameters() const { return options_.parameters; }

  /// The acceleration [m/s^2] (a_x towards the strip, a_h up) from thrust [N] at pitch
  /// alpha [rad] with velocity (v_x, v_h) [m/s]: (thrust + lift + drag + gravity) / m.
  void Acceleration(double alpha, double thrust, double v_x, double v_h, double* a_x,
                    double* a_h) const;

  /// The pitch [rad] the forces of a step use, given alpha_t and alpha_{t+1}.
  double ForcePitchOf(double alpha_now, double alpha_next) const {
    return options_.force_pitch == ForcePitch::kNext ? alpha_next : alpha_now;
  }

  /// The action bounds: p in [0, max_thrust] N, r in [-max_pitch_rate, max_pitch_rate] rad.
  Box ActionBounds() const;

 private:
  Options options_;
};

/// Unit conversions at I/O: SI inside, the paper's units (table 1) outside.
/// State: d_x, d_h [km], alpha [degrees], V_x, V_h [km/h]. Action: p [kN], r [degrees per step].
Eigen::VectorXd AircraftStateToPaperUnits(CRef state_si);
Eigen::VectorXd AircraftStateFromPaperUnits(CRef state_paper);
Eigen::VectorXd AircraftActionToPaperUnits(CRef action_si);
Eigen::VectorXd AircraftActionFromPaperUnits(CRef action_paper);


}  // namespace vfa::dynamics
