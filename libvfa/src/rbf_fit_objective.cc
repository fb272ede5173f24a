#include "vfa/rbf_fit_objective.h"

#include <algorithm>
#include <atomic>
#include <numeric>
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

// The leaves of a k-d tree over the points, in order: each split halves the range at the median
// of its widest coordinate, until a range has at most max_leaf points.
void SplitRange(const Eigen::MatrixXd& points, int max_leaf, int begin, int end,
                std::vector<int>* order, std::vector<int>* starts) {
  if (end - begin <= max_leaf) {
    starts->push_back(begin);
    return;
  }
  Eigen::Index widest = 0;
  double widest_spread = -1;
  for (Eigen::Index k = 0; k < points.rows(); ++k) {
    double lo = points(k, (*order)[begin]), hi = lo;
    for (int j = begin; j < end; ++j) {
      lo = std::min(lo, points(k, (*order)[j]));
      hi = std::max(hi, points(k, (*order)[j]));
    }
    if (hi - lo > widest_spread) {
      widest_spread = hi - lo;
      widest = k;
    }
  }
  const int mid = begin + (end - begin) / 2;
  std::nth_element(order->begin() + begin, order->begin() + mid, order->begin() + end,
                   [&](int a, int b) { return points(widest, a) < points(widest, b); });
  SplitRange(points, max_leaf, begin, mid, order, starts);
  SplitRange(points, max_leaf, mid, end, order, starts);
}

void SpatialOrder(const Eigen::MatrixXd& points, int max_leaf, std::vector<int>* order,
                  std::vector<int>* starts) {
  const int count = static_cast<int>(points.cols());
  order->resize(count);
  std::iota(order->begin(), order->end(), 0);
  starts->clear();
  SplitRange(points, max_leaf, 0, count, order, starts);
  starts->push_back(count);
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
  SpatialOrder(points_, kMaxChunk, &pattern_order_, &chunk_starts_);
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
  // Neuron constants, column-major over neurons so the factor loop below vectorises.
  Eigen::MatrixXd centers(n, d), precision(n, s), inv_s2(n, s);
  Eigen::VectorXd weights(n);
  for (int i = 0; i < n; ++i) {
    centers.row(i) = network->center(i).transpose();
    const Eigen::ArrayXd sigma = network->sigma(i).array();
    inv_s2.row(i) = sigma.square().inverse().matrix().transpose();
    precision.row(i) = 0.5 * inv_s2.row(i);
    weights(i) = network->weight(i);
  }
  const int p = num_parameters();
  // Every entry of the upper triangle is written below (pair blocks, then the threshold rows
  // and columns), and the lower one is mirrored: no 20 MB setZero first.
  normal->resize(p, p);
  Eigen::VectorXd column_sums = Eigen::VectorXd::Zero(p);
  // The upper triangle of the neuron-pair grid as contiguous local x local blocks (column-major
  // within a block), packed by column: pair (i, j), i <= j, at PairIndex(0, j) + i. Scattering
  // into these 8 MB (200 neurons) keeps the chunks' working sets within a few hundred pages,
  // where scattering straight into the 20 MB column-major normal matrix spent half the time on
  // cache and TLB misses; one sequential copy into *normal follows.
  const std::size_t pair_size = static_cast<std::size_t>(local) * local;
  auto PairIndex = [](int i, int j) {
    return static_cast<std::size_t>(j) * (j + 1) / 2 + static_cast<std::size_t>(i);
  };
  thread_local std::vector<double> pairs;  // reused: no fresh pages per call
  pairs.assign(PairIndex(0, n) * pair_size, 0.0);
  // Per chunk of nearby patterns (chunk_starts_, a k-d tree's leaves): the factors of every
  // neuron at every pattern, the union of the chunk's supports, the chunk's dense Jacobian over
  // that union's local parameters, and its Gram matrix by Eigen's blocked rank update. Nearby
  // patterns share most of their supports, so the union is barely larger than one support, and
  // the product runs as one cache-friendly GEMM instead of per-pattern scattered 7 x 7 updates.
  Eigen::MatrixXd factors(n, kMaxChunk);
  Eigen::VectorXd q(n);
  Eigen::MatrixXd u(d, kMaxChunk);
  std::vector<char> active(n);
  std::vector<int> support;
  Eigen::MatrixXd jacobian, gram;
  const double* c = centers.data();
  for (std::size_t chunk = 0; chunk + 1 < chunk_starts_.size(); ++chunk) {
    const int first = chunk_starts_[chunk];
    const int m = chunk_starts_[chunk + 1] - first;
    std::fill(active.begin(), active.end(), 0);
    for (int t = 0; t < m; ++t) {
      u.col(t) = network->ToFeatureSpace(points_.col(pattern_order_[first + t]));
      q.setZero();
      for (int k = 0; k < d; ++k) {
        const double uk = u(k, t);
        const double* ck = c + static_cast<std::ptrdiff_t>(k) * n;
        const double* pk = precision.data() + (isotropic ? 0 : static_cast<std::ptrdiff_t>(k) * n);
        for (int i = 0; i < n; ++i) q(i) += (ck[i] - uk) * (ck[i] - uk) * pk[i];
      }
      factors.col(t) = (-q.array()).exp().matrix();
      for (int i = 0; i < n; ++i) active[i] |= factors(i, t) >= support_cutoff_;
    }
    support.clear();
    for (int i = 0; i < n; ++i) {
      if (active[i]) support.push_back(i);
    }
    const int k_count = static_cast<int>(support.size());
    if (k_count == 0) continue;
    jacobian.resize(m, static_cast<Eigen::Index>(k_count) * local);
    for (int a = 0; a < k_count; ++a) {
      const int i = support[a];
      const int col = a * local;
      for (int t = 0; t < m; ++t) {
        const double g = factors(i, t);
        const double e = weights(i) * g;
        double r2 = 0;
        for (int k = 0; k < d; ++k) {  // eq. 19
          const double diff = u(k, t) - centers(i, k);
          jacobian(t, col + k) = e * diff * inv_s2(i, isotropic ? 0 : k);
          r2 += diff * diff;
          // eq. 20 times sigma (the trained variable is log sigma): e diff^2 / sigma^2.
          if (!isotropic) jacobian(t, col + d + k) = e * diff * diff * inv_s2(i, k);
        }
        if (isotropic) jacobian(t, col + d) = e * r2 * inv_s2(i, 0);
        jacobian(t, col + d + s) = g;  // eq. 21
      }
    }
    // Only the upper triangle is computed and read. (rankUpdate on a zeroed matrix measured
    // faster than assigning the product to gram.triangularView<Eigen::Upper>().)
    gram.setZero(jacobian.cols(), jacobian.cols());
    gram.selfadjointView<Eigen::Upper>().rankUpdate(jacobian.transpose());
    const Eigen::RowVectorXd sums = jacobian.colwise().sum();
    // Scatter the upper triangle into the pair blocks: support is ascending, so gram's upper
    // triangle holds pairs (support[a], support[b]) with a <= b.
    for (int b = 0; b < k_count; ++b) {
      const std::size_t column_pairs = PairIndex(0, support[b]);
      for (int cc = 0; cc < local; ++cc) {
        const int gc = b * local + cc;
        column_sums(support[b] * block + cc) += sums(gc);
        for (int a = 0; a <= b; ++a) {
          double* out = &pairs[(column_pairs + support[a]) * pair_size + cc * local];
          const int rows = a == b ? cc + 1 : local;
          const double* in = &gram(a * local, gc);
          for (int r = 0; r < rows; ++r) out[r] += in[r];
        }
      }
    }
  }
  // Copy the pair blocks into normal's upper triangle, column by column (sequential writes).
  for (int j = 0; j < n; ++j) {
    for (int cc = 0; cc < local; ++cc) {
      double* out = &(*normal)(0, j * block + cc);
      for (int i = 0; i <= j; ++i) {
        const double* in = &pairs[(PairIndex(0, j) + i) * pair_size + cc * local];
        const int rows = i == j ? cc + 1 : local;
        for (int r = 0; r < rows; ++r) out[i * block + r] = in[r];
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
