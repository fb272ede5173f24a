#include "vfa/dynamics/aircraft_model.h"

#include <cmath>
#include <sstream>
#include <utility>

#include "vfa/assert.h"

namespace vfa::dynamics {

bool AircraftParameters::IsValid(std::string* error) const {
  std::ostringstream out;
  auto positive = [&out](double value, const char* name) {
    if (value > 0 && std::isfinite(value)) return true;
    out << name << " is " << value << ", expected finite and > 0";
    return false;
  };
  auto non_negative = [&out](double value, const char* name) {
    if (value >= 0 && std::isfinite(value)) return true;
    out << name << " is " << value << ", expected finite and >= 0";
    return false;
  };
  if (positive(air_density, "air_density") && non_negative(drag_coefficient, "drag_coefficient") &&
      non_negative(gravity, "gravity") && positive(drag_area, "drag_area") &&
      positive(wing_area, "wing_area") && positive(mass, "mass") &&
      positive(max_thrust, "max_thrust") && positive(max_pitch_rate, "max_pitch_rate") &&
      positive(time_step, "time_step")) {
    return true;
  }
  if (error != nullptr) *error = out.str();
  return false;
}

bool AircraftModel::Options::IsValid(std::string* error) const {
  return parameters.IsValid(error);  // The lift curve validates itself on construction.
}

AircraftModel::AircraftModel() : AircraftModel(Options()) {}

AircraftModel::AircraftModel(Options options) : options_(std::move(options)) {
  std::string error;
  VFA_THROW_UNLESS(options_.IsValid(&error),
                   "AircraftModel::AircraftModel(): invalid options: " << error);
}

void AircraftModel::Acceleration(double alpha, double thrust, double v_x, double v_h, double* a_x,
                                 double* a_h) const {
  const AircraftParameters& p = options_.parameters;
  const double speed_squared = v_x * v_x + v_h * v_h;
  const double speed = std::sqrt(speed_squared);
  const double cos_alpha = std::cos(alpha);
  const double sin_alpha = std::sin(alpha);
  // Lift 1/2 rho c_a A_F |V|^2 (eq. 14) times its unit direction.
  const double lift_factor = 0.5 * p.air_density * options_.lift_curve.Evaluate(alpha) * p.wing_area;
  double lift_x = 0.0;
  double lift_h = 0.0;
  if (options_.lift_direction == LiftDirection::kFuselageNormal) {
    lift_x = -lift_factor * speed_squared * sin_alpha;
    lift_h = lift_factor * speed_squared * cos_alpha;
  } else {  // |V|^2 * (-V_h, V_x) / |V|
    lift_x = -lift_factor * speed * v_h;
    lift_h = lift_factor * speed * v_x;
  }
  double thrust_x = thrust;
  double thrust_h = 0.0;
  if (options_.thrust_direction == ThrustDirection::kFuselageAxis) {
    thrust_x = thrust * cos_alpha;
    thrust_h = thrust * sin_alpha;
  }
  // Drag -1/2 rho c_w A |V| V (eq. 15, opposite to the velocity).
  const double drag_factor = 0.5 * p.air_density * p.drag_coefficient * p.drag_area * speed;
  *a_x = (thrust_x + lift_x - drag_factor * v_x) / p.mass;
  *a_h = (thrust_h + lift_h - drag_factor * v_h) / p.mass - p.gravity;
}

Box AircraftModel::ActionBounds() const {
  const AircraftParameters& p = options_.parameters;
  // Dynamic-size vectors: GCC 12 warns falsely on Vector2d -> VectorXd copies under AVX-512.
  Eigen::VectorXd lower(kAircraftActionSize);
  Eigen::VectorXd upper(kAircraftActionSize);
  lower << 0.0, -p.max_pitch_rate;
  upper << p.max_thrust, p.max_pitch_rate;
  return Box(lower, upper);
}

namespace {
Eigen::VectorXd Scale(CRef x, const Eigen::VectorXd& factors, const char* method) {
  VFA_THROW_UNLESS(x.size() == factors.size(), method << ": size " << x.size() << ", expected "
                                                      << factors.size());
  return x.cwiseProduct(factors);
}
Eigen::VectorXd StateFactors() {
  Eigen::VectorXd f(kAircraftStateSize);
  f << 1e-3, 1e-3, RadiansToDegrees(1.0), 3.6, 3.6;
  return f;
}
Eigen::VectorXd ActionFactors() {
  Eigen::VectorXd f(kAircraftActionSize);
  f << 1e-3, RadiansToDegrees(1.0);
  return f;
}
}  // namespace

Eigen::VectorXd AircraftStateToPaperUnits(CRef state_si) {
  return Scale(state_si, StateFactors(), "AircraftStateToPaperUnits()");
}
Eigen::VectorXd AircraftStateFromPaperUnits(CRef state_paper) {
  return Scale(state_paper, StateFactors().cwiseInverse(), "AircraftStateFromPaperUnits()");
}
Eigen::VectorXd AircraftActionToPaperUnits(CRef action_si) {
  return Scale(action_si, ActionFactors(), "AircraftActionToPaperUnits()");
}
Eigen::VectorXd AircraftActionFromPaperUnits(CRef action_paper) {
  return Scale(action_paper, ActionFactors().cwiseInverse(), "AircraftActionFromPaperUnits()");
}

std::string ToString(LiftDirection value) {
  return value == LiftDirection::kFuselageNormal ? "fuselage-normal" : "velocity-normal";
}
std::string ToString(ThrustDirection value) {
  return value == ThrustDirection::kFuselageAxis ? "fuselage-axis" : "horizontal";
}
std::string ToString(ForcePitch value) { return value == ForcePitch::kNext ? "next" : "current"; }

bool FromString(std::string_view name, LiftDirection* value) {
  if (name == "fuselage-normal") { *value = LiftDirection::kFuselageNormal; return true; }
  if (name == "velocity-normal") { *value = LiftDirection::kVelocityNormal; return true; }
  return false;
}
bool FromString(std::string_view name, ThrustDirection* value) {
  if (name == "fuselage-axis") { *value = ThrustDirection::kFuselageAxis; return true; }
  if (name == "horizontal") { *value = ThrustDirection::kHorizontal; return true; }
  return false;
}
bool FromString(std::string_view name, ForcePitch* value) {
  if (name == "next") { *value = ForcePitch::kNext; return true; }
  if (name == "current") { *value = ForcePitch::kCurrent; return true; }
  return false;
}

}  // namespace vfa::dynamics
