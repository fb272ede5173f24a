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
