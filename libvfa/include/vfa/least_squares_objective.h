#pragma once

#include <vector>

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

  /// Row-major, as Ceres lays out a parameter block's Jacobian.
  using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

  /// All residuals at once, stacked by sample (rows i*m .. i*m+m-1 are r_i, m = residual_size()),
  /// and, if `jacobian` is non-null, the full Jacobian (num_samples()*m x num_parameters(),
  /// row-major) into it. The default loops over EvaluateSample; objectives with a batched
  /// kernel override it (the Ceres trainer calls only this and EvaluateSample).
  /// @pre residuals has num_samples()*m entries and *jacobian, if given, the full size.
  virtual bool EvaluateResiduals(CRef theta, Eigen::Ref<Eigen::VectorXd> residuals,
                                 Eigen::Ref<RowMajorMatrix>* jacobian) const;

  /// The Gauss-Newton normal equations at theta: the cost, the gradient J^T r and
  /// *normal = J^T J (num_parameters() square, both triangles). The
  /// default forms J^T J from EvaluateResiduals' full Jacobian; objectives with sparse
  /// Jacobians override it to accumulate only the entries that are not negligible (documented
  /// per objective), which is what makes a Levenberg-Marquardt step cheap for an RBF fit.
  virtual bool EvaluateNormalEquations(CRef theta, double* cost, Eigen::VectorXd* gradient,
                                       Eigen::MatrixXd* normal) const;

  /// Optional structure for trainers that exploit it (the Ceres trainer): a partition of the
  /// parameter indices into blocks. Default: one block of every parameter, in order.
  virtual std::vector<std::vector<int>> ParameterBlocks() const;
  /// The blocks (indices into ParameterBlocks()) on which r_i depends non-negligibly at theta,
  /// ascending. Default: all of them.
  virtual std::vector<int> SampleSupport(int i, CRef theta) const;

  /// C(theta) and, if `gradient` is non-null, dC/dtheta = sum_i J_i^T r_i. The default loops over
  /// EvaluateSample; objectives with a fused batch kernel override it (full-batch trainers such
  /// as Rprop call only this).
  virtual bool EvaluateCostAndGradient(CRef theta, double* cost, Eigen::VectorXd* gradient) const;
};

/// Copies one triangle of a square matrix onto the other (for EvaluateNormalEquations
/// implementations; explicit loops, since a matrix assigned from its own transpose aliases).
void MirrorUpperToLower(Eigen::MatrixXd* matrix);
void MirrorLowerToUpper(Eigen::MatrixXd* matrix);

}  // namespace vfa
