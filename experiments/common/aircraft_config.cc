#include "common/aircraft_config.h"

#include <sstream>
#include <stdexcept>
#include <vector>

#include "common/validates.h"
#include "vfa/dynamics/angles.h"

namespace vfa::experiments {
namespace {

using dynamics::DegreesToRadians;
using dynamics::RadiansToDegrees;
constexpr double kKmh = 1.0 / 3.6;  // m/s per km/h

}  // namespace

std::string AircraftBoxToPaperString(const Box& box_si) {
  const Eigen::VectorXd low = dynamics::AircraftStateToPaperUnits(box_si.lower);
  const Eigen::VectorXd high = dynamics::AircraftStateToPaperUnits(box_si.upper);
  std::ostringstream out;
  out.precision(12);
  for (Eigen::Index i = 0; i < low.size(); ++i) {
    out << (i > 0 ? "," : "") << low[i] << ":" << high[i];
  }
  return out.str();
}

Box AircraftBoxFromPaperString(const std::string& text) {
  std::vector<double> lows, highs;
  std::istringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    std::istringstream pair(item);
    double low = 0, high = 0;
    char colon = 0;
    pair >> low >> colon >> high;
    if (!pair || colon != ':' || !(pair >> std::ws).eof()) {
      throw std::invalid_argument("AircraftBoxFromPaperString(): malformed entry '" + item +
                                  "', expected lo:hi");
    }
    lows.push_back(low);
    highs.push_back(high);
  }
  if (lows.size() != static_cast<size_t>(dynamics::kAircraftStateSize)) {
    throw std::invalid_argument("AircraftBoxFromPaperString(): '" + text + "' has " +
                                std::to_string(lows.size()) + " entries, expected 5");
  }
  const Box box(dynamics::AircraftStateFromPaperUnits(Eigen::Map<Eigen::VectorXd>(lows.data(), 5)),
                dynamics::AircraftStateFromPaperUnits(Eigen::Map<Eigen::VectorXd>(highs.data(), 5)));
  std::string error;
  if (!box.IsValid(&error)) {
    throw std::invalid_argument("AircraftBoxFromPaperString(): '" + text + "': " + error);
  }
  return box;
}

AircraftConfig::AircraftConfig() : AircraftConfig(dynamics::AircraftDynamics::Options()) {}

AircraftConfig::AircraftConfig(const dynamics::AircraftDynamics::Options& o) {
  const dynamics::AircraftParameters& p = o.model.parameters;
  integrator = dynamics::ToString(o.integrator);
  air_density = p.air_density;
  drag_coefficient = p.drag_coefficient;
  gravity = p.gravity;
  drag_area = p.drag_area;
  wing_area = p.wing_area;
  mass = p.mass;
  max_thrust_kn = p.max_thrust * 1e-3;
  max_pitch_rate_deg = RadiansToDegrees(p.max_pitch_rate);
  time_step = p.time_step;
  lift_curve = o.model.lift_curve.ToString();
  lift_direction = dynamics::ToString(o.model.lift_direction);
  thrust_direction = dynamics::ToString(o.model.thrust_direction);
  force_pitch = dynamics::ToString(o.model.force_pitch);
  cvode_method = dynamics::ToString(o.cvode.method);
  cvode_rtol = o.cvode.relative_tolerance;
  cvode_atol = o.cvode.absolute_tolerance;
  cvode_max_steps = static_cast<int>(o.cvode.max_internal_steps);
  euler_inverse_tolerance = o.euler_inverse.speed_tolerance;
  euler_inverse_max_iterations = o.euler_inverse.max_iterations;
  euler_inverse_verify_tolerance = o.euler_inverse.verify_tolerance;
}

bool AircraftConfig::IsValid(std::string* error) const {
  return Validates([this] { ToOptions(); }, error);
}

dynamics::AircraftDynamics::Options AircraftConfig::ToOptions() const {
  dynamics::AircraftDynamics::Options o;
  auto parse = [](const std::string& name, auto* value, const char* key, const char* expected) {
    if (!dynamics::FromString(name, value)) {
      throw std::invalid_argument(std::string("aircraft.") + key + " is '" + name +
                                  "', expected " + expected);
    }
  };
  parse(integrator, &o.integrator, "integrator", "euler or cvode");
  parse(lift_direction, &o.model.lift_direction, "lift_direction",
        "fuselage-normal or velocity-normal");
  parse(thrust_direction, &o.model.thrust_direction, "thrust_direction",
        "fuselage-axis or horizontal");
  parse(force_pitch, &o.model.force_pitch, "force_pitch", "next or current");
  parse(cvode_method, &o.cvode.method, "cvode_method", "bdf or adams");
  dynamics::AircraftParameters& p = o.model.parameters;
  p.air_density = air_density;
  p.drag_coefficient = drag_coefficient;
  p.gravity = gravity;
  p.drag_area = drag_area;
  p.wing_area = wing_area;
  p.mass = mass;
  p.max_thrust = max_thrust_kn * 1e3;
  p.max_pitch_rate = DegreesToRadians(max_pitch_rate_deg);
  p.time_step = time_step;
  o.model.lift_curve = dynamics::LiftCurve::FromString(lift_curve);
  o.cvode.relative_tolerance = cvode_rtol;
  o.cvode.absolute_tolerance = cvode_atol;
  o.cvode.max_internal_steps = cvode_max_steps;
  o.euler_inverse.speed_tolerance = euler_inverse_tolerance;
  o.euler_inverse.max_iterations = euler_inverse_max_iterations;
  o.euler_inverse.verify_tolerance = euler_inverse_verify_tolerance;
  std::string error;
  if (!o.IsValid(&error)) throw std::invalid_argument("aircraft: " + error);
  return o;
}

AutolandTaskConfig::AutolandTaskConfig() {
  const dynamics::AutolandTask::Options o;
  start_region = AircraftBoxToPaperString(o.start_region);
  target_region = AircraftBoxToPaperString(o.target_region);
  state_box = AircraftBoxToPaperString(o.state_box);
  max_steps = o.max_steps;
}

bool AutolandTaskConfig::IsValid(std::string* error) const {
  return Validates([this] { ToOptions(); }, error);
}

dynamics::AutolandTask::Options AutolandTaskConfig::ToOptions() const {
  dynamics::AutolandTask::Options o;
  o.start_region = AircraftBoxFromPaperString(start_region);
  o.target_region = AircraftBoxFromPaperString(target_region);
  o.state_box = AircraftBoxFromPaperString(state_box);
  o.max_steps = max_steps;
  std::string error;
  if (!o.IsValid(&error)) throw std::invalid_argument("task: " + error);
  return o;
}

ReferenceControllerConfig::ReferenceControllerConfig() {
  const dynamics::ReferenceController::Options o;
  aim_distance_km = o.aim_distance * 1e-3;
  touchdown_speed_kmh = o.touchdown_speed / kKmh;
  speed_gain = o.speed_gain;
  max_speed_kmh = o.max_speed / kKmh;
  max_sink_rate_kmh = o.max_sink_rate / kKmh;
  flare_time_constant = o.flare_time_constant;
  final_sink_rate_kmh = o.final_sink_rate / kKmh;
  horizontal_time_constant = o.horizontal_time_constant;
  vertical_time_constant = o.vertical_time_constant;
  vertical_weight = o.vertical_weight;
  overspeed_scale_kmh = o.overspeed_scale / kKmh;
  min_alpha_deg = RadiansToDegrees(o.min_alpha);
  max_alpha_deg = RadiansToDegrees(o.max_alpha);
  num_pitch_candidates = o.num_pitch_candidates;
}

bool ReferenceControllerConfig::IsValid(std::string* error) const {
  std::string detail;
  if (ToOptions().IsValid(&detail)) return true;
  if (error != nullptr) *error = "reference: " + detail;
  return false;
}

dynamics::ReferenceController::Options ReferenceControllerConfig::ToOptions() const {
  dynamics::ReferenceController::Options o;
  o.aim_distance = aim_distance_km * 1e3;
  o.touchdown_speed = touchdown_speed_kmh * kKmh;
  o.speed_gain = speed_gain;
  o.max_speed = max_speed_kmh * kKmh;
  o.max_sink_rate = max_sink_rate_kmh * kKmh;
  o.flare_time_constant = flare_time_constant;
  o.final_sink_rate = final_sink_rate_kmh * kKmh;
  o.horizontal_time_constant = horizontal_time_constant;
  o.vertical_time_constant = vertical_time_constant;
  o.vertical_weight = vertical_weight;
  o.overspeed_scale = overspeed_scale_kmh * kKmh;
  o.min_alpha = DegreesToRadians(min_alpha_deg);
  o.max_alpha = DegreesToRadians(max_alpha_deg);
  o.num_pitch_candidates = num_pitch_candidates;
  return o;
}

}  // namespace vfa::experiments
