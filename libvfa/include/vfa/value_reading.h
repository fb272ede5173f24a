#pragma once

// How a value function with one neuron per pattern is read. Its neurons give two sums at a state
// z: N(z) = sum_i w_i g_i(z) (the network) and D(z) = sum_i g_i(z) (the same neurons with weight
// 1, vfa::DensityNetwork), and V(z) is a function of the two. The reading also says which
// weights w_i make V at a pattern about its value V_i whatever the density D_i of the patterns
// around it. vfa::PatternValueIteration backs values up in a reading; the greedy policy has to
// read V the same way (docs/autoland.md, "value_average").

#include <string>

#include <Eigen/Core>

#include "vfa/rbf_network.h"
#include "vfa/types.h"

namespace vfa {

struct ValueReading {
  enum class Kind {
    /// V = N, with w_i = V_i / D_i: the density-weighted sum. Near a tube of patterns V is
    /// about V_i D(z) / D_i, so the greedy trades a step (a factor gamma) against density.
    kSum,
    /// V = N / max(density_floor, D), with w_i = V_i: the average of the pattern values where
    /// neurons crowd, the plain sum where they are sparse (no pull towards dense tubes).
    kNormalized,
    /// V = exp(N / D) D^density_exponent, with w_i = ln max(V_i, log_floor) -
    /// density_exponent ln D_i: the geometric mean of the pattern values (for V_i = gamma^k_i,
    /// gamma to the Gaussian-weighted mean of the steps to go) times the density relative to
    /// the patterns', raised to density_exponent. Exponent 1 is the sum's exchange of a step
    /// against density, exponent 0 a fit of the steps to go alone; V = 0 where D underflows.
    kGeometric,
  };
  Kind kind = Kind::kNormalized;
  double density_floor = 1.0;     ///< kNormalized: where the average starts.
  double density_exponent = 1.0;  ///< kGeometric: how much of the density V keeps.
  /// kGeometric: values below this count as it in the logarithm (a value 0 would make every
  /// state near that pattern worth 0). 1e-6 is gamma^920 at gamma 0.985.
  double log_floor = 1e-6;

  /// False (with the reason in *error, if non-null) unless density_floor > 0, density_exponent
  /// >= 0 and log_floor in (0, 1), all finite.
  bool IsValid(std::string* error) const;
  /// Whether V needs D besides N (every kind but kSum).
  bool needs_density() const { return kind != Kind::kSum; }
  /// V from N and D at one state (D is not read for kSum).
  double Value(double numerator, double density) const;
  /// V and its gradient from N, D and their gradients (with respect to anything).
  void ValueAndGradient(double numerator, double density, const Eigen::VectorXd& numerator_gradient,
                        const Eigen::VectorXd& density_gradient, double* value,
                        Eigen::VectorXd* gradient) const;
  /// The weight w_i of one pattern value V_i (clamped to [0, 1]) at density D_i > 0.
  double Weight(double value, double density) const;
  /// The weights w_i of pattern values `values` (V_i, clamped to [0, 1]) at patterns of
  /// density `density` (D_i; ignored for kNormalized).
  /// @throws std::invalid_argument on a size mismatch or a density that is not > 0.
  Eigen::VectorXd Weights(const Eigen::VectorXd& values, const Eigen::VectorXd& density) const;
  /// V at every column of `points` for a network read this way, on `threads` threads (the
  /// same values for every count).
  /// @throws std::invalid_argument as RbfNetwork::EvaluateBatch.
  void EvaluateBatch(const RbfNetwork& network, const Eigen::MatrixXd& points,
                     Eigen::VectorXd* values, int threads = 1) const;
};

/// "sum", "normalized" or "geometric". @throws std::invalid_argument on any other name.
ValueReading::Kind ValueReadingKind(const std::string& name);

}  // namespace vfa
