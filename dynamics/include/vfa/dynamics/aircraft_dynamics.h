#pragma once

#include <memory>
#include <string>
#include <string_view>

#include <Eigen/Core>

#include "vfa/dynamics/aircraft_model.h"
#include "vfa/dynamics/cvode_integrator.h"
#include "vfa/dynamics.h"

namespace vfa::dynamics {

/// How a 1 s aircraft step is integrated.
enum class AircraftIntegrator {
  kEuler,  ///< The paper's step (eq. 16-17): V+ = V + F(V) dt / m, position+ = position + V+ dt.
  kCvode,  ///< The same forces as an ODE over the step (alpha, p held), SUNDIALS CVODE.
};
std::string ToString(AircraftIntegrator value);  ///< "euler" | "cvode"
bool FromString(std::string_view name, AircraftIntegrator* value);

/// The autoland aircraft (paper section 4.2, appendix A) as a Dynamics: state
/// <d_x, d_h, alpha, V_x, V_h> and action <p, r> in SI units (aircraft_model.h), time step 1 s.
/// alpha_{t+1} = alpha_t + r_t (eq. 18); the forces of the step use alpha_{t+1} (or alpha_t, an
/// option) and V_t. Both integrators have an exact inverse (StepBack):
/// - euler: the implicit equation for V_t reduces to a quartic in s = |V_t|, solved for its
///   smallest root in [0, max_predecessor_speed] by Newton's method safeguarded by a bracket on
///   each monotone piece of the quartic. When the quartic has no root there, (next state, action)
///   has no predecessor: StepBack returns !ok with a message (a normal outcome).
/// - cvode: the ODE integrated backwards in time over the step.
///
/// With the cvode integrator the object owns CVODE memory, so it is NOT thread-safe: Clone() one
/// per thread. With euler it is thread-safe.
class AircraftDynamics final : public Dynamics {
 public:
  struct EulerInverseOptions {
    /// Newton stops when a step changes s = |V_t| by less than this times max(1, s) [-]. Far
    /// below the 1e-9 relative accuracy the round-trip test asks for.
    double speed_tolerance = 1e-14;
    /// Newton/bisection iterations per monotone piece. Bisection alone reaches 1e-14 of the
    /// 1e4 m/s search interval in about 60.
    int max_iterations = 100;
    /// Upper end of the speed search [m/s]. Predecessors faster than this are not reported
    /// (the state box allows |V| <= about 500 m/s).
    double max_predecessor_speed = 1e4;
    /// A root is accepted only if the forward Euler step from it reproduces the next velocity to
    /// this relative accuracy [-] (guards against double roots and round-off).
    double verify_tolerance = 1e-9;

    bool IsValid(std::string* error) const;
  };

  struct Options {
    AircraftModel::Options model;
    AircraftIntegrator integrator = AircraftIntegrator::kEuler;
    EulerInverseOptions euler_inverse;
    CvodeIntegrator::Options cvode;

    bool IsValid(std::string* error) const;
  };

  /// @throws std::invalid_argument unless options.IsValid().
  explicit AircraftDynamics(Options options);
  AircraftDynamics();  ///< Default model, euler.
  AircraftDynamics(const AircraftDynamics& other);
  ~AircraftDynamics() override;

  const Options& options() const { return options_; }
  const AircraftModel& model() const { return model_; }

  std::unique_ptr<Dynamics> Clone() const override;

 private:
  void DoStep(CRef state, CRef action, Eigen::VectorXd* next_state) const override;
  StepStatus DoTryStep(CRef state, CRef action, Eigen::VectorXd* next_state) const override;
  bool DoCanStepBack() const override { return true; }
  StepBackResult DoStepBack(CRef next_state, CRef action, Eigen::VectorXd* state) const override;

  void EulerStep(CRef state, CRef action, Eigen::VectorXd* next_state) const;
  StepBackResult EulerStepBack(CRef next_state, CRef action, Eigen::VectorXd* state) const;
  StepStatus CvodeStep(CRef state, CRef action, double duration, Eigen::VectorXd* out) const;

  Options options_;
  AircraftModel model_;
  class Ode;
  std::unique_ptr<Ode> ode_;
  std::unique_ptr<CvodeIntegrator> cvode_;  // Only with kCvode; mutated by const methods.
};

/// An AircraftDynamics with the default model and the named integrator ("euler" or "cvode").
/// @throws std::invalid_argument on an unknown name.
std::unique_ptr<AircraftDynamics> MakeAircraftDynamics(std::string_view integrator_name);

}  // namespace vfa::dynamics
