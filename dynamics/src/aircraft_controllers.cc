#include "vfa/dynamics/aircraft_controllers.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

#include "vfa/assert.h"

namespace vfa::dynamics {

AircraftController::AircraftController(Box action_bounds)
    : action_bounds_(std::move(action_bounds)) {
  std::string error;
  VFA_THROW_UNLESS(action_bounds_.IsValid(&error) && action_bounds_.dim() == kAircraftActionSize,
                   "AircraftController::AircraftController(): invalid action bounds " << error);
}

void AircraftController::Act(CRef state, std::mt19937_64* rng, Eigen::VectorXd* action) {
  VFA_THROW_UNLESS(action != nullptr && rng != nullptr,
                   "AircraftController::Act(): action or rng is null");
  VFA_THROW_UNLESS(state.size() == kAircraftStateSize, "AircraftController::Act(): state has size "
                                                           << state.size() << ", expected "
                                                           << kAircraftStateSize);
  VFA_THROW_UNLESS(state.allFinite(), "AircraftController::Act(): state is not finite");
  action->resize(kAircraftActionSize);
  DoAct(state, rng, action);
  *action = action_bounds_.Clamp(*action);
}

bool ReferenceController::Options::IsValid(std::string* error) const {
  std::ostringstream out;
  if (!(touchdown_speed > 0 && max_speed >= touchdown_speed)) {
    out << "expected 0 < touchdown_speed <= max_speed";
  } else if (!(speed_gain >= 0 && max_sink_rate > 0 && flare_time_constant > 0 &&
               final_sink_rate > 0 && horizontal_time_constant > 0 && overspeed_scale > 0 &&
               vertical_time_constant > 0 && vertical_weight > 0)) {
    out << "gains, rates and time constants must be > 0";
  } else if (!(min_alpha < max_alpha) || num_pitch_candidates < 2) {
    out << "expected min_alpha < max_alpha and num_pitch_candidates >= 2";
  } else {
    return true;
  }
  if (error != nullptr) *error = out.str();
  return false;
}

ReferenceController::ReferenceController(AircraftModel model)
    : ReferenceController(std::move(model), Options()) {}

ReferenceController::ReferenceController(AircraftModel model, Options options)
    : AircraftController(model.ActionBounds()), model_(std::move(model)), options_(options) {
  std::string error;
  VFA_THROW_UNLESS(options_.IsValid(&error),
                   "ReferenceController::ReferenceController(): invalid options: " << error);
}

std::unique_ptr<AircraftController> ReferenceController::Clone() const {
  return std::make_unique<ReferenceController>(*this);
}

void ReferenceController::DoAct(CRef state, std::mt19937_64* /*rng*/, Eigen::VectorXd* action) {
  const Options& o = options_;
  const double d_x = state[kDx];
  const double d_h = std::max(state[kDh], 0.0);
  const double v_x = state[kVx];
  const double v_h = state[kVh];
  // Desired velocity: the speed schedule, the glide towards the aim point, the flare.
  const double to_aim = d_x - o.aim_distance;
  double v_x_wanted = o.touchdown_speed + o.speed_gain * std::max(to_aim, 0.0);
  // A steep path needs a slow approach: at most max_sink_rate / slope.
  if (to_aim > 1.0 && d_h > 0.0) v_x_wanted = std::min(v_x_wanted, o.max_sink_rate * to_aim / d_h);
  v_x_wanted = std::clamp(v_x_wanted, o.touchdown_speed, o.max_speed);
  double v_h_glide = -o.max_sink_rate;
  if (to_aim > 1.0) v_h_glide = std::max(-o.max_sink_rate, -std::max(v_x, 1.0) * d_h / to_aim);
  const double v_h_flare = -(o.final_sink_rate + d_h / o.flare_time_constant);
  const double v_h_wanted = std::min(0.0, std::max(v_h_glide, v_h_flare));
  const double a_x_wanted = (v_x_wanted - v_x) / o.horizontal_time_constant;
  const double a_h_wanted = (v_h_wanted - v_h) / o.vertical_time_constant;

  // Allocation: for each candidate alpha_{t+1}, the best thrust in closed form.
  const AircraftParameters& p = model_.parameters();
  const double alpha_low = std::max(o.min_alpha, state[kAlpha] - p.max_pitch_rate);
  const double alpha_high = std::min(o.max_alpha, state[kAlpha] + p.max_pitch_rate);
  double best_cost = std::numeric_limits<double>::infinity();
  double best_alpha = std::clamp(state[kAlpha], alpha_low, alpha_high);
  double best_thrust = 0.0;
  for (int i = 0; i < o.num_pitch_candidates; ++i) {
    // If the pitch range lies outside the reachable interval, steer towards it.
    const double alpha = alpha_low <= alpha_high
                             ? alpha_low + (alpha_high - alpha_low) * i / (o.num_pitch_candidates - 1)
                             : std::clamp(o.min_alpha, state[kAlpha] - p.max_pitch_rate,
                                          state[kAlpha] + p.max_pitch_rate);
    const double force_alpha = model_.ForcePitchOf(state[kAlpha], alpha);
    double a0_x = 0.0;
    double a0_h = 0.0;
    double a1_x = 0.0;
    double a1_h = 0.0;
    model_.Acceleration(force_alpha, 0.0, v_x, v_h, &a0_x, &a0_h);
    model_.Acceleration(force_alpha, p.max_thrust, v_x, v_h, &a1_x, &a1_h);
    const double t_x = a1_x - a0_x;  // acceleration at full thrust minus at none
    const double t_h = a1_h - a0_h;
    const double e_x = a_x_wanted - a0_x;
    const double e_h = a_h_wanted - a0_h;
    // When much too fast, braking (pulling up, which dissipates energy through the lift)
    // matters more than holding the sink rate.
    const double w =
        o.vertical_weight * std::clamp(1.0 - (v_x - v_x_wanted) / o.overspeed_scale, 0.05, 1.0);
    const double fraction =
        std::clamp((t_x * e_x + w * t_h * e_h) / (t_x * t_x + w * t_h * t_h), 0.0, 1.0);
    const double r_x = e_x - fraction * t_x;
    const double r_h = e_h - fraction * t_h;
    const double cost = r_x * r_x + w * r_h * r_h;
    if (cost < best_cost) {
      best_cost = cost;
      best_alpha = alpha;
      best_thrust = fraction * p.max_thrust;
    }
  }
  (*action)[kThrust] = best_thrust;
  (*action)[kPitchRate] = best_alpha - state[kAlpha];
}

RandomController::RandomController(Box bounds)
    : AircraftController(std::move(bounds)) {}

std::unique_ptr<AircraftController> RandomController::Clone() const {
  return std::make_unique<RandomController>(*this);
}

void RandomController::DoAct(CRef /*state*/, std::mt19937_64* rng, Eigen::VectorXd* action) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const Box& bounds = action_bounds();
  for (int i = 0; i < kAircraftActionSize; ++i) {
    (*action)[i] = bounds.lower[i] + (bounds.upper[i] - bounds.lower[i]) * unit(*rng);
  }
}

ConstantController::ConstantController(Box bounds, Eigen::VectorXd action)
    : AircraftController(std::move(bounds)), action_(std::move(action)) {
  VFA_THROW_UNLESS(action_.size() == kAircraftActionSize && action_.allFinite() &&
                       action_bounds().Contains(action_),
                   "ConstantController::ConstantController(): the action must be finite, of "
                   "size 2 and inside the action bounds");
}

std::unique_ptr<AircraftController> ConstantController::Clone() const {
  return std::make_unique<ConstantController>(*this);
}

void ConstantController::DoAct(CRef /*state*/, std::mt19937_64* /*rng*/, Eigen::VectorXd* action) {
  *action = action_;
}

std::unique_ptr<AircraftController> MakeAircraftController(
    std::string_view name, const AircraftModel& model, CRef constant_action,
    const ReferenceController::Options& reference_options) {
  if (name == "reference") return std::make_unique<ReferenceController>(model, reference_options);
  if (name == "random") return std::make_unique<RandomController>(model.ActionBounds());
  if (name == "constant") {
    return std::make_unique<ConstantController>(model.ActionBounds(), constant_action);
  }
  VFA_THROW_UNLESS(false, "MakeAircraftController(): unknown controller '"
                              << name << "', expected reference, random or constant");
  return nullptr;
}

}  // namespace vfa::dynamics
