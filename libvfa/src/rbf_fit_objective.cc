#include "vfa/rbf_fit_objective.h"

#include <atomic>
#include <cmath>
#include <utility>
#include <vector>

#include "vfa/assert.h"

namespace vfa {
namespace {

Eigen::ArrayXd SigmaMask(const RbfNetwork& network) {
  Eigen::ArrayXd mask = Eigen::ArrayXd::Zero(network.num_parameters());
  const int block = network.parameters_per_neuron();
  for (int i = 0; i < network.num_neurons(); ++i) {
    mask.segment(i * block + network.dim(), network.sigma_size()).setOnes();
  }
  return mask;
}

std::uint64_t NextObjectiveId() {
  static std::atomic<std::uint64_t> next{1};
  return next.fetch_add(1);
}

}  // namespace

RbfFitObjective::RbfFitObjective(const RbfNetwork& network, Eigen::MatrixXd points,
                                 Eigen::VectorXd targets)
    : network_(network),
      id_(NextObjectiveId()),
      points_(std::move(points)),
      targets_(std::move(targets)) {
  VFA_THROW_UNLESS(points_.rows() == network_.dim(),
                   "RbfFitObjective::RbfFitObjective(): points have "
                       << points_.rows() << " rows, the network has dimension " << network_.dim());
  VFA_THROW_UNLESS(points_.cols() == targets_.size(),
                   "RbfFitObjective::RbfFitObjective(): " << points_.cols() << " points but "
                                                          << targets_.size() << " targets");
  VFA_THROW_UNLESS(targets_.size() > 0, "RbfFitObjective::RbfFitObjective(): no patterns");
  VFA_THROW_UNLESS(points_.allFinite() && targets_.allFinite(),
                   "RbfFitObjective::RbfFitObjective(): patterns are not finite");
  is_sigma_ = SigmaMask(network_);
}

Eigen::VectorXd RbfFitObjective::ThetaFromNetwork(const RbfNetwork& network) {
  const Eigen::ArrayXd mask = SigmaMask(network);
  Eigen::ArrayXd params = network.parameters().array();
  return (mask > 0).select(params.log(), params).matrix();
}

bool RbfFitObjective::ApplyTheta(CRef theta, RbfNetwork* network) const {
  if (theta.size() != network_.num_parameters() || !theta.allFinite()) return false;
  const Eigen::VectorXd params = (is_sigma_ > 0).select(theta.array().exp(), theta.array()).matrix();
  // exp of a large log sigma overflows to inf; exp of a very negative one underflows to 0.
  if (!params.allFinite() || ((is_sigma_ > 0) && (params.array() <= 0.0)).any()) return false;
  network->set_parameters(params);
  return true;
}

bool RbfFitObjective::EvaluateCostAndGradient(CRef theta, double* cost,
                                              Eigen::VectorXd* gradient) const {
  const RbfNetwork* network = NetworkAt(theta);
  if (network == nullptr) return false;
  *cost = network->SquaredError(points_, targets_, gradient);
  if (gradient != nullptr) {
    // d/dlog(sigma) = sigma d/dsigma.
    const Eigen::ArrayXd params = network->parameters().array();
    gradient->array() = (is_sigma_ > 0).select(gradient->array() * params, gradient->array());
    if (!gradient->allFinite()) return false;
  }
  return std::isfinite(*cost);
}

const RbfNetwork* RbfFitObjective::NetworkAt(CRef theta) const {
  // Solvers evaluate every sample at one theta before moving on, so each thread keeps the
  // network of the last theta it saw (per objective) instead of rebuilding it per sample.
  struct Cache {
    std::uint64_t owner = 0;
    Eigen::VectorXd theta;
    RbfNetwork network{1};
    bool ok = false;
  };
  thread_local Cache cache;
  if (cache.owner != id_ || cache.theta.size() != theta.size() || cache.theta != theta) {
    cache.owner = id_;
    cache.theta = theta;
    cache.network = network_;
    cache.ok = ApplyTheta(theta, &cache.network);
  }
  return cache.ok ? &cache.network : nullptr;
}

bool RbfFitObjective::EvaluateSample(int i, CRef theta, Eigen::Ref<Eigen::VectorXd> residual,
                                     Eigen::MatrixXd* jacobian) const {
  if (i < 0 || i >= num_samples() || residual.size() != 1) return false;
  const RbfNetwork* network = NetworkAt(theta);
  if (network == nullptr) return false;
  residual(0) = network->Evaluate(points_.col(i)) - targets_(i);
  if (jacobian != nullptr) {
    LeastSquaresObjective::RowMajorMatrix row(1, num_parameters());
    network->ParameterJacobian(points_.col(i), row);
    const Eigen::ArrayXd params = network->parameters().array();
    *jacobian = (is_sigma_.transpose() > 0).select(row.array() * params.transpose(), row.array()).matrix();
  }
  return std::isfinite(residual(0));
}

bool RbfFitObjective::EvaluateNormalEquations(CRef theta, double* cost, Eigen::VectorXd* gradient,
                                              Eigen::MatrixXd* normal) const {
  if (!EvaluateCostAndGradient(theta, cost, gradient)) return false;
  const RbfNetwork* network = NetworkAt(theta);
  if (network == nullptr) return false;
  const int n = network->num_neurons();
  const int d = network->dim();
  const int s = network->sigma_size();
  const int block = network->parameters_per_neuron();
  const int local = block - 1;  // centre, widths, weight; the threshold is last
  const bool isotropic = network->shape() == RbfNetwork::Shape::kIsotropic;
  Eigen::MatrixXd centers(n, d), sigmas(n, s);
  Eigen::VectorXd weights(n);
  for (int i = 0; i < n; ++i) {
    centers.row(i) = network->center(i).transpose();
    sigmas.row(i) = network->sigma(i).transpose();
    weights(i) = network->weight(i);
  }
  const Eigen::MatrixXd inv_s2 = sigmas.array().square().inverse().matrix();
  const int p = num_parameters();
  // Accumulated per neuron pair as contiguous local x local blocks (upper triangle of the pair
  // grid), then copied into *normal: a pattern touches k neurons, and writing k^2 small dense
  // blocks is cache-friendly where scattering into the p x p matrix is not.
  const std::size_t pair_size = static_cast<std::size_t>(local) * local;
  std::vector<double> pairs(static_cast<std::size_t>(n) * n * pair_size, 0.0);
  Eigen::VectorXd column_sums = Eigen::VectorXd::Zero(p);
  std::vector<int> support;
  std::vector<double> values;  // local entries per supported neuron, in support order
  Eigen::VectorXd diff(d);
  for (int k = 0; k < num_samples(); ++k) {
    const Eigen::VectorXd u = network->ToFeatureSpace(points_.col(k));
    support.clear();
    values.clear();
    for (int i = 0; i < n; ++i) {
      double q = 0;
      for (int c = 0; c < d; ++c) {
        diff(c) = u(c) - centers(i, c);
        q += diff(c) * diff(c) * 0.5 * inv_s2(i, isotropic ? 0 : c);
      }
      const double g = std::exp(-q);
      if (g < support_cutoff_) continue;
      const double e = weights(i) * g;
      support.push_back(i);
      double r2 = 0;
      for (int c = 0; c < d; ++c) {  // eq. 19
        values.push_back(e * diff(c) * inv_s2(i, isotropic ? 0 : c));
        r2 += diff(c) * diff(c);
      }
      // eq. 20 times sigma (the trained variable is log sigma): e r^2 / sigma^2.
      if (isotropic) {
        values.push_back(e * r2 * inv_s2(i, 0));
      } else {
        for (int c = 0; c < d; ++c) values.push_back(e * diff(c) * diff(c) * inv_s2(i, c));
      }
      values.push_back(g);  // eq. 21
    }
    const int m = static_cast<int>(support.size());
    for (int a = 0; a < m; ++a) {
      const double* va = &values[static_cast<std::size_t>(a) * local];
      for (int c = 0; c < local; ++c) column_sums(support[a] * block + c) += va[c];
      for (int b = a; b < m; ++b) {
        const double* vb = &values[static_cast<std::size_t>(b) * local];
        double* out =
            &pairs[(static_cast<std::size_t>(support[a]) * n + support[b]) * pair_size];
        for (int r = 0; r < local; ++r) {
          for (int c = 0; c < local; ++c) out[r * local + c] += va[r] * vb[c];
        }
      }
    }
  }
  normal->setZero(p, p);
  for (int i = 0; i < n; ++i) {
    for (int j = i; j < n; ++j) {
      const double* block_ij = &pairs[(static_cast<std::size_t>(i) * n + j) * pair_size];
      for (int c = 0; c < local; ++c) {
        for (int r = 0; r < local; ++r) (*normal)(i * block + r, j * block + c) = block_ij[r * local + c];
      }
    }
  }
  // The thresholds: J's column for theta_j is -1 in every row.
  const double patterns = num_samples();
  for (int j = 0; j < n; ++j) {
    const int tj = j * block + local;
    for (int x = 0; x < p; ++x) {
      if (x % block == local) continue;  // threshold-threshold entries: below
      (*normal)(std::min(tj, x), std::max(tj, x)) = -column_sums(x);
    }
    for (int i = 0; i <= j; ++i) (*normal)(i * block + local, tj) = patterns;
  }
  MirrorUpperToLower(normal);
  return normal->allFinite();
}

std::vector<std::vector<int>> RbfFitObjective::ParameterBlocks() const {
  const int block = network_.parameters_per_neuron();
  if (!separate_thresholds_) {
    std::vector<std::vector<int>> blocks(network_.num_neurons());
    for (int i = 0; i < network_.num_neurons(); ++i) {
      for (int k = 0; k < block; ++k) blocks[i].push_back(i * block + k);
    }
    return blocks;
  }
  const int local = block - 1;  // centre, widths, weight
  std::vector<std::vector<int>> blocks(network_.num_neurons() + 1);
  for (int i = 0; i < network_.num_neurons(); ++i) {
    for (int k = 0; k < local; ++k) blocks[i].push_back(i * block + k);
    blocks.back().push_back(i * block + local);
  }
  return blocks;
}

void RbfFitObjective::set_support_cutoff(double cutoff) {
  VFA_THROW_UNLESS(cutoff >= 0 && cutoff < 1, "RbfFitObjective::set_support_cutoff(): cutoff "
                                                  << cutoff << " is not in [0, 1)");
  support_cutoff_ = cutoff;
}

std::vector<int> RbfFitObjective::SampleSupport(int i, CRef theta) const {
  if (!separate_thresholds_) return LeastSquaresObjective::SampleSupport(i, theta);
  const int n = network_.num_neurons();
  std::vector<int> support;
  const RbfNetwork* network = NetworkAt(theta);
  if (i < 0 || i >= num_samples() || network == nullptr) {
    for (int k = 0; k <= n; ++k) support.push_back(k);
    return support;
  }
  const Eigen::VectorXd g = network->GaussianFactors(points_.col(i));
  for (int k = 0; k < n; ++k) {
    if (g(k) >= support_cutoff_) support.push_back(k);
  }
  support.push_back(n);
  return support;
}

bool RbfFitObjective::EvaluateResiduals(CRef theta, Eigen::Ref<Eigen::VectorXd> residuals,
                                        Eigen::Ref<RowMajorMatrix>* jacobian) const {
  if (residuals.size() != num_samples()) return false;
  const RbfNetwork* network = NetworkAt(theta);
  if (network == nullptr) return false;
  Eigen::VectorXd values;
  network->EvaluateBatch(points_, &values);
  residuals = values - targets_;
  if (jacobian != nullptr) {
    if (jacobian->rows() != num_samples() || jacobian->cols() != num_parameters()) {
      return false;
    }
    network->ParameterJacobian(points_, *jacobian);
    // d/dlog(sigma) = sigma d/dsigma: scale the sigma columns, row by row (a column of the
    // row-major Jacobian is one cache miss per entry).
    const Eigen::VectorXd params = network->parameters();
    std::vector<Eigen::Index> sigma_columns;
    for (Eigen::Index j = 0; j < params.size(); ++j) {
      if (is_sigma_(j) > 0) sigma_columns.push_back(j);
    }
    // Eigen's allFinite on a strided Ref walks it column-wise; check each contiguous row.
    const Eigen::Index cols = jacobian->cols();
    for (Eigen::Index r = 0; r < jacobian->rows(); ++r) {
      double* row = &(*jacobian)(r, 0);
      for (Eigen::Index j : sigma_columns) row[j] *= params(j);
      if (!Eigen::Map<const Eigen::VectorXd>(row, cols).allFinite()) return false;
    }
  }
  return residuals.allFinite();
}

}  // namespace vfa
