#pragma once

#include <string>

#include <Eigen/Core>

#include "vfa/types.h"

namespace vfa {

/// The paper's radial-basis value function (Buck, Beetz & Schmitt 2002, eq. 5-6):
///
///   V(z) = sum_i phi_i(u),   phi_i(u) = w_i exp(-|u - mu_i|^2 / (2 sigma_i^2)) - theta_i,
///
/// evaluated in the network's *feature space* u = (z - input_offset) .* input_scale. The scaling
/// defaults to the identity; `set_input_scaling(box)` maps a box to [0, 1]^d as in the paper's
/// figure 5, and it is saved with the model. Centres mu_i and widths sigma_i live in feature space.
///
/// Two shapes:
/// - `Shape::kIsotropic`: one sigma per neuron, d + 3 parameters per neuron (the paper);
/// - `Shape::kDiagonal`: one sigma per dimension, the exponent being
///   sum_k (u_k - mu_ik)^2 / (2 sigma_ik^2), 2d + 2 parameters per neuron (the paper's "ellipsoid"
///   future work).
///
/// **Parameter order** (of `parameters()`, `set_parameters()` and `ParameterGradient()`): neuron
/// after neuron, each block being [mu_i (d entries), sigma_i (1 or d entries), w_i, theta_i].
/// sigma is the width itself (not its logarithm); trainers that need an unconstrained parameter
/// use `RbfFitObjective`, which trains log sigma.
///
/// Storage is structure-of-arrays (one contiguous array per input dimension across neurons,
/// padded to the SIMD width) so `EvaluateBatch` vectorises over neurons; no evaluation method
/// allocates per point, and single-point `Evaluate` does not allocate at all.
///
/// Thread safety: const methods may be called concurrently.
class RbfNetwork {
 public:
  enum class Shape { kIsotropic, kDiagonal };

  /// An empty network on R^dim. @throws std::invalid_argument if dim < 1.
  explicit RbfNetwork(int dim, Shape shape = Shape::kIsotropic);

  int dim() const { return dim_; }
  Shape shape() const { return shape_; }
  int num_neurons() const { return num_neurons_; }
  /// Entries of sigma per neuron: 1 (isotropic) or dim (diagonal).
  int sigma_size() const { return shape_ == Shape::kIsotropic ? 1 : dim_; }
  /// d + 3 (isotropic) or 2d + 2 (diagonal).
  int parameters_per_neuron() const { return dim_ + sigma_size() + 2; }
  int num_parameters() const { return num_neurons_ * parameters_per_neuron(); }

  /// Feature space u = (z - offset) .* scale. @throws std::invalid_argument on wrong sizes,
  /// non-finite entries or a zero scale.
  void set_input_scaling(const Eigen::VectorXd& offset, const Eigen::VectorXd& scale);
  /// Maps `box` onto [0, 1]^d. @throws std::invalid_argument if the box is invalid or flat.
  void set_input_scaling(const Box& box);
  const Eigen::VectorXd& input_offset() const { return input_offset_; }
  const Eigen::VectorXd& input_scale() const { return input_scale_; }
  /// u = (z - offset) .* scale.
  Eigen::VectorXd ToFeatureSpace(const Eigen::VectorXd& z) const;

  /// Appends a neuron and returns its index. mu (size dim) and sigma (size sigma_size(), all > 0)
  /// are in feature space. @throws std::invalid_argument on wrong sizes, sigma <= 0 or
  /// non-finite values.
  int AddNeuron(const Eigen::VectorXd& mu, const Eigen::VectorXd& sigma, double w, double theta);
  /// Removes neuron `index`; later neurons move down by one. @throws std::invalid_argument if
  /// the index is out of range.
  void RemoveNeuron(int index);
  /// Room for `capacity` neurons, so that adding up to that many does not reallocate (as
  /// std::vector::reserve; values do not depend on it). Never shrinks.
  void Reserve(int capacity);

  Eigen::VectorXd center(int index) const;  ///< mu_i, feature space.
  Eigen::VectorXd sigma(int index) const;   ///< sigma_i, size sigma_size().
  double weight(int index) const;           ///< w_i.
  /// Replaces every w_i (size num_neurons()); centres, widths and thresholds stay.
  /// @throws std::invalid_argument on a wrong size or a non-finite entry; unchanged then.
  void set_weights(const Eigen::VectorXd& weights);
  double threshold(int index) const;        ///< theta_i.
  /// Sum of all theta_i: the constant the thresholds subtract from V.
  double threshold_sum() const { return threshold_sum_; }

  /// V(z). @throws std::invalid_argument if z has the wrong size or is not finite.
  double Evaluate(const Eigen::VectorXd& z) const;
  /// V(z) for any vector expression (a column of a matrix, a segment, a map): no copy when the
  /// expression is contiguous.
  template <typename Derived>
  double Evaluate(const Eigen::MatrixBase<Derived>& z) const {
    return EvaluateRef(z);
  }

  /// values(j) = V(points.col(j)) for a dim x m matrix (one point per column). `values` is
  /// resized to m. @throws std::invalid_argument on a size mismatch, a null output or a
  /// non-finite point.
  void EvaluateBatch(const Eigen::MatrixXd& points, Eigen::VectorXd* values) const;
  /// EvaluateBatch with the points shared among `threads` threads. Each point's sum is computed
  /// alone, so the values are the one-thread call's, bit for bit, for every thread count.
  /// @throws std::invalid_argument as EvaluateBatch, or unless threads >= 1.
  void EvaluateBatch(const Eigen::MatrixXd& points, Eigen::VectorXd* values, int threads) const;
  /// EvaluateBatch for any matrix expression (a block of columns, a map).
  template <typename Derived>
  void EvaluateBatch(const Eigen::MatrixBase<Derived>& points, Eigen::VectorXd* values) const {
    EvaluateBatchRef(points, values);
  }

  /// dV/dz at z (raw input coordinates, i.e. the chain rule through the scaling is applied).
  Eigen::VectorXd Gradient(const Eigen::VectorXd& z) const;

  /// The Gaussian factor exp(-|u - mu_i|^2 / (2 sigma_i^2)) of every neuron at z (u: z in
  /// feature space), in [0, 1]: how much neuron i takes part at z.
  Eigen::VectorXd GaussianFactors(const Eigen::VectorXd& z) const;

  /// dV/dparameters at z, in the parameter order documented above (paper eq. 19-22 without the
  /// residual factor). Note: eq. 20 as printed carries an extra 1/2; the derivative of
  /// exp(-r^2 / (2 sigma^2)) with respect to sigma is exp(.) r^2 / sigma^3, which is what this
  /// returns (checked against central differences in the tests).
  Eigen::VectorXd ParameterGradient(const Eigen::VectorXd& z) const;

  /// ParameterGradient at every column of `points`, as the rows of *jacobian (points.cols() x
  /// num_parameters(), row-major: the layout of a least-squares Jacobian). One pass with no
  /// allocation per point. @throws std::invalid_argument on a size mismatch or non-finite points.
  void ParameterJacobian(
      const Eigen::Ref<const Eigen::MatrixXd>& points,
      Eigen::Ref<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> jacobian)
      const;

  /// E = 1/2 sum_k (V(points.col(k)) - targets(k))^2 (eq. 7) and, if `gradient` is non-null,
  /// dE/dparameters (eq. 19-22 summed over the patterns), in one fused pass. A Gaussian factor
  /// below exp(-700) = 1e-304 counts as 0 here (its products would be subnormal numbers, which
  /// are slow on x86; rbf_kernel.h kNegligibleExponent).
  /// @throws std::invalid_argument on a size mismatch or non-finite inputs.
  double SquaredError(const Eigen::Ref<const Eigen::MatrixXd>& points,
                      const Eigen::Ref<const Eigen::VectorXd>& targets,
                      Eigen::VectorXd* gradient = nullptr) const;

  /// All parameters, in the documented order (size num_parameters()).
  Eigen::VectorXd parameters() const;
  /// Replaces all parameters. @throws std::invalid_argument on a wrong size, a non-finite entry
  /// or a sigma <= 0; the network is unchanged then.
  void set_parameters(const Eigen::VectorXd& params);

  /// Writes the model (format `vfa-rbf-network` version 1, docs/model_format.md) atomically.
  /// @throws std::runtime_error naming the path if it cannot be written.
  void Save(const std::string& path) const;
  /// Reads a model written by Save. @throws std::runtime_error naming the file and the problem
  /// if it is missing, truncated, corrupt or of another format version.
  static RbfNetwork Load(const std::string& path);

  /// The text of the saved format (what Save writes) and its parser (what Load reads).
  /// `source` names the origin in error messages.
  std::string ToText() const;
  static RbfNetwork FromText(const std::string& text, const std::string& source);

 private:
  double EvaluateRef(const Eigen::Ref<const Eigen::VectorXd>& z) const;
  // q_i = |u - mu_i|^2 / (2 sigma_i^2) at a feature-space point u (scalar reference code).
  double Exponent(int i, const Eigen::VectorXd& u) const;
  void EvaluateBatchRef(const Eigen::Ref<const Eigen::MatrixXd>& points, Eigen::VectorXd* values,
                        int threads = 1) const;
  double SquaredErrorGeneric(const Eigen::Ref<const Eigen::MatrixXd>& points,
                             const Eigen::Ref<const Eigen::VectorXd>& targets,
                             Eigen::VectorXd* gradient) const;
  // Scales SquaredError's accumulators into the gradient (1/sigma^2, 1/sigma^3; eq. 19-22).
  void WriteSquaredErrorGradient(const Eigen::Ref<const Eigen::ArrayXXd>& acc_mu,
                                 const Eigen::Ref<const Eigen::ArrayXXd>& acc_sigma,
                                 const Eigen::Ref<const Eigen::ArrayXd>& acc_w,
                                 double residual_sum, Eigen::VectorXd* gradient) const;
  double EvaluateFeature(const double* u) const;
  void CheckIndex(int index, const char* method) const;
  void UpdatePrecision(int index);
  void RecomputeThresholdSum();
  int padded_count() const;

  int dim_;
  Shape shape_;
  int num_neurons_ = 0;
  Eigen::VectorXd input_offset_;
  Eigen::VectorXd input_scale_;
  // Rows are neurons (capacity rows; rows >= num_neurons_ are zero padding with w = 0, so the
  // kernels can run over whole SIMD packets). Column k is input dimension k, contiguous over
  // neurons, which is what vectorising over neurons wants.
  Eigen::MatrixXd centers_;    // capacity x dim
  Eigen::MatrixXd sigmas_;     // capacity x sigma_size
  Eigen::MatrixXd precision_;  // capacity x sigma_size: 1 / (2 sigma^2)
  Eigen::VectorXd weights_;    // capacity
  Eigen::VectorXd thresholds_; // capacity
  double threshold_sum_ = 0.0;
};

const char* ToString(RbfNetwork::Shape shape);
/// Parses "isotropic" or "diagonal". @throws std::invalid_argument otherwise.
RbfNetwork::Shape RbfShapeFromString(const std::string& name);

}  // namespace vfa
