#include "vfa/mlp_fit_objective.h"

#include <cmath>
#include <exception>
#include <utility>

#include "vfa/assert.h"

namespace vfa {

MlpFitObjective::MlpFitObjective(const Mlp& mlp, Eigen::MatrixXd inputs, Eigen::MatrixXd targets)
    : mlp_(mlp), inputs_(std::move(inputs)), targets_(std::move(targets)) {
  VFA_THROW_UNLESS(inputs_.rows() == mlp_.input_size() && targets_.rows() == mlp_.output_size(),
                   "MlpFitObjective::MlpFitObjective(): inputs and targets have "
                       << inputs_.rows() << " and " << targets_.rows() << " rows, expected "
                       << mlp_.input_size() << " and " << mlp_.output_size());
  VFA_THROW_UNLESS(inputs_.cols() >= 1 && inputs_.cols() == targets_.cols(),
                   "MlpFitObjective::MlpFitObjective(): " << inputs_.cols() << " inputs and "
                                                          << targets_.cols()
                                                          << " targets, expected equal counts >= 1");
  VFA_THROW_UNLESS(inputs_.allFinite() && targets_.allFinite(),
                   "MlpFitObjective::MlpFitObjective(): data are not finite");
}

// Both evaluators run inside solver loops: nothing may escape (an allocation failure, say).
bool MlpFitObjective::EvaluateSample(int i, CRef theta, Eigen::Ref<Eigen::VectorXd> residual,
                                     Eigen::MatrixXd* jacobian) const {
  if (i < 0 || i >= num_samples() || residual.size() != residual_size() ||
      theta.size() != num_parameters() || !theta.allFinite()) {
    return false;
  }
  try {
    Mlp mlp = mlp_;
    mlp.set_parameters(theta);
    Eigen::VectorXd r;
    mlp.NormalizedResidual(inputs_.col(i), targets_.col(i), &r, jacobian);
    residual = r;
    return r.allFinite() && (jacobian == nullptr || jacobian->allFinite());
  } catch (const std::exception&) {
    return false;
  }
}

bool MlpFitObjective::EvaluateCostAndGradient(CRef theta, double* cost,
                                              Eigen::VectorXd* gradient) const {
  if (cost == nullptr || theta.size() != num_parameters() || !theta.allFinite()) return false;
  try {
    Mlp mlp = mlp_;
    mlp.set_parameters(theta);
    *cost = mlp.SquaredError(inputs_, targets_, gradient);
    return std::isfinite(*cost) && (gradient == nullptr || gradient->allFinite());
  } catch (const std::exception&) {
    return false;
  }
}

bool MlpFitObjective::EvaluateResiduals(CRef theta, Eigen::Ref<Eigen::VectorXd> residuals,
                                        Eigen::Ref<RowMajorMatrix>* jacobian) const {
  const Eigen::Index rows = static_cast<Eigen::Index>(num_samples()) * residual_size();
  if (theta.size() != num_parameters() || !theta.allFinite() || residuals.size() != rows ||
      (jacobian != nullptr &&
       (jacobian->rows() != rows || jacobian->cols() != num_parameters()))) {
    return false;
  }
  try {
    Mlp mlp = mlp_;
    mlp.set_parameters(theta);
    mlp.NormalizedResiduals(inputs_, targets_, residuals, jacobian);
    return residuals.allFinite() && (jacobian == nullptr || jacobian->allFinite());
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace vfa
