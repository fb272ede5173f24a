#pragma once

// Configs of the aircraft, the autoland task and the reference controller for the experiments'
// --config / --set / --dump-config (one field list each). Fields are in the paper's units
// (km, km/h, degrees, kN) where a person reads them; ToOptions() converts to the SI options of
// vfa::dynamics. Defaults are taken from those options, so they are stated once (in dynamics/).

#include <string>

#include "vfa/dynamics/aircraft_controllers.h"
#include "vfa/dynamics/aircraft_dynamics.h"
#include "vfa/dynamics/autoland.h"

namespace vfa::experiments {

/// The aircraft model and its integrators (AircraftDynamics::Options).
struct AircraftConfig {
  std::string integrator;        ///< euler | cvode
  double air_density = 0;        ///< rho [kg/m^3]
  double drag_coefficient = 0;   ///< c_w [-]
  double gravity = 0;            ///< g [m/s^2]
  double drag_area = 0;          ///< A [m^2]
  double wing_area = 0;          ///< A_F [m^2]
  double mass = 0;               ///< m [kg]
  double max_thrust_kn = 0;      ///< F_smax [kN]
  double max_pitch_rate_deg = 0; ///< |r| bound [deg per step]
  double time_step = 0;          ///< dt [s]
  std::string lift_curve;        ///< "alpha_deg:c_a,..."
  std::string lift_direction;
  std::string thrust_direction;
  std::string force_pitch;
  std::string cvode_method;
  double cvode_rtol = 0;
  double cvode_atol = 0;
  int cvode_max_steps = 0;
  double euler_inverse_tolerance = 0;
  int euler_inverse_max_iterations = 0;
  double euler_inverse_verify_tolerance = 0;

  AircraftConfig();  ///< The library's defaults.
  explicit AircraftConfig(const dynamics::AircraftDynamics::Options& options);

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("integrator", &integrator, "euler (the paper's eq. 16-17) or cvode (SUNDIALS ODE)");
    a->Visit("air_density", &air_density, "rho [kg/m^3] (paper 1.3)");
    a->Visit("drag_coefficient", &drag_coefficient, "c_w [-] (paper 2.0)");
    a->Visit("gravity", &gravity, "g [m/s^2] (paper 9.81)");
    a->Visit("drag_area", &drag_area, "A [m^2] (paper 10)");
    a->Visit("wing_area", &wing_area, "A_F [m^2] (paper 528.2)");
    a->Visit("mass", &mass, "m [kg] (paper 350000)");
    a->Visit("max_thrust_kn", &max_thrust_kn, "F_smax [kN] (paper 1030.4)");
    a->Visit("max_pitch_rate_deg", &max_pitch_rate_deg, "|r| bound [deg per step] (paper 10)");
    a->Visit("time_step", &time_step, "dt [s] (paper 1)");
    a->Visit("lift_curve", &lift_curve, "c_a(alpha): alpha_deg:c_a,... piecewise linear");
    a->Visit("lift_direction", &lift_direction, "fuselage-normal or velocity-normal");
    a->Visit("thrust_direction", &thrust_direction, "fuselage-axis or horizontal");
    a->Visit("force_pitch", &force_pitch, "pitch of the step's forces: next or current");
    a->Visit("cvode_method", &cvode_method, "bdf or adams");
    a->Visit("cvode_rtol", &cvode_rtol, "CVODE relative tolerance");
    a->Visit("cvode_atol", &cvode_atol, "CVODE absolute tolerance [m, m/s]");
    a->Visit("cvode_max_steps", &cvode_max_steps, "CVODE internal steps per 1 s step");
    a->Visit("euler_inverse_tolerance", &euler_inverse_tolerance,
             "Newton tolerance on |V| of the Euler inverse [relative]");
    a->Visit("euler_inverse_max_iterations", &euler_inverse_max_iterations,
             "Newton iterations per monotone piece of the Euler inverse");
    a->Visit("euler_inverse_verify_tolerance", &euler_inverse_verify_tolerance,
             "a predecessor must reproduce the velocity to this [relative]");
  }
  /// False (with the reason) on unknown names, a malformed lift curve or invalid options.
  bool IsValid(std::string* error) const;
  /// @throws std::invalid_argument unless IsValid().
  dynamics::AircraftDynamics::Options ToOptions() const;
};

/// The autoland task (AutolandTask::Options); regions as "lo:hi,..." in paper units
/// (km, km, deg, km/h, km/h).
struct AutolandTaskConfig {
  std::string start_region;
  std::string target_region;
  std::string state_box;
  int max_steps = 0;

  AutolandTaskConfig();  ///< The library's defaults (table 1 and the issue's state box).

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("start_region", &start_region, "table 1 start region, lo:hi per state, paper units");
    a->Visit("target_region", &target_region, "table 1 target region (d_h entry ignored)");
    a->Visit("state_box", &state_box, "leaving this box in the air fails the episode");
    a->Visit("max_steps", &max_steps, "episodes fail after this many steps");
  }
  bool IsValid(std::string* error) const;
  dynamics::AutolandTask::Options ToOptions() const;
};

/// The reference controller (ReferenceController::Options), speeds in km/h, angles in degrees.
struct ReferenceControllerConfig {
  double aim_distance_km = 0;
  double touchdown_speed_kmh = 0;
  double speed_gain = 0;
  double max_speed_kmh = 0;
  double max_sink_rate_kmh = 0;
  double flare_time_constant = 0;
  double final_sink_rate_kmh = 0;
  double horizontal_time_constant = 0;
  double vertical_time_constant = 0;
  double vertical_weight = 0;
  double overspeed_scale_kmh = 0;
  double min_alpha_deg = 0;
  double max_alpha_deg = 0;
  int num_pitch_candidates = 0;

  ReferenceControllerConfig();

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("aim_distance_km", &aim_distance_km, "d_x of the glide path's aim point [km]");
    a->Visit("touchdown_speed_kmh", &touchdown_speed_kmh, "V_x at the end of the approach");
    a->Visit("speed_gain", &speed_gain, "extra V_x per metre to the aim point [1/s]");
    a->Visit("max_speed_kmh", &max_speed_kmh, "upper limit of the V_x schedule");
    a->Visit("max_sink_rate_kmh", &max_sink_rate_kmh, "steepest commanded descent");
    a->Visit("flare_time_constant", &flare_time_constant,
             "flare: V_h >= -(final sink + d_h / this) [s]");
    a->Visit("final_sink_rate_kmh", &final_sink_rate_kmh, "flare floor");
    a->Visit("horizontal_time_constant", &horizontal_time_constant, "V_x correction time [s]");
    a->Visit("vertical_time_constant", &vertical_time_constant, "V_h correction time [s]");
    a->Visit("vertical_weight", &vertical_weight, "weight of a_h over a_x errors [-]");
    a->Visit("overspeed_scale_kmh", &overspeed_scale_kmh,
             "vertical weight falls to 5% this much too fast");
    a->Visit("min_alpha_deg", &min_alpha_deg, "lowest pitch used");
    a->Visit("max_alpha_deg", &max_alpha_deg, "highest pitch used (stall at 16)");
    a->Visit("num_pitch_candidates", &num_pitch_candidates, "alpha grid per step");
  }
  bool IsValid(std::string* error) const;
  dynamics::ReferenceController::Options ToOptions() const;
};

/// "lo:hi,lo:hi,..." of a box given in SI, written in paper units; and back.
std::string AircraftBoxToPaperString(const Box& box_si);
/// @throws std::invalid_argument on a malformed text or a wrong number of entries.
Box AircraftBoxFromPaperString(const std::string& text);

}  // namespace vfa::experiments
