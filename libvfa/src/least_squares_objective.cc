#include "vfa/least_squares_objective.h"

#include <cmath>

namespace vfa {

bool LeastSquaresObjective::EvaluateCostAndGradient(CRef theta, double* cost,
                                                    Eigen::VectorXd* gradient) const {
  const int m = residual_size();
  Eigen::VectorXd residual(m);
  Eigen::MatrixXd jacobian;
  double total = 0.0;
  if (gradient != nullptr) gradient->setZero(num_parameters());
  for (int i = 0; i < num_samples(); ++i) {
    if (!EvaluateSample(i, theta, residual, gradient != nullptr ? &jacobian : nullptr)) {
      return false;
    }
    total += 0.5 * residual.squaredNorm();
    if (gradient != nullptr) gradient->noalias() += jacobian.transpose() * residual;
  }
  *cost = total;
  return std::isfinite(total);
}

bool LeastSquaresObjective::EvaluateResiduals(CRef theta, Eigen::Ref<Eigen::VectorXd> residuals,
                                              Eigen::Ref<RowMajorMatrix>* jacobian) const {
  const int m = residual_size();
  Eigen::MatrixXd sample_jacobian;
  for (int i = 0; i < num_samples(); ++i) {
    if (!EvaluateSample(i, theta, residuals.segment(i * m, m),
                        jacobian != nullptr ? &sample_jacobian : nullptr)) {
      return false;
    }
    if (jacobian != nullptr) jacobian->middleRows(i * m, m) = sample_jacobian;
  }
  return residuals.allFinite();
}

void MirrorUpperToLower(Eigen::MatrixXd* matrix) {
  for (Eigen::Index c = 0; c < matrix->cols(); ++c) {
    for (Eigen::Index r = c + 1; r < matrix->rows(); ++r) (*matrix)(r, c) = (*matrix)(c, r);
  }
}

void MirrorLowerToUpper(Eigen::MatrixXd* matrix) {
  for (Eigen::Index c = 0; c < matrix->cols(); ++c) {
    for (Eigen::Index r = 0; r < c; ++r) (*matrix)(r, c) = (*matrix)(c, r);
  }
}

bool LeastSquaresObjective::EvaluateNormalEquations(CRef theta, double* cost,
                                                    Eigen::VectorXd* gradient,
                                                    Eigen::MatrixXd* normal) const {
  const Eigen::Index rows = static_cast<Eigen::Index>(num_samples()) * residual_size();
  Eigen::VectorXd residuals(rows);
  RowMajorMatrix jacobian(rows, num_parameters());
  Eigen::Ref<RowMajorMatrix> jacobian_ref(jacobian);
  if (!EvaluateResiduals(theta, residuals, &jacobian_ref)) return false;
  *cost = 0.5 * residuals.squaredNorm();
  *gradient = jacobian.transpose() * residuals;
  normal->setZero(num_parameters(), num_parameters());
  normal->selfadjointView<Eigen::Lower>().rankUpdate(jacobian.transpose());
  MirrorLowerToUpper(normal);
  return std::isfinite(*cost) && gradient->allFinite();
}

std::vector<std::vector<int>> LeastSquaresObjective::ParameterBlocks() const {
  std::vector<int> all(num_parameters());
  for (int j = 0; j < num_parameters(); ++j) all[j] = j;
  return {all};
}

std::vector<int> LeastSquaresObjective::SampleSupport(int /*i*/, CRef /*theta*/) const {
  std::vector<int> blocks(ParameterBlocks().size());
  for (size_t k = 0; k < blocks.size(); ++k) blocks[k] = static_cast<int>(k);
  return blocks;
}

}  // namespace vfa
