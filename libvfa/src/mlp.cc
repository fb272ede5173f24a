#include "vfa/mlp.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "vfa/assert.h"

namespace vfa {
namespace {

// In place: z -> act(z).
void Apply(Activation activation, Eigen::MatrixXd* z) {
  switch (activation) {
    case Activation::kTanh: {
      // tanh(x) = (e^{2x} - 1) / (e^{2x} + 1) through Eigen's vectorised exp: Eigen 3.4 has no
      // vectorised tanh for double, and libm's scalar tanh was a fifth of the training time.
      // Clamping to +-20 avoids inf / inf; tanh(20) = 1 - 8e-18 rounds to 1 in double anyway.
      // The absolute error is ~1e-16 (the cancellation in e^{2x} - 1 near 0). In place, no
      // temporary: the batched forward pass was dominated by allocating and touching them.
      auto e = z->array();  // a view: assignments write into *z (coefficient-wise, no alias)
      e = (2.0 * e.max(-20.0).min(20.0)).exp();
      e = (e - 1.0) / (e + 1.0);
      break;
    }
    case Activation::kLogistic:
      *z = (1.0 / (1.0 + (-z->array()).exp())).matrix();
      break;
    case Activation::kLinear:
      break;
  }
}

// act'(z) expressed through a = act(z) (all three activations allow it).
Eigen::ArrayXXd DerivativeFromOutput(Activation activation, const Eigen::MatrixXd& a) {
  switch (activation) {
    case Activation::kTanh:
      return 1.0 - a.array().square();
    case Activation::kLogistic:
      return a.array() * (1.0 - a.array());
    case Activation::kLinear:
      break;
  }
  return Eigen::ArrayXXd::Ones(a.rows(), a.cols());
}

// Matrix products are Eigen's ordinary (blocked GEMM) products. They used to be lazyProduct only:
// vfa's exported EIGEN_MALLOC_ALREADY_ALIGNED=1 made GEMM's heap packing buffer under-aligned
// for AVX stores and crashed; libvfa/CMakeLists.txt now sets it to 0. mlp_benchmark measures
// the batched pass against a per-sample loop (docs/learned_projections.md).

// sum_j lhs.col(j) rhs.col(j)^T over all columns (the weight gradient delta a^T): one GEMM.
void AccumulateOuterProducts(const Eigen::MatrixXd& lhs, const Eigen::MatrixXd& rhs,
                             Eigen::Map<Eigen::MatrixXd>* out) {
  out->noalias() = lhs * rhs.transpose();
}

void CheckNormalization(const char* method, int size, CRef offset, CRef scale) {
  VFA_THROW_UNLESS(offset.size() == size && scale.size() == size,
                   "Mlp::" << method << "(): offset and scale have sizes " << offset.size()
                           << " and " << scale.size() << ", expected " << size);
  VFA_THROW_UNLESS(offset.allFinite() && scale.allFinite() && (scale.array() > 0).all(),
                   "Mlp::" << method << "(): offsets must be finite and scales finite and > 0");
}

}  // namespace

std::string ToString(Activation value) {
  switch (value) {
    case Activation::kTanh:
      return "tanh";
    case Activation::kLogistic:
      return "logistic";
    case Activation::kLinear:
      return "linear";
  }
  return "unknown";
}

Activation ActivationFromString(std::string_view name) {
  for (Activation a : {Activation::kTanh, Activation::kLogistic, Activation::kLinear}) {
    if (name == ToString(a)) return a;
  }
  VFA_THROW_UNLESS(false, "ActivationFromString(): unknown activation '"
                              << name << "', expected tanh, logistic or linear");
  return Activation::kLinear;
}

bool Mlp::Options::IsValid(std::string* error) const {
  std::ostringstream out;
  if (layer_sizes.size() < 2) {
    out << "layer_sizes has " << layer_sizes.size() << " entries, expected >= 2 (input, output)";
  } else {
    for (std::size_t l = 0; l < layer_sizes.size(); ++l) {
      if (layer_sizes[l] < 1) {
        out << "layer_sizes[" << l << "] is " << layer_sizes[l] << ", expected >= 1";
        break;
      }
    }
  }
  if (out.str().empty()) return true;
  if (error != nullptr) *error = out.str();
  return false;
}

Mlp::Mlp(Options options) : options_(std::move(options)) {
  std::string error;
  VFA_THROW_UNLESS(options_.IsValid(&error), "Mlp::Mlp(): invalid options: " << error);
  const std::vector<int>& sizes = options_.layer_sizes;
  for (std::size_t l = 1; l < sizes.size(); ++l) {
    weights_.push_back(Eigen::MatrixXd::Zero(sizes[l], sizes[l - 1]));
    biases_.push_back(Eigen::VectorXd::Zero(sizes[l]));
    num_parameters_ += sizes[l] * sizes[l - 1] + sizes[l];
  }
  input_offset_ = Eigen::VectorXd::Zero(input_size());
  input_scale_ = Eigen::VectorXd::Ones(input_size());
  output_offset_ = Eigen::VectorXd::Zero(output_size());
  output_scale_ = Eigen::VectorXd::Ones(output_size());
}

Activation Mlp::ActivationOf(int layer) const {
  return layer == num_layers() ? options_.output_activation : options_.hidden_activation;
}

void Mlp::Initialize(Rng* rng) {
  VFA_THROW_UNLESS(rng != nullptr, "Mlp::Initialize(): rng is null");
  for (std::size_t l = 0; l < weights_.size(); ++l) {
    Eigen::MatrixXd& w = weights_[l];
    const double limit = std::sqrt(6.0 / static_cast<double>(w.rows() + w.cols()));
    for (Eigen::Index j = 0; j < w.cols(); ++j) {
      for (Eigen::Index i = 0; i < w.rows(); ++i) w(i, j) = Uniform(-limit, limit, rng);
    }
    biases_[l].setZero();
  }
}

Eigen::VectorXd Mlp::parameters() const {
  Eigen::VectorXd theta(num_parameters_);
  Eigen::Index k = 0;
  for (std::size_t l = 0; l < weights_.size(); ++l) {
    theta.segment(k, weights_[l].size()) = weights_[l].reshaped();
    k += weights_[l].size();
    theta.segment(k, biases_[l].size()) = biases_[l];
    k += biases_[l].size();
  }
  return theta;
}

void Mlp::set_parameters(CRef parameters) {
  VFA_THROW_UNLESS(parameters.size() == num_parameters_,
                   "Mlp::set_parameters(): " << parameters.size() << " parameters, expected "
                                             << num_parameters_);
  VFA_THROW_UNLESS(parameters.allFinite(), "Mlp::set_parameters(): parameters are not finite");
  Eigen::Index k = 0;
  for (std::size_t l = 0; l < weights_.size(); ++l) {
    weights_[l].reshaped() = parameters.segment(k, weights_[l].size());
    k += weights_[l].size();
    biases_[l] = parameters.segment(k, biases_[l].size());
    k += biases_[l].size();
  }
}

void Mlp::set_input_normalization(CRef offset, CRef scale) {
  CheckNormalization("set_input_normalization", input_size(), offset, scale);
  input_offset_ = offset;
  input_scale_ = scale;
}

void Mlp::set_output_normalization(CRef offset, CRef scale) {
  CheckNormalization("set_output_normalization", output_size(), offset, scale);
  output_offset_ = offset;
  output_scale_ = scale;
}

void Mlp::FitNormalization(const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& outputs,
                           double min_scale) {
  VFA_THROW_UNLESS(inputs.rows() == input_size() && outputs.rows() == output_size(),
                   "Mlp::FitNormalization(): data have " << inputs.rows() << " and "
                                                         << outputs.rows() << " rows, expected "
                                                         << input_size() << " and "
                                                         << output_size());
  VFA_THROW_UNLESS(inputs.cols() >= 1 && inputs.cols() == outputs.cols(),
                   "Mlp::FitNormalization(): " << inputs.cols() << " inputs and "
                                               << outputs.cols()
                                               << " outputs, expected equal counts >= 1");
  VFA_THROW_UNLESS(inputs.allFinite() && outputs.allFinite(),
                   "Mlp::FitNormalization(): data are not finite");
  VFA_THROW_UNLESS(min_scale > 0 && std::isfinite(min_scale),
                   "Mlp::FitNormalization(): min_scale must be finite and > 0");
  auto fit = [min_scale](const Eigen::MatrixXd& data, Eigen::VectorXd* offset,
                         Eigen::VectorXd* scale) {
    *offset = data.rowwise().mean();
    const Eigen::MatrixXd centered = data.colwise() - *offset;
    *scale = (centered.array().square().rowwise().sum() / static_cast<double>(data.cols()))
                 .sqrt()
                 .max(min_scale)
                 .matrix();
  };
  fit(inputs, &input_offset_, &input_scale_);
  fit(outputs, &output_offset_, &output_scale_);
}

void Mlp::ForwardNormalized(const Eigen::MatrixXd& normalized_inputs,
                            std::vector<Eigen::MatrixXd>* activations) const {
  activations->resize(weights_.size() + 1);
  (*activations)[0] = normalized_inputs;
  for (int l = 1; l <= num_layers(); ++l) {
    Eigen::MatrixXd& a = (*activations)[l];
    a.noalias() = weights_[l - 1] * (*activations)[l - 1];
    a.colwise() += biases_[l - 1];
    Apply(ActivationOf(l), &a);
  }
}

Eigen::VectorXd Mlp::Evaluate(CRef input) const {
  VFA_THROW_UNLESS(input.size() == input_size(), "Mlp::Evaluate(): input has size "
                                                     << input.size() << ", expected "
                                                     << input_size());
  Eigen::MatrixXd outputs;
  EvaluateBatch(input, &outputs);
  return outputs.col(0);
}

void Mlp::EvaluateBatch(const Eigen::MatrixXd& inputs, Eigen::MatrixXd* outputs) const {
  VFA_THROW_UNLESS(outputs != nullptr, "Mlp::EvaluateBatch(): outputs is null");
  VFA_THROW_UNLESS(inputs.rows() == input_size(), "Mlp::EvaluateBatch(): inputs have "
                                                      << inputs.rows() << " rows, expected "
                                                      << input_size());
  // Chunks of kChunk columns through all layers, with two ping-pong buffers per chunk: every
  // temporary stays small (cache-resident, served by malloc's fast path), while each layer is
  // still one matrix product over the chunk. Whole-batch buffers for 256 candidate actions made
  // the pass page-fault and spend its time in memory traffic (mlp_benchmark).
  constexpr Eigen::Index kChunk = 64;
  outputs->resize(output_size(), inputs.cols());
  Eigen::MatrixXd current, next;
  for (Eigen::Index c = 0; c < inputs.cols(); c += kChunk) {
    const Eigen::Index width = std::min(kChunk, inputs.cols() - c);
    current = (inputs.middleCols(c, width).colwise() - input_offset_).array().colwise() /
              input_scale_.array();
    for (int l = 1; l <= num_layers(); ++l) {
      next.noalias() = weights_[l - 1] * current;
      next.colwise() += biases_[l - 1];
      Apply(ActivationOf(l), &next);
      current.swap(next);
    }
    outputs->middleCols(c, width) =
        (current.array().colwise() * output_scale_.array()).matrix().colwise() + output_offset_;
  }
}

void Mlp::EvaluateWithInputJacobian(CRef input, Eigen::VectorXd* output,
                                    Eigen::MatrixXd* jacobian) const {
  VFA_THROW_UNLESS(output != nullptr && jacobian != nullptr,
                   "Mlp::EvaluateWithInputJacobian(): output or jacobian is null");
  VFA_THROW_UNLESS(input.size() == input_size(), "Mlp::EvaluateWithInputJacobian(): input has size "
                                                     << input.size() << ", expected "
                                                     << input_size());
  std::vector<Eigen::MatrixXd> a;
  const Eigen::MatrixXd x_n =
      ((input - input_offset_).array() / input_scale_.array()).matrix();
  ForwardNormalized(x_n, &a);
  // Forward-mode chain rule: M = d a_l / d x (raw input), starting from d x_n / d x.
  Eigen::MatrixXd m = input_scale_.cwiseInverse().asDiagonal();
  for (int l = 1; l <= num_layers(); ++l) {
    Eigen::MatrixXd product = weights_[l - 1] * m;
    const Eigen::ArrayXXd d = DerivativeFromOutput(ActivationOf(l), a[l]);
    m = (product.array().colwise() * d.col(0)).matrix();
  }
  *jacobian = output_scale_.asDiagonal() * m;
  *output = (a.back().col(0).array() * output_scale_.array()).matrix() + output_offset_;
}

void Mlp::NormalizedResidual(CRef input, CRef target, Eigen::VectorXd* residual,
                             Eigen::MatrixXd* jacobian) const {
  VFA_THROW_UNLESS(residual != nullptr, "Mlp::NormalizedResidual(): residual is null");
  VFA_THROW_UNLESS(input.size() == input_size() && target.size() == output_size(),
                   "Mlp::NormalizedResidual(): input and target have sizes "
                       << input.size() << " and " << target.size() << ", expected "
                       << input_size() << " and " << output_size());
  std::vector<Eigen::MatrixXd> a;
  ForwardNormalized(((input - input_offset_).array() / input_scale_.array()).matrix(), &a);
  *residual = a.back().col(0) -
              ((target - output_offset_).array() / output_scale_.array()).matrix();
  if (jacobian == nullptr) return;
  jacobian->resize(output_size(), num_parameters_);
  // Backpropagate all output_size unit seeds at once: column k of `delta` is dr_k / dz_l.
  Eigen::MatrixXd delta = DerivativeFromOutput(ActivationOf(num_layers()), a.back())
                              .col(0)
                              .matrix()
                              .asDiagonal();
  Eigen::Index end = num_parameters_;
  for (int l = num_layers(); l >= 1; --l) {
    const Eigen::Index rows = weights_[l - 1].rows();
    const Eigen::Index cols = weights_[l - 1].cols();
    end -= rows;
    jacobian->middleCols(end, rows) = delta.transpose();  // bias b_l
    end -= rows * cols;
    for (Eigen::Index j = 0; j < cols; ++j) {  // W_l(i, j) sits at end + i + j * rows
      jacobian->middleCols(end + j * rows, rows) = delta.transpose() * a[l - 1](j, 0);
    }
    if (l > 1) {
      const Eigen::ArrayXXd d = DerivativeFromOutput(ActivationOf(l - 1), a[l - 1]);
      Eigen::MatrixXd back = weights_[l - 1].transpose() * delta;
      delta = (back.array().colwise() * d.col(0)).matrix();
    }
  }
}

void Mlp::NormalizedResiduals(const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& targets,
                              Eigen::Ref<Eigen::VectorXd> residuals,
                              Eigen::Ref<RowMajorMatrix>* jacobian) const {
  const Eigen::Index n = inputs.cols();
  const Eigen::Index m = output_size();
  VFA_THROW_UNLESS(inputs.rows() == input_size() && targets.rows() == m && targets.cols() == n &&
                       residuals.size() == n * m,
                   "Mlp::NormalizedResiduals(): inputs " << inputs.rows() << " x " << n
                       << ", targets " << targets.rows() << " x " << targets.cols()
                       << " and " << residuals.size() << " residuals, expected " << input_size()
                       << " x n, " << m << " x n and " << m << " * n");
  VFA_THROW_UNLESS(jacobian == nullptr ||
                       ((*jacobian).rows() == n * m && (*jacobian).cols() == num_parameters_),
                   "Mlp::NormalizedResiduals(): the jacobian is " << (*jacobian).rows() << " x "
                       << (*jacobian).cols() << ", expected " << n * m << " x "
                       << num_parameters_);
  std::vector<Eigen::MatrixXd> a;
  ForwardNormalized(
      ((inputs.colwise() - input_offset_).array().colwise() / input_scale_.array()).matrix(), &a);
  const Eigen::MatrixXd r =
      a.back() - ((targets.colwise() - output_offset_).array().colwise() / output_scale_.array())
                     .matrix();
  residuals = r.reshaped();  // column-major m x n: sample by sample
  if (jacobian == nullptr) return;
  // Column c = i*m + k of `delta` is d r_k(sample i) / d z_l (z_l the pre-activation of layer
  // l): the per-sample seeds of NormalizedResidual side by side, so each layer's backward step
  // is one matrix product over all n*m seeds.
  const Eigen::MatrixXd out_derivative = DerivativeFromOutput(ActivationOf(num_layers()), a.back());
  Eigen::MatrixXd delta = Eigen::MatrixXd::Zero(m, n * m);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index k = 0; k < m; ++k) delta(k, i * m + k) = out_derivative(k, i);
  }
  Eigen::Ref<RowMajorMatrix>& j = *jacobian;
  Eigen::Index end = num_parameters_;
  for (int l = num_layers(); l >= 1; --l) {
    const Eigen::Index rows = weights_[l - 1].rows();
    const Eigen::Index cols = weights_[l - 1].cols();
    end -= rows;
    const Eigen::Index bias = end;
    end -= rows * cols;
    const Eigen::MatrixXd& previous = a[l - 1];
    for (Eigen::Index c = 0; c < n * m; ++c) {
      const Eigen::Index i = c / m;
      j.row(c).segment(bias, rows) = delta.col(c).transpose();
      for (Eigen::Index q = 0; q < cols; ++q) {  // W_l(p, q) sits at end + p + q * rows
        j.row(c).segment(end + q * rows, rows) = delta.col(c).transpose() * previous(q, i);
      }
    }
    if (l > 1) {
      Eigen::MatrixXd back = weights_[l - 1].transpose() * delta;
      const Eigen::ArrayXXd d = DerivativeFromOutput(ActivationOf(l - 1), previous);
      for (Eigen::Index i = 0; i < n; ++i) {
        back.middleCols(i * m, m).array().colwise() *= d.col(i);
      }
      delta.swap(back);
    }
  }
}

double Mlp::SquaredError(const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& targets,
                         Eigen::VectorXd* gradient) const {
  VFA_THROW_UNLESS(inputs.rows() == input_size() && targets.rows() == output_size() &&
                       inputs.cols() == targets.cols(),
                   "Mlp::SquaredError(): inputs " << inputs.rows() << " x " << inputs.cols()
                                                  << " and targets " << targets.rows() << " x "
                                                  << targets.cols() << ", expected "
                                                  << input_size() << " x n and " << output_size()
                                                  << " x n");
  std::vector<Eigen::MatrixXd> a;
  ForwardNormalized(
      ((inputs.colwise() - input_offset_).array().colwise() / input_scale_.array()).matrix(), &a);
  Eigen::MatrixXd delta =
      a.back() - ((targets.colwise() - output_offset_).array().colwise() / output_scale_.array())
                     .matrix();
  const double cost = 0.5 * delta.squaredNorm();
  if (gradient == nullptr) return cost;
  gradient->resize(num_parameters_);
  delta.array() *= DerivativeFromOutput(ActivationOf(num_layers()), a.back());
  Eigen::Index end = num_parameters_;
  for (int l = num_layers(); l >= 1; --l) {
    const Eigen::Index rows = weights_[l - 1].rows();
    const Eigen::Index cols = weights_[l - 1].cols();
    end -= rows;
    gradient->segment(end, rows) = delta.rowwise().sum();
    end -= rows * cols;
    Eigen::Map<Eigen::MatrixXd> weight_gradient(gradient->data() + end, rows, cols);
    AccumulateOuterProducts(delta, a[l - 1], &weight_gradient);
    if (l > 1) {
      Eigen::MatrixXd back = weights_[l - 1].transpose() * delta;
      back.array() *= DerivativeFromOutput(ActivationOf(l - 1), a[l - 1]);
      delta.swap(back);
    }
  }
  return cost;
}

}  // namespace vfa
