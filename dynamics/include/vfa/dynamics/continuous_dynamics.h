#pragma once

#include <Eigen/Core>

#include "vfa/types.h"

namespace vfa::dynamics {

/// A stateless continuous-time model dx/dt = f(x, u) with the input u held fixed by the
/// integrator over a step (zero-order hold). It is what CvodeIntegrator integrates.
/// Implementations must be thread-safe (const and stateless).
class ContinuousDynamics {
 public:
  virtual ~ContinuousDynamics() = default;

  /// Size of x.
  virtual int state_size() const = 0;
  /// Size of u.
  virtual int input_size() const = 0;

  /// Writes dx/dt = f(x, u) to *derivatives (size state_size()). Returns false on a numerical
  /// failure (e.g. a non-finite result). Never throws: it runs inside CVODE's right-hand side.
  /// @pre x has size state_size(), u has size input_size() (not re-checked: hot path).
  virtual bool CalcDerivatives(CRef x, CRef u, Eigen::Ref<Eigen::VectorXd> derivatives) const = 0;
};

}  // namespace vfa::dynamics
