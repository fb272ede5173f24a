#include "vfa/rbf_network.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "rbf_kernel.h"
#include "vfa/assert.h"
#include "vfa/parallel_for.h"

namespace vfa {
namespace {

constexpr int kPacket = internal::kRbfPacket;
constexpr int kBlock = internal::kRbfBlock;

bool AllPositive(const Eigen::VectorXd& x) { return (x.array() > 0.0).all(); }

}  // namespace

const char* ToString(RbfNetwork::Shape shape) {
  return shape == RbfNetwork::Shape::kIsotropic ? "isotropic" : "diagonal";
}

RbfNetwork::Shape RbfShapeFromString(const std::string& name) {
  if (name == "isotropic") return RbfNetwork::Shape::kIsotropic;
  if (name == "diagonal") return RbfNetwork::Shape::kDiagonal;
  VFA_THROW_UNLESS(false, "RbfShapeFromString(): unknown shape '" << name
                                                                  << "', expected isotropic or diagonal");
  return RbfNetwork::Shape::kIsotropic;  // unreachable
}

RbfNetwork::RbfNetwork(int dim, Shape shape) : dim_(dim), shape_(shape) {
  VFA_THROW_UNLESS(dim >= 1, "RbfNetwork::RbfNetwork(): dim is " << dim << ", expected >= 1");
  input_offset_ = Eigen::VectorXd::Zero(dim);
  input_scale_ = Eigen::VectorXd::Ones(dim);
  Reserve(kPacket);
}

int RbfNetwork::padded_count() const { return (num_neurons_ + kPacket - 1) / kPacket * kPacket; }

void RbfNetwork::Reserve(int capacity) {
  capacity = (capacity + kPacket - 1) / kPacket * kPacket;
  if (capacity <= centers_.rows()) return;
  const int old = static_cast<int>(centers_.rows());
  auto grow = [&](Eigen::MatrixXd* m, int cols) {
    Eigen::MatrixXd bigger = Eigen::MatrixXd::Zero(capacity, cols);
    if (old > 0) bigger.topRows(old) = *m;
    m->swap(bigger);
  };
  grow(&centers_, dim_);
  grow(&sigmas_, sigma_size());
  grow(&precision_, sigma_size());
  Eigen::VectorXd w = Eigen::VectorXd::Zero(capacity), t = Eigen::VectorXd::Zero(capacity);
  if (old > 0) {
    w.head(old) = weights_;
    t.head(old) = thresholds_;
  }
  weights_.swap(w);
  thresholds_.swap(t);
}

void RbfNetwork::set_input_scaling(const Eigen::VectorXd& offset, const Eigen::VectorXd& scale) {
  VFA_THROW_UNLESS(offset.size() == dim_ && scale.size() == dim_,
                   "RbfNetwork::set_input_scaling(): offset and scale have sizes "
                       << offset.size() << " and " << scale.size() << ", expected " << dim_);
  VFA_THROW_UNLESS(offset.allFinite() && scale.allFinite(),
                   "RbfNetwork::set_input_scaling(): offset and scale must be finite");
  VFA_THROW_UNLESS((scale.array() != 0.0).all(),
                   "RbfNetwork::set_input_scaling(): scale has a zero entry");
  input_offset_ = offset;
  input_scale_ = scale;
}

void RbfNetwork::set_input_scaling(const Box& box) {
  std::string error;
  VFA_THROW_UNLESS(box.IsValid(&error), "RbfNetwork::set_input_scaling(): invalid box: " << error);
  VFA_THROW_UNLESS(box.dim() == dim_, "RbfNetwork::set_input_scaling(): box has dimension "
                                          << box.dim() << ", expected " << dim_);
  VFA_THROW_UNLESS(((box.upper - box.lower).array() > 0.0).all(),
                   "RbfNetwork::set_input_scaling(): box is flat in some dimension");
  set_input_scaling(box.lower, (box.upper - box.lower).cwiseInverse());
}

Eigen::VectorXd RbfNetwork::ToFeatureSpace(const Eigen::VectorXd& z) const {
  VFA_THROW_UNLESS(z.size() == dim_, "RbfNetwork::ToFeatureSpace(): z has size "
                                         << z.size() << ", expected " << dim_);
  return ((z - input_offset_).array() * input_scale_.array()).matrix();
}

int RbfNetwork::AddNeuron(const Eigen::VectorXd& mu, const Eigen::VectorXd& sigma, double w,
                          double theta) {
  VFA_THROW_UNLESS(mu.size() == dim_,
                   "RbfNetwork::AddNeuron(): mu has size " << mu.size() << ", expected " << dim_);
  VFA_THROW_UNLESS(sigma.size() == sigma_size(), "RbfNetwork::AddNeuron(): sigma has size "
                                                     << sigma.size() << ", expected "
                                                     << sigma_size() << " for a " << ToString(shape_)
                                                     << " network");
  VFA_THROW_UNLESS(mu.allFinite() && sigma.allFinite() && std::isfinite(w) && std::isfinite(theta),
                   "RbfNetwork::AddNeuron(): parameters must be finite");
  VFA_THROW_UNLESS(AllPositive(sigma), "RbfNetwork::AddNeuron(): sigma must be > 0");
  if (num_neurons_ + kPacket > centers_.rows()) {
    Reserve(std::max<int>(2 * static_cast<int>(centers_.rows()), num_neurons_ + kPacket));
  }
  const int i = num_neurons_++;
  centers_.row(i) = mu.transpose();
  sigmas_.row(i) = sigma.transpose();
  weights_(i) = w;
  thresholds_(i) = theta;
  threshold_sum_ += theta;
  UpdatePrecision(i);
  return i;
}

void RbfNetwork::UpdatePrecision(int i) {
  precision_.row(i) = (0.5 * sigmas_.row(i).array().square().inverse()).matrix();
}

void RbfNetwork::CheckIndex(int index, const char* method) const {
  VFA_THROW_UNLESS(index >= 0 && index < num_neurons_, "RbfNetwork::" << method << "(): index "
                                                                      << index << " out of range [0, "
                                                                      << num_neurons_ << ")");
}

void RbfNetwork::RemoveNeuron(int index) {
  CheckIndex(index, "RemoveNeuron");
  const int tail = num_neurons_ - index - 1;
  if (tail > 0) {
    centers_.middleRows(index, tail) = centers_.middleRows(index + 1, tail).eval();
    sigmas_.middleRows(index, tail) = sigmas_.middleRows(index + 1, tail).eval();
    precision_.middleRows(index, tail) = precision_.middleRows(index + 1, tail).eval();
    weights_.segment(index, tail) = weights_.segment(index + 1, tail).eval();
    thresholds_.segment(index, tail) = thresholds_.segment(index + 1, tail).eval();
  }
  --num_neurons_;
  const int last = num_neurons_;
  centers_.row(last).setZero();
  sigmas_.row(last).setZero();
  precision_.row(last).setZero();
  weights_(last) = 0.0;
  thresholds_(last) = 0.0;
  // Recomputed rather than decremented so that removals never accumulate rounding error.
  RecomputeThresholdSum();
}

Eigen::VectorXd RbfNetwork::center(int index) const {
  CheckIndex(index, "center");
  return centers_.row(index).transpose();
}
Eigen::VectorXd RbfNetwork::sigma(int index) const {
  CheckIndex(index, "sigma");
  return sigmas_.row(index).transpose();
}
double RbfNetwork::weight(int index) const {
  CheckIndex(index, "weight");
  return weights_(index);
}
void RbfNetwork::set_weights(const Eigen::VectorXd& weights) {
  VFA_THROW_UNLESS(weights.size() == num_neurons_, "RbfNetwork::set_weights(): size "
                                                       << weights.size() << ", expected "
                                                       << num_neurons_);
  VFA_THROW_UNLESS(weights.allFinite(), "RbfNetwork::set_weights(): weights are not finite");
  weights_.head(num_neurons_) = weights;
}

double RbfNetwork::threshold(int index) const {
  CheckIndex(index, "threshold");
  return thresholds_(index);
}

// The kernel: sum_i w_i exp(-q_i(u)) over neurons, in blocks of kBlock on stack scratch.
double RbfNetwork::EvaluateFeature(const double* u) const {
  const int total = padded_count();
  const long stride = static_cast<long>(centers_.rows());
  const bool diagonal = shape_ == Shape::kDiagonal;
  alignas(64) double q[kBlock];
  alignas(64) double lanes[kPacket] = {};
  for (int start = 0; start < total; start += kBlock) {
    const int len = std::min(kBlock, total - start);
    internal::WeightedGaussians(centers_.data(), precision_.data(), weights_.data(), dim_,
                                diagonal, stride, start, len, u, q);
    internal::AccumulateLanes(q, len, lanes);
  }
  return internal::SumLanes(lanes) - threshold_sum_;
}

double RbfNetwork::Evaluate(const Eigen::VectorXd& z) const {
  return EvaluateRef(z);
}

double RbfNetwork::EvaluateRef(const Eigen::Ref<const Eigen::VectorXd>& z) const {
  VFA_THROW_UNLESS(z.size() == dim_,
                   "RbfNetwork::Evaluate(): z has size " << z.size() << ", expected " << dim_);
  VFA_THROW_UNLESS(z.allFinite(), "RbfNetwork::Evaluate(): z is not finite");
  // Feature-space point on the stack: the paper's states have 2 to 5 dimensions, and larger
  // inputs fall back to a heap buffer.
  constexpr int kStackDim = 32;
  double stack_u[kStackDim];
  std::vector<double> heap_u;
  double* u = stack_u;
  if (dim_ > kStackDim) {
    heap_u.resize(dim_);
    u = heap_u.data();
  }
  for (int k = 0; k < dim_; ++k) u[k] = (z(k) - input_offset_(k)) * input_scale_(k);
  return EvaluateFeature(u);
}

void RbfNetwork::EvaluateBatch(const Eigen::MatrixXd& points, Eigen::VectorXd* values) const {
  EvaluateBatchRef(points, values);
}

void RbfNetwork::EvaluateBatch(const Eigen::MatrixXd& points, Eigen::VectorXd* values,
                               int threads) const {
  EvaluateBatchRef(points, values, threads);
}

void RbfNetwork::EvaluateBatchRef(const Eigen::Ref<const Eigen::MatrixXd>& points,
                                  Eigen::VectorXd* values, int threads) const {
  VFA_THROW_UNLESS(values != nullptr, "RbfNetwork::EvaluateBatch(): values is null");
  VFA_THROW_UNLESS(points.rows() == dim_, "RbfNetwork::EvaluateBatch(): points have "
                                              << points.rows() << " rows, expected " << dim_);
  VFA_THROW_UNLESS(points.allFinite(), "RbfNetwork::EvaluateBatch(): points are not finite");
  VFA_THROW_UNLESS(threads >= 1,
                   "RbfNetwork::EvaluateBatch(): threads is " << threads << ", expected >= 1");
  const Eigen::Index m = points.cols();
  values->resize(m);
  // Blocks of points, so that a thread fetches its next index once per block.
  constexpr Eigen::Index kPoints = 64;
  const int blocks = static_cast<int>((m + kPoints - 1) / kPoints);
  ParallelFor(
      blocks, threads, [this] { return Eigen::VectorXd(dim_); },
      [&](Eigen::VectorXd& u, int block) {
        const Eigen::Index end = std::min(m, (block + 1) * kPoints);
        for (Eigen::Index j = block * kPoints; j < end; ++j) {
          u = ((points.col(j) - input_offset_).array() * input_scale_.array()).matrix();
          (*values)(j) = EvaluateFeature(u.data());
        }
      });
}

Eigen::VectorXd RbfNetwork::Gradient(const Eigen::VectorXd& z) const {
  VFA_THROW_UNLESS(z.size() == dim_,
                   "RbfNetwork::Gradient(): z has size " << z.size() << ", expected " << dim_);
  VFA_THROW_UNLESS(z.allFinite(), "RbfNetwork::Gradient(): z is not finite");
  const Eigen::VectorXd u = ToFeatureSpace(z);
  const int n = num_neurons_;
  Eigen::ArrayXd q = Eigen::ArrayXd::Zero(n);
  Eigen::ArrayXXd diff(n, dim_);
  for (int k = 0; k < dim_; ++k) {
    diff.col(k) = u(k) - centers_.col(k).head(n).array();
    const Eigen::ArrayXd prec =
        precision_.col(shape_ == Shape::kIsotropic ? 0 : k).head(n).array();
    q += diff.col(k).square() * prec;
  }
  const Eigen::ArrayXd e = weights_.head(n).array() * (-q).exp();
  Eigen::VectorXd grad(dim_);
  for (int k = 0; k < dim_; ++k) {
    const Eigen::ArrayXd prec =
        precision_.col(shape_ == Shape::kIsotropic ? 0 : k).head(n).array();
    // d/du_k exp(-prec (u_k - mu_k)^2) = -2 prec (u_k - mu_k) exp(.)
    grad(k) = -2.0 * (e * prec * diff.col(k)).sum() * input_scale_(k);
  }
  return grad;
}

void RbfNetwork::ParameterJacobian(
    const Eigen::Ref<const Eigen::MatrixXd>& points,
    Eigen::Ref<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> jacobian)
    const {
  VFA_THROW_UNLESS(points.rows() == dim_, "RbfNetwork::ParameterJacobian(): points have "
                                              << points.rows() << " rows, expected " << dim_);
  VFA_THROW_UNLESS(jacobian.rows() == points.cols() && jacobian.cols() == num_parameters(),
                   "RbfNetwork::ParameterJacobian(): jacobian is "
                       << jacobian.rows() << " x " << jacobian.cols() << ", expected "
                       << points.cols() << " x " << num_parameters());
  VFA_THROW_UNLESS(points.allFinite(), "RbfNetwork::ParameterJacobian(): points are not finite");
  const int n = num_neurons_;
  const int s = sigma_size();
  const int block = parameters_per_neuron();
  // Per-neuron constants: 1 / sigma^2 and 1 / sigma^3 for each width entry.
  const Eigen::ArrayXXd sig = sigmas_.topRows(n).array();
  const Eigen::ArrayXXd inv_s2 = sig.square().inverse();
  const Eigen::ArrayXXd inv_s3 = inv_s2 / sig;
  Eigen::ArrayXXd diff(n, dim_);
  Eigen::ArrayXd q(n), g(n), e(n);
  Eigen::VectorXd u(dim_);
  for (Eigen::Index p = 0; p < points.cols(); ++p) {
    u = ((points.col(p) - input_offset_).array() * input_scale_.array()).matrix();
    q.setZero();
    for (int k = 0; k < dim_; ++k) {
      diff.col(k) = u(k) - centers_.col(k).head(n).array();
      q += diff.col(k).square() * precision_.col(shape_ == Shape::kIsotropic ? 0 : k).head(n).array();
    }
    g = (-q).exp();
    e = weights_.head(n).array() * g;
    double* row = &jacobian(p, 0);
    for (int i = 0; i < n; ++i) {
      double* out = row + static_cast<std::ptrdiff_t>(i) * block;
      if (shape_ == Shape::kIsotropic) {
        double r2 = 0.0;
        for (int k = 0; k < dim_; ++k) {
          out[k] = e(i) * diff(i, k) * inv_s2(i, 0);  // eq. 19
          r2 += diff(i, k) * diff(i, k);
        }
        out[dim_] = e(i) * r2 * inv_s3(i, 0);  // eq. 20 (see ParameterGradient)
      } else {
        for (int k = 0; k < dim_; ++k) {
          out[k] = e(i) * diff(i, k) * inv_s2(i, k);
          out[dim_ + k] = e(i) * diff(i, k) * diff(i, k) * inv_s3(i, k);
        }
      }
      out[dim_ + s] = g(i);       // eq. 21
      out[dim_ + s + 1] = -1.0;  // eq. 22
    }
  }
}

Eigen::VectorXd RbfNetwork::GaussianFactors(const Eigen::VectorXd& z) const {
  VFA_THROW_UNLESS(z.size() == dim_, "RbfNetwork::GaussianFactors(): z has size "
                                         << z.size() << ", expected " << dim_);
  VFA_THROW_UNLESS(z.allFinite(), "RbfNetwork::GaussianFactors(): z is not finite");
  const Eigen::VectorXd u = ToFeatureSpace(z);
  Eigen::VectorXd factors(num_neurons_);
  for (int i = 0; i < num_neurons_; ++i) factors(i) = std::exp(-Exponent(i, u));
  return factors;
}

double RbfNetwork::Exponent(int i, const Eigen::VectorXd& u) const {
  const Eigen::ArrayXd diff = u.array() - centers_.row(i).transpose().array();
  return shape_ == Shape::kIsotropic ? diff.square().sum() * precision_(i, 0)
                                     : (diff.square() * precision_.row(i).transpose().array()).sum();
}

Eigen::VectorXd RbfNetwork::ParameterGradient(const Eigen::VectorXd& z) const {
  VFA_THROW_UNLESS(z.size() == dim_, "RbfNetwork::ParameterGradient(): z has size "
                                         << z.size() << ", expected " << dim_);
  VFA_THROW_UNLESS(z.allFinite(), "RbfNetwork::ParameterGradient(): z is not finite");
  const Eigen::VectorXd u = ToFeatureSpace(z);
  const int block = parameters_per_neuron();
  const int s = sigma_size();
  Eigen::VectorXd grad(num_parameters());
  for (int i = 0; i < num_neurons_; ++i) {
    const Eigen::ArrayXd diff = u.array() - centers_.row(i).transpose().array();
    const Eigen::ArrayXd sig = sigmas_.row(i).transpose().array();
    const double g = std::exp(-Exponent(i, u));
    const double e = weights_(i) * g;
    auto out = grad.segment(i * block, block);
    if (shape_ == Shape::kIsotropic) {
      out.head(dim_) = (e * diff / (sig(0) * sig(0))).matrix();           // eq. 19
      out(dim_) = e * diff.square().sum() / (sig(0) * sig(0) * sig(0));   // eq. 20 (see header)
    } else {
      out.head(dim_) = (e * diff / sig.square()).matrix();
      out.segment(dim_, s) = (e * diff.square() / sig.cube()).matrix();
    }
    out(dim_ + s) = g;       // eq. 21
    out(dim_ + s + 1) = -1;  // eq. 22
  }
  return grad;
}

double RbfNetwork::SquaredError(const Eigen::Ref<const Eigen::MatrixXd>& points,
                                const Eigen::Ref<const Eigen::VectorXd>& targets,
                                Eigen::VectorXd* gradient) const {
  VFA_THROW_UNLESS(points.rows() == dim_, "RbfNetwork::SquaredError(): points have "
                                              << points.rows() << " rows, expected " << dim_);
  VFA_THROW_UNLESS(targets.size() == points.cols(),
                   "RbfNetwork::SquaredError(): " << targets.size() << " targets for "
                                                  << points.cols() << " points");
  VFA_THROW_UNLESS(points.allFinite() && targets.allFinite(),
                   "RbfNetwork::SquaredError(): points or targets are not finite");
  constexpr int kStackDim = 8;  // the fixed-dimension kernels' range
  if (dim_ > kStackDim) return SquaredErrorGeneric(points, targets, gradient);
  const int total = padded_count();
  const int s = sigma_size();
  const bool want_gradient = gradient != nullptr;
  const bool diagonal = shape_ == Shape::kDiagonal;
  // Per-call scratch (not per point): the factors g_i = exp(-q_i) and squared distances of the
  // current point, and accumulators for sum_k r_k g_ik (w), sum_k r_k w_i g_ik (u_k - mu_i) (mu)
  // and its squared-distance analogue (sigma). The constant factors 1/sigma^2 and 1/sigma^3 are
  // applied once at the end. g is an Eigen array so that V's sum below is Eigen's reduction.
  Eigen::ArrayXd g(total);
  std::vector<double> scratch(static_cast<std::size_t>(total) * (1 + dim_ + s + 2), 0.0);
  const internal::SquaredErrorScratch buffers{g.data(), scratch.data(),
                                              scratch.data() + total,
                                              scratch.data() + (1 + dim_) * total,
                                              scratch.data() + (1 + dim_ + s) * total,
                                              scratch.data() + (2 + dim_ + s) * total};
  double residual_sum = 0.0;
  double cost = 0.0;
  const long stride = static_cast<long>(centers_.rows());
  double u[kStackDim];
  void (*factors)(const double*, const double*, long, int, const double*,
                  const internal::SquaredErrorScratch&) = nullptr;
  void (*accumulate)(const double*, const double*, long, int, const double*, double,
                     const internal::SquaredErrorScratch&) = nullptr;
#define VFA_RBF_CASE(D)                                                                   \
  case D:                                                                                 \
    factors = diagonal ? &internal::SquaredErrorFactorsFixedDim<D, true>                  \
                       : &internal::SquaredErrorFactorsFixedDim<D, false>;                \
    accumulate = diagonal ? &internal::SquaredErrorAccumulateFixedDim<D, true>            \
                          : &internal::SquaredErrorAccumulateFixedDim<D, false>;          \
    break;
  switch (dim_) {
    VFA_RBF_CASE(1)
    VFA_RBF_CASE(2)
    VFA_RBF_CASE(3)
    VFA_RBF_CASE(4)
    VFA_RBF_CASE(5)
    VFA_RBF_CASE(6)
    VFA_RBF_CASE(7)
    VFA_RBF_CASE(8)
    default:
      break;  // unreachable: larger dimensions took SquaredErrorGeneric
  }
#undef VFA_RBF_CASE
  for (Eigen::Index j = 0; j < points.cols(); ++j) {
    for (int k = 0; k < dim_; ++k) u[k] = (points(k, j) - input_offset_(k)) * input_scale_(k);
    factors(centers_.data(), precision_.data(), stride, total, u, buffers);
    const double value = (weights_.head(total).array() * g).sum() - threshold_sum_;
    const double r = value - targets(j);
    cost += 0.5 * r * r;
    if (!want_gradient) continue;
    residual_sum += r;
    accumulate(centers_.data(), weights_.data(), stride, total, u, r, buffers);
  }
  if (want_gradient) {
    const Eigen::Map<const Eigen::ArrayXXd> acc_mu(buffers.acc_mu, total, dim_);
    const Eigen::Map<const Eigen::ArrayXXd> acc_sigma(buffers.acc_sigma, total, s);
    const Eigen::Map<const Eigen::ArrayXd> acc_w(buffers.acc_w, total);
    WriteSquaredErrorGradient(acc_mu, acc_sigma, acc_w, residual_sum, gradient);
  }
  return cost;
}

void RbfNetwork::WriteSquaredErrorGradient(const Eigen::Ref<const Eigen::ArrayXXd>& acc_mu,
                                           const Eigen::Ref<const Eigen::ArrayXXd>& acc_sigma,
                                           const Eigen::Ref<const Eigen::ArrayXd>& acc_w,
                                           double residual_sum, Eigen::VectorXd* gradient) const {
  const int block = parameters_per_neuron();
  const int s = sigma_size();
  gradient->resize(num_parameters());
  for (int i = 0; i < num_neurons_; ++i) {
    auto out = gradient->segment(i * block, block);
    for (int k = 0; k < dim_; ++k) {
      const double sig = sigmas_(i, shape_ == Shape::kIsotropic ? 0 : k);
      out(k) = acc_mu(i, k) / (sig * sig);
    }
    for (int k = 0; k < s; ++k) {
      const double sig = sigmas_(i, k);
      out(dim_ + k) = acc_sigma(i, k) / (sig * sig * sig);
    }
    out(dim_ + s) = acc_w(i);
    out(dim_ + s + 1) = -residual_sum;
  }
}

// Inputs beyond 8 dimensions (no fixed-dimension kernel): Eigen array code, same sums.
double RbfNetwork::SquaredErrorGeneric(const Eigen::Ref<const Eigen::MatrixXd>& points,
                                       const Eigen::Ref<const Eigen::VectorXd>& targets,
                                       Eigen::VectorXd* gradient) const {
  const int total = padded_count();
  const int s = sigma_size();
  Eigen::ArrayXd g(total), dist2(total);
  Eigen::ArrayXXd acc_mu, acc_sigma;
  Eigen::ArrayXd acc_w;
  const bool want_gradient = gradient != nullptr;
  if (want_gradient) {
    acc_mu = Eigen::ArrayXXd::Zero(total, dim_);
    acc_sigma = Eigen::ArrayXXd::Zero(total, s);
    acc_w = Eigen::ArrayXd::Zero(total);
  }
  double residual_sum = 0.0;
  double cost = 0.0;
  Eigen::VectorXd u(dim_);
  Eigen::ArrayXd e(total), diff(total), q(total);
  for (Eigen::Index j = 0; j < points.cols(); ++j) {
    u = ((points.col(j) - input_offset_).array() * input_scale_.array()).matrix();
    dist2.setZero();
    g.setZero();
    for (int k = 0; k < dim_; ++k) {
      const auto d2 = (centers_.col(k).head(total).array() - u(k)).square();
      if (shape_ == Shape::kIsotropic) {
        dist2 += d2;
      } else {
        g += d2 * precision_.col(k).head(total).array();
      }
    }
    if (shape_ == Shape::kIsotropic) g = dist2 * precision_.col(0).head(total).array();
    q = g;
    internal::ExpNegativeInPlace(total, g.data());
    g = (q > internal::kNegligibleExponent).select(0.0, g);
    const double value = (weights_.head(total).array() * g).sum() - threshold_sum_;
    const double r = value - targets(j);
    cost += 0.5 * r * r;
    if (!want_gradient) continue;
    residual_sum += r;
    acc_w += r * g;
    e = r * weights_.head(total).array() * g;
    for (int k = 0; k < dim_; ++k) {
      diff = u(k) - centers_.col(k).head(total).array();
      acc_mu.col(k) += e * diff;
      if (shape_ == Shape::kDiagonal) acc_sigma.col(k) += e * diff.square();
    }
    if (shape_ == Shape::kIsotropic) acc_sigma.col(0) += e * dist2;
  }
  if (want_gradient) WriteSquaredErrorGradient(acc_mu, acc_sigma, acc_w, residual_sum, gradient);
  return cost;
}

Eigen::VectorXd RbfNetwork::parameters() const {
  const int block = parameters_per_neuron();
  const int s = sigma_size();
  Eigen::VectorXd params(num_parameters());
  for (int i = 0; i < num_neurons_; ++i) {
    auto out = params.segment(i * block, block);
    out.head(dim_) = centers_.row(i).transpose();
    out.segment(dim_, s) = sigmas_.row(i).transpose();
    out(dim_ + s) = weights_(i);
    out(dim_ + s + 1) = thresholds_(i);
  }
  return params;
}

void RbfNetwork::set_parameters(const Eigen::VectorXd& params) {
  VFA_THROW_UNLESS(params.size() == num_parameters(), "RbfNetwork::set_parameters(): size "
                                                          << params.size() << ", expected "
                                                          << num_parameters());
  VFA_THROW_UNLESS(params.allFinite(), "RbfNetwork::set_parameters(): parameters are not finite");
  const int block = parameters_per_neuron();
  const int s = sigma_size();
  for (int i = 0; i < num_neurons_; ++i) {
    VFA_THROW_UNLESS((params.segment(i * block + dim_, s).array() > 0.0).all(),
                     "RbfNetwork::set_parameters(): sigma of neuron " << i << " is not > 0");
  }
  for (int i = 0; i < num_neurons_; ++i) {
    const auto in = params.segment(i * block, block);
    centers_.row(i) = in.head(dim_).transpose();
    sigmas_.row(i) = in.segment(dim_, s).transpose();
    weights_(i) = in(dim_ + s);
    thresholds_(i) = in(dim_ + s + 1);
    UpdatePrecision(i);
  }
  RecomputeThresholdSum();
}

// A plain loop in index order: the same sum AddNeuron accumulates, so a network's value never
// depends on whether it was built neuron by neuron, loaded or given new parameters (Eigen's
// vectorised sum() would reassociate depending on the array's alignment).
void RbfNetwork::RecomputeThresholdSum() {
  threshold_sum_ = 0.0;
  for (int i = 0; i < num_neurons_; ++i) threshold_sum_ += thresholds_(i);
}

}  // namespace vfa
