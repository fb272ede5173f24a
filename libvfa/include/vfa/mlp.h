#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "vfa/random.h"
#include "vfa/types.h"

namespace vfa {

/// Activation function of one MLP layer.
enum class Activation {
  kTanh,      ///< tanh(x): the default for hidden layers.
  kLogistic,  ///< 1 / (1 + exp(-x)).
  kLinear,    ///< x: the default for the output layer.
};
std::string ToString(Activation value);  ///< "tanh" | "logistic" | "linear"
/// Parses ToString's names. @throws std::invalid_argument naming the valid ones otherwise.
Activation ActivationFromString(std::string_view name);

/// A fully connected multilayer perceptron y = f(x) (the paper's "multi layer neural networks",
/// section 2, refs. [6, 13]), evaluated on Eigen matrices with one sample per column.
///
/// Normalisation (part of the model, saved with it): the network core sees the normalised input
/// x_n = (x - input_offset) / input_scale and its last layer produces a normalised output y_n;
/// the model's output is y = output_offset + output_scale * y_n (all componentwise). The defaults
/// are offset 0 and scale 1; FitNormalization sets them to the mean and standard deviation of a
/// data set, so every input and output dimension has unit spread whatever its physical unit.
/// Training residuals (MlpFitObjective, SquaredError) are measured in normalised output units.
///
/// Parameters (flat vector, parameters()/set_parameters()): for each layer l = 1..L in order,
/// the weight matrix W_l (size_l x size_{l-1}, column-major), then the bias b_l (size_l).
/// Layer l computes a_l = act_l(W_l a_{l-1} + b_l) with a_0 = x_n and y_n = a_L.
///
/// Thread-safety: const methods are thread-safe (no mutable state).
class Mlp {
 public:
  struct Options {
    /// Sizes of all layers, input first and output last (at least two entries, all >= 1).
    std::vector<int> layer_sizes = {1, 16, 1};
    Activation hidden_activation = Activation::kTanh;  ///< Every layer but the last.
    Activation output_activation = Activation::kLinear;

    bool IsValid(std::string* error) const;
  };

  /// An MLP with all parameters zero and identity normalisation; call Initialize(rng) or
  /// set_parameters before use. @throws std::invalid_argument unless options.IsValid().
  explicit Mlp(Options options);

  const Options& options() const { return options_; }
  int input_size() const { return options_.layer_sizes.front(); }
  int output_size() const { return options_.layer_sizes.back(); }
  int num_layers() const { return static_cast<int>(weights_.size()); }  ///< L (weight layers).
  int num_parameters() const { return num_parameters_; }

  /// Glorot-uniform weights (W_l entries uniform in +-sqrt(6 / (size_l + size_{l-1})), Glorot &
  /// Bengio 2010) and zero biases, drawn from `rng` in parameter order. @throws if rng is null.
  void Initialize(Rng* rng);

  Eigen::VectorXd parameters() const;
  /// @throws std::invalid_argument on a size mismatch or non-finite entries.
  void set_parameters(CRef parameters);

  /// @throws std::invalid_argument on a size mismatch, non-finite entries or scale <= 0.
  void set_input_normalization(CRef offset, CRef scale);
  void set_output_normalization(CRef offset, CRef scale);
  const Eigen::VectorXd& input_offset() const { return input_offset_; }
  const Eigen::VectorXd& input_scale() const { return input_scale_; }
  const Eigen::VectorXd& output_offset() const { return output_offset_; }
  const Eigen::VectorXd& output_scale() const { return output_scale_; }
  /// Sets offsets to the per-dimension mean and scales to the standard deviation of `inputs`
  /// (input_size x n) and `outputs` (output_size x n). A dimension whose deviation is below
  /// min_scale (e.g. constant) gets scale max(deviation, min_scale) [same unit as the data].
  /// @throws std::invalid_argument on size mismatches, n < 1, non-finite data or min_scale <= 0.
  void FitNormalization(const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& outputs,
                        double min_scale = 1e-12);

  /// y = f(x). @throws std::invalid_argument if x has the wrong size.
  Eigen::VectorXd Evaluate(CRef input) const;
  /// Batched f: inputs input_size x n, *outputs resized to output_size x n. The hot path: one
  /// matrix product per layer. @throws std::invalid_argument on a size mismatch or null output.
  void EvaluateBatch(const Eigen::MatrixXd& inputs, Eigen::MatrixXd* outputs) const;

  /// f(x) and its input Jacobian df/dx (output_size x input_size, raw units on both sides).
  /// @throws std::invalid_argument on a size mismatch or null outputs.
  void EvaluateWithInputJacobian(CRef input, Eigen::VectorXd* output,
                                 Eigen::MatrixXd* jacobian) const;

  /// The normalised residual r = (f(x) - target) / output_scale of one sample and, if jacobian
  /// is non-null, dr/dtheta (output_size x num_parameters, parameter order above).
  /// @throws std::invalid_argument on size mismatches.
  void NormalizedResidual(CRef input, CRef target, Eigen::VectorXd* residual,
                          Eigen::MatrixXd* jacobian) const;

  /// Row-major, as LeastSquaresObjective::RowMajorMatrix (the Ceres dense-block layout).
  using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  /// NormalizedResidual for every column at once (one batched forward and backward pass):
  /// residuals (output_size * n entries) stacks r_i by sample (entries i*m .. i*m+m-1, m =
  /// output_size()), and *jacobian, if non-null, gets dr_i/dtheta in rows i*m .. i*m+m-1
  /// (n*m x num_parameters, row-major). @throws std::invalid_argument on size mismatches.
  void NormalizedResiduals(const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& targets,
                           Eigen::Ref<Eigen::VectorXd> residuals,
                           Eigen::Ref<RowMajorMatrix>* jacobian) const;

  /// 1/2 sum_i |(f(x_i) - y_i) / output_scale|^2 over the columns of inputs / targets and, if
  /// gradient is non-null, its gradient with respect to parameters() (batched backpropagation).
  /// @throws std::invalid_argument on size mismatches.
  double SquaredError(const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& targets,
                      Eigen::VectorXd* gradient) const;

  /// Saves in the versioned, checksummed text format of docs/learned_projections.md, atomically.
  /// @throws std::runtime_error naming the path on an I/O failure.
  void Save(const std::string& path) const;
  /// @throws std::runtime_error with "<path>: line N: <problem>" on a missing, corrupt or
  /// unsupported file.
  static Mlp Load(const std::string& path);
  std::string ToText() const;
  static Mlp FromText(const std::string& text, const std::string& source);

 private:
  // Layer activations a_0..a_L for a batch of normalised inputs (columns).
  void ForwardNormalized(const Eigen::MatrixXd& normalized_inputs,
                         std::vector<Eigen::MatrixXd>* activations) const;
  Activation ActivationOf(int layer) const;

  Options options_;
  int num_parameters_ = 0;
  std::vector<Eigen::MatrixXd> weights_;  // weights_[l-1] = W_l
  std::vector<Eigen::VectorXd> biases_;
  Eigen::VectorXd input_offset_, input_scale_, output_offset_, output_scale_;
};

}  // namespace vfa
