#pragma once

#include <memory>
#include <string>
#include <string_view>

#include <Eigen/Core>

#include "vfa/dynamics/continuous_dynamics.h"
#include "vfa/dynamics.h"
#include "vfa/types.h"

namespace vfa::dynamics {

/// Integrates a ContinuousDynamics over a fixed duration, forwards or backwards in time, with
/// SUNDIALS CVODE (dense direct linear solver for the Newton iteration). The CVODE memory,
/// context, vector, matrix and linear solver are created once in the constructor (RAII) and
/// CVodeReInit runs for each Integrate call, so one call is cheap.
///
/// Not thread-safe: Integrate mutates the solver memory. Use one integrator per thread (copy
/// it: a copy owns fresh solver memory with the same options).
class CvodeIntegrator {
 public:
  /// The linear multistep family (CVODE's lmm argument).
  enum class Method {
    kBdf,    ///< Backward differentiation formulas, orders 1-5 (CV_BDF), for stiff problems.
    kAdams,  ///< Adams-Moulton, orders 1-12 (CV_ADAMS), for non-stiff problems.
  };

  struct Options {
    Method method = Method::kBdf;  ///< The issue's default family.
    /// CVODE's scalar relative tolerance. Chosen so that a 1 s aircraft step and its backward
    /// integration agree to about 1e-10 relative (tests/dynamics/aircraft_dynamics_test.cc).
    double relative_tolerance = 1e-12;
    /// CVODE's scalar absolute tolerance, in the state's units (m and m/s for the aircraft):
    /// 0.1 nm (per second): below rtol times the typical magnitudes (1e2-1e4), so rtol rules.
    double absolute_tolerance = 1e-10;
    /// CVODE's mxstep: internal steps allowed per Integrate call (its default is 500).
    long max_internal_steps = 100000;

    /// True if the tolerances are finite and > 0 and max_internal_steps >= 1.
    bool IsValid(std::string* error) const;
  };

  /// @throws std::invalid_argument if state_size < 1 or !options.IsValid().
  /// @throws std::runtime_error if SUNDIALS cannot allocate its objects.
  CvodeIntegrator(int state_size, Options options);
  /// With default options.
  explicit CvodeIntegrator(int state_size);
  CvodeIntegrator(const CvodeIntegrator& other);
  CvodeIntegrator& operator=(const CvodeIntegrator& other);
  CvodeIntegrator(CvodeIntegrator&&) noexcept;
  CvodeIntegrator& operator=(CvodeIntegrator&&) noexcept;
  ~CvodeIntegrator();

  int state_size() const;
  const Options& options() const;

  /// Integrates dx/dt = f(x, u), u fixed, from t = 0 to t = duration (duration < 0 integrates
  /// backwards), overwriting *x. On a CVODE failure returns !ok with CVODE's flag name (e.g.
  /// "CV_TOO_MUCH_WORK") and leaves *x unspecified; never aborts and never throws from the
  /// right-hand side.
  /// @throws std::invalid_argument on a size mismatch, a null x or a non-finite duration.
  StepStatus Integrate(const ContinuousDynamics& model, CRef u, double duration,
                       Eigen::VectorXd* x);

  /// CVODE's internal step count of the last Integrate call (-1 before the first).
  long last_num_internal_steps() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// "bdf" or "adams".
std::string ToString(CvodeIntegrator::Method method);
/// Parses ToString's names; returns false (leaving *method unchanged) on an unknown name.
bool FromString(std::string_view name, CvodeIntegrator::Method* method);

}  // namespace vfa::dynamics
