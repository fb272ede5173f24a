#pragma once

#include <Eigen/Core>

#include "vfa/types.h"

namespace vfa {

/// The objective every vfa trainer minimises: C(theta) = 1/2 sum_i |r_i(theta)|^2 over samples
/// (value-function patterns, or transitions for learned projections). Implementations must be
/// safe to call from solver loops: they never throw from the Evaluate* methods and report a
/// numerical failure by returning false.
class LeastSquaresObjective {
 public:
  virtual ~LeastSquaresObjective() = default;

  virtual int num_parameters() const = 0;
  virtual int num_samples() const = 0;
  /// Entries of one sample's residual r_i.
  virtual int residual_size() const = 0;

  /// Writes r_i(theta) into `residual` (size residual_size()) and, if `jacobian` is non-null,
  /// dr_i/dtheta (residual_size() x num_parameters(), column-major) into it.
  virtual bool EvaluateSample(int i, CRef theta, Eigen::Ref<Eigen::VectorXd> residual,
                              Eigen::MatrixXd* jacobian) const = 0;

  /// C(theta) and, if `gradient` is non-null, dC/dtheta = sum_i J_i^T r_i. The default loops over
  /// EvaluateSample; objectives with a fused batch kernel override it (full-batch trainers such
  /// as Rprop call only this).
  virtual bool EvaluateCostAndGradient(CRef theta, double* cost, Eigen::VectorXd* gradient) const;
};

}  // namespace vfa
