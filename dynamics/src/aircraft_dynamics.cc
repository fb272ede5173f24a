#include "vfa/dynamics/aircraft_dynamics.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

#include "vfa/assert.h"

namespace vfa::dynamics {

// The continuous-time model CVODE integrates: x = (d_x, d_h, V_x, V_h), u = (alpha, p) held over
// the step. d(d_x)/dt = -V_x (d_x shrinks towards the strip), d(d_h)/dt = V_h, dV/dt = F / m.
class AircraftDynamics::Ode final : public ContinuousDynamics {
 public:
  explicit Ode(const AircraftModel* model) : model_(model) {}
  int state_size() const override { return 4; }
  int input_size() const override { return 2; }
  bool CalcDerivatives(CRef x, CRef u, Eigen::Ref<Eigen::VectorXd> derivatives) const override {
    double a_x = 0.0;
    double a_h = 0.0;
    model_->Acceleration(u[0], u[1], x[2], x[3], &a_x, &a_h);
    derivatives << -x[2], x[3], a_x, a_h;
    return derivatives.allFinite();
  }

 private:
  const AircraftModel* model_;
};

std::string ToString(AircraftIntegrator value) {
  return value == AircraftIntegrator::kEuler ? "euler" : "cvode";
}

bool FromString(std::string_view name, AircraftIntegrator* value) {
  if (name == "euler") {
    *value = AircraftIntegrator::kEuler;
  } else if (name == "cvode") {
    *value = AircraftIntegrator::kCvode;
  } else {
    return false;
  }
  return true;
}

bool AircraftDynamics::EulerInverseOptions::IsValid(std::string* error) const {
  std::ostringstream out;
  if (!(speed_tolerance > 0 && speed_tolerance < 1)) {
    out << "speed_tolerance is " << speed_tolerance << ", expected in (0, 1)";
  } else if (max_iterations < 1) {
    out << "max_iterations is " << max_iterations << ", expected >= 1";
  } else if (!(max_predecessor_speed > 0 && std::isfinite(max_predecessor_speed))) {
    out << "max_predecessor_speed is " << max_predecessor_speed << ", expected finite and > 0";
  } else if (!(verify_tolerance > 0 && verify_tolerance < 1)) {
    out << "verify_tolerance is " << verify_tolerance << ", expected in (0, 1)";
  } else {
    return true;
  }
  if (error != nullptr) *error = out.str();
  return false;
}

bool AircraftDynamics::Options::IsValid(std::string* error) const {
  std::string detail;
  if (!model.IsValid(&detail)) {
    if (error != nullptr) *error = "model: " + detail;
    return false;
  }
  if (!euler_inverse.IsValid(&detail)) {
    if (error != nullptr) *error = "euler_inverse: " + detail;
    return false;
  }
  if (!cvode.IsValid(&detail)) {
    if (error != nullptr) *error = "cvode: " + detail;
    return false;
  }
  return true;
}

namespace {
AircraftModel::Options CheckedModelOptions(const AircraftDynamics::Options& options) {
  std::string error;
  VFA_THROW_UNLESS(options.IsValid(&error),
                   "AircraftDynamics::AircraftDynamics(): invalid options: " << error);
  return options.model;
}
}  // namespace

AircraftDynamics::AircraftDynamics() : AircraftDynamics(Options()) {}

AircraftDynamics::AircraftDynamics(Options options)
    : Dynamics(kAircraftStateSize, kAircraftActionSize, options.model.parameters.time_step,
               AircraftModel(CheckedModelOptions(options)).ActionBounds()),
      options_(std::move(options)),
      model_(options_.model),
      ode_(std::make_unique<Ode>(&model_)) {
  if (options_.integrator == AircraftIntegrator::kCvode) {
    cvode_ = std::make_unique<CvodeIntegrator>(ode_->state_size(), options_.cvode);
  }
}

AircraftDynamics::AircraftDynamics(const AircraftDynamics& other) : AircraftDynamics(other.options_) {}

AircraftDynamics::~AircraftDynamics() = default;

std::unique_ptr<Dynamics> AircraftDynamics::Clone() const {
  return std::make_unique<AircraftDynamics>(*this);
}

void AircraftDynamics::DoStep(CRef state, CRef action, Eigen::VectorXd* next_state) const {
  const StepStatus status = DoTryStep(state, action, next_state);
  if (!status.ok) {
    next_state->setConstant(kAircraftStateSize, std::numeric_limits<double>::quiet_NaN());
  }
}

StepStatus AircraftDynamics::DoTryStep(CRef state, CRef action, Eigen::VectorXd* next_state) const {
  if (options_.integrator == AircraftIntegrator::kEuler) {
    EulerStep(state, action, next_state);
    if (!next_state->allFinite()) return {false, "the Euler step overflowed"};
    return {true, ""};
  }
  return CvodeStep(state, action, time_step(), next_state);
}

StepBackResult AircraftDynamics::DoStepBack(CRef next_state, CRef action,
                                            Eigen::VectorXd* state) const {
  if (options_.integrator == AircraftIntegrator::kEuler) {
    return EulerStepBack(next_state, action, state);
  }
  return CvodeStep(next_state, action, -time_step(), state);
}

void AircraftDynamics::EulerStep(CRef state, CRef action, Eigen::VectorXd* next_state) const {
  const double dt = time_step();
  const double alpha_next = state[kAlpha] + action[kPitchRate];
  double a_x = 0.0;
  double a_h = 0.0;
  model_.Acceleration(model_.ForcePitchOf(state[kAlpha], alpha_next), action[kThrust],
                      state[kVx], state[kVh], &a_x, &a_h);
  const double v_x = state[kVx] + a_x * dt;  // eq. 16
  const double v_h = state[kVh] + a_h * dt;
  next_state->resize(kAircraftStateSize);
  // eq. 17 with the new velocity; d_x decreases as the aircraft flies towards the strip.
  (*next_state) << state[kDx] - v_x * dt, state[kDh] + v_h * dt, alpha_next, v_x, v_h;
}

// With k = dt / m, c = k rho c_w A / 2 and q = k rho c_a A_F / 2, eq. 16 reads
//   V1 = V0 + k p t + (0, -g dt) + q |V0|^2 n - c |V0| V0
// with t the thrust direction. Let b = V1 - k p t + (0, g dt) and s = |V0|. Then
// - fuselage-normal lift (n fixed):  (1 - c s) V0 = b - q s^2 n, so
//   f(s) = (c^2 - q^2) s^4 - 2 c s^3 + (1 + 2 q b.n) s^2 - |b|^2 = 0,  V0 = (b - q s^2 n) / (1 - c s);
// - velocity-normal lift (q |V0|^2 n = q s J V0, J (x, h) = (-h, x)):  ((1 - c s) I + q s J) V0 = b,
//   f(s) = (c^2 + q^2) s^4 - 2 c s^3 + s^2 - |b|^2 = 0,  V0 = ((1 - c s) b - q s J b) / ((1 - c s)^2 + q^2 s^2).
// f(0) = -|b|^2 <= 0, and f'(s) = s (4 a4 s^2 + 3 a3 s + 2 a2) splits [0, s_max] into at most three
// monotone pieces; each sign change on a piece brackets exactly one root.
StepBackResult AircraftDynamics::EulerStepBack(CRef next_state, CRef action,
                                               Eigen::VectorXd* state) const {
  const AircraftParameters& p = model_.parameters();
  const EulerInverseOptions& inverse = options_.euler_inverse;
  const double dt = time_step();
  const double alpha_next = next_state[kAlpha];
  const double alpha_now = alpha_next - action[kPitchRate];  // eq. 18 backwards
  const double alpha = model_.ForcePitchOf(alpha_now, alpha_next);
  const double thrust = action[kThrust];
  const double k = dt / p.mass;
  const double c = k * 0.5 * p.air_density * p.drag_coefficient * p.drag_area;
  const double q = k * 0.5 * p.air_density * model_.options().lift_curve.Evaluate(alpha) * p.wing_area;
  const bool fuselage_lift = model_.options().lift_direction == LiftDirection::kFuselageNormal;
  double thrust_x = thrust;
  double thrust_h = 0.0;
  if (model_.options().thrust_direction == ThrustDirection::kFuselageAxis) {
    thrust_x = thrust * std::cos(alpha);
    thrust_h = thrust * std::sin(alpha);
  }
  const double b_x = next_state[kVx] - k * thrust_x;
  const double b_h = next_state[kVh] - k * thrust_h + p.gravity * dt;
  const double n_x = -std::sin(alpha);
  const double n_h = std::cos(alpha);
  const double b_squared = b_x * b_x + b_h * b_h;
  const double a4 = fuselage_lift ? c * c - q * q : c * c + q * q;
  const double a3 = -2.0 * c;
  const double a2 = fuselage_lift ? 1.0 + 2.0 * q * (b_x * n_x + b_h * n_h) : 1.0;
  auto f = [&](double s) { return (((a4 * s + a3) * s + a2) * s * s) - b_squared; };
  auto df = [&](double s) { return ((4.0 * a4 * s + 3.0 * a3) * s + 2.0 * a2) * s; };

  // The search interval: s < 1 / c keeps 1 - c s > 0 (drag cannot reverse the velocity in a step).
  double s_max = inverse.max_predecessor_speed;
  if (c > 0) s_max = std::min(s_max, (1.0 - 1e-12) / c);
  std::array<double, 4> breaks{0.0, s_max, s_max, s_max};
  int num_breaks = 1;
  {
    const double qa = 4.0 * a4;
    const double qb = 3.0 * a3;
    const double qc = 2.0 * a2;
    std::array<double, 2> roots{-1.0, -1.0};
    if (qa == 0.0) {
      if (qb != 0.0) roots[0] = -qc / qb;
    } else {
      const double discriminant = qb * qb - 4.0 * qa * qc;
      if (discriminant >= 0.0) {
        const double half = -0.5 * (qb + std::copysign(std::sqrt(discriminant), qb));
        roots[0] = half / qa;
        if (half != 0.0) roots[1] = qc / half;
      }
    }
    std::sort(roots.begin(), roots.end());
    for (double r : roots) {
      if (r > 0.0 && r < s_max) breaks[num_breaks++] = r;
    }
    breaks[num_breaks++] = s_max;
  }

  auto predecessor_velocity = [&](double s, double* v_x, double* v_h) {
    const double a = 1.0 - c * s;
    if (fuselage_lift) {
      *v_x = (b_x - q * s * s * n_x) / a;
      *v_h = (b_h - q * s * s * n_h) / a;
    } else {
      const double beta = q * s;
      const double denominator = a * a + beta * beta;
      *v_x = (a * b_x + beta * b_h) / denominator;   // (a b - beta J b), J b = (-b_h, b_x)
      *v_h = (a * b_h - beta * b_x) / denominator;
    }
  };

  std::string failure = "no predecessor: the speed equation has no root in [0, " +
                        std::to_string(s_max) + "] m/s";
  double low_value = f(breaks[0]);
  for (int piece = 0; piece + 1 < num_breaks; ++piece) {
    double low = breaks[piece];
    double high = breaks[piece + 1];
    const double high_value = f(high);
    const double piece_low_value = low_value;
    low_value = high_value;
    // A piece without a sign change holds no root (an exact zero at either end is one).
    if (piece_low_value != 0.0 && high_value != 0.0 &&
        (piece_low_value > 0.0) == (high_value > 0.0)) {
      continue;
    }
    // Bracketed Newton: start from the secant point, fall back to bisection off the bracket.
    double f_low = piece_low_value;
    double s = piece_low_value == 0.0 ? low
               : high_value == 0.0   ? high
                                     : low - f_low * (high - low) / (high_value - f_low);
    bool converged = piece_low_value == 0.0 || high_value == 0.0;
    for (int iteration = 0; iteration < inverse.max_iterations && !converged; ++iteration) {
      const double value = f(s);
      if (value == 0.0) break;
      if ((value > 0.0) == (f_low > 0.0)) {
        low = s;
        f_low = value;
      } else {
        high = s;
      }
      const double slope = df(s);
      double next = slope != 0.0 ? s - value / slope : low - 1.0;
      if (!(next > low && next < high)) next = 0.5 * (low + high);
      converged = std::abs(next - s) <= inverse.speed_tolerance * std::max(1.0, s);
      s = next;
    }
    if (!converged && f(s) != 0.0) {
      failure = "Newton did not converge in " + std::to_string(inverse.max_iterations) +
                " iterations";
      continue;
    }
    double v_x = 0.0;
    double v_h = 0.0;
    predecessor_velocity(s, &v_x, &v_h);
    // Verify with the forward step (guards double roots and round-off).
    double a_x = 0.0;
    double a_h = 0.0;
    model_.Acceleration(alpha, thrust, v_x, v_h, &a_x, &a_h);
    const double error = std::hypot(v_x + a_x * dt - next_state[kVx], v_h + a_h * dt - next_state[kVh]);
    const double scale = std::max(1.0, std::hypot(next_state[kVx], next_state[kVh]));
    if (!(error <= inverse.verify_tolerance * scale)) {
      failure = "no predecessor: the root s = " + std::to_string(s) +
                " m/s does not reproduce the velocity (error " + std::to_string(error) + " m/s)";
      continue;
    }
    state->resize(kAircraftStateSize);
    (*state) << next_state[kDx] + next_state[kVx] * dt, next_state[kDh] - next_state[kVh] * dt,
        alpha_now, v_x, v_h;
    return {true, ""};
  }
  return {false, failure};
}

StepStatus AircraftDynamics::CvodeStep(CRef state, CRef action, double duration,
                                       Eigen::VectorXd* out) const {
  // Forwards the pitch jumps to alpha_{t+1} at the start of the step; backwards from alpha_{t+1}.
  const double alpha_given = state[kAlpha];
  const double alpha_other = duration > 0 ? alpha_given + action[kPitchRate]
                                          : alpha_given - action[kPitchRate];
  const double alpha_now = duration > 0 ? alpha_given : alpha_other;
  const double alpha_next = duration > 0 ? alpha_other : alpha_given;
  Eigen::VectorXd x(4);
  x << state[kDx], state[kDh], state[kVx], state[kVh];
  Eigen::VectorXd input(2);
  input << model_.ForcePitchOf(alpha_now, alpha_next), action[kThrust];
  VFA_DEMAND(cvode_ != nullptr);
  const StepStatus status = cvode_->Integrate(*ode_, input, duration, &x);
  out->resize(kAircraftStateSize);
  if (!status.ok) {
    out->setConstant(std::numeric_limits<double>::quiet_NaN());
    return status;
  }
  (*out) << x[0], x[1], alpha_other, x[2], x[3];
  return {true, ""};
}

std::unique_ptr<AircraftDynamics> MakeAircraftDynamics(std::string_view integrator_name) {
  AircraftDynamics::Options options;
  VFA_THROW_UNLESS(FromString(integrator_name, &options.integrator),
                   "MakeAircraftDynamics(): unknown integrator '"
                       << integrator_name << "', expected euler or cvode");
  return std::make_unique<AircraftDynamics>(std::move(options));
}

}  // namespace vfa::dynamics
