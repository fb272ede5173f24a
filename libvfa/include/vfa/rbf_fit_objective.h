#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "vfa/least_squares_objective.h"
#include "vfa/rbf_network.h"

namespace vfa {

/// The fit of eq. 7: residual r_k = V(z_k) - V_k for each pattern (z_k, V_k), over all parameters
/// of an RbfNetwork. The trained vector theta has the network's parameter order except that each
/// sigma entry is replaced by log(sigma), so that an unconstrained trainer keeps sigma > 0.
class RbfFitObjective final : public LeastSquaresObjective {
 public:
  /// `network` gives the structure (shape, neuron count, input scaling); points are dim x p raw
  /// states, one per column. The objective keeps copies.
  /// @throws std::invalid_argument on size mismatches, no patterns or non-finite data.
  RbfFitObjective(const RbfNetwork& network, Eigen::MatrixXd points, Eigen::VectorXd targets);

  int num_parameters() const override { return network_.num_parameters(); }
  int num_samples() const override { return static_cast<int>(targets_.size()); }
  int residual_size() const override { return 1; }
  bool EvaluateSample(int i, CRef theta, Eigen::Ref<Eigen::VectorXd> residual,
                      Eigen::MatrixXd* jacobian) const override;
  /// One copy of the network for all samples (EvaluateSample makes one per call).
  bool EvaluateResiduals(CRef theta, Eigen::Ref<Eigen::VectorXd> residuals,
                         Eigen::Ref<RowMajorMatrix>* jacobian) const override;
  /// J^T J accumulated over chunks of up to 64 nearby patterns (the leaves of a k-d tree over
  /// the points, built once): for each chunk, over only the neurons whose Gaussian factor is at
  /// least support_cutoff() at one or more of its patterns (the others' entries are below the
  /// cutoff times |w| / sigma), as one dense product of the chunk's Jacobian; plus the
  /// threshold rows and columns in closed form (dr/dtheta_i = -1 for every pattern). Exact at
  /// cutoff 0. The cost and gradient are exact (the fused kernel). O(p k^2) for k neurons per
  /// chunk, instead of O(p P^2) for the dense product.
  bool EvaluateNormalEquations(CRef theta, double* cost, Eigen::VectorXd* gradient,
                               Eigen::MatrixXd* normal) const override;

  /// By default one block per neuron, all its parameters (contiguous in theta), so CGNR's
  /// block-Jacobi preconditioner is a set of small blocks. With separate_thresholds(), one block
  /// per neuron of its centre, widths and weight, then one block of all thresholds: the
  /// thresholds enter every residual (dr/dtheta_i = -1), the rest only near the centre, which
  /// is the structure SampleSupport (and the Ceres trainer's sparse layout) needs.
  std::vector<std::vector<int>> ParameterBlocks() const override;
  /// With separate_thresholds(): the neurons whose Gaussian factor at pattern i is at least
  /// support_cutoff(), and the threshold block. Without: every block (each holds a threshold).
  std::vector<int> SampleSupport(int i, CRef theta) const override;
  bool separate_thresholds() const { return separate_thresholds_; }
  void set_separate_thresholds(bool separate) { separate_thresholds_ = separate; }
  double support_cutoff() const { return support_cutoff_; }
  /// @throws std::invalid_argument unless 0 <= cutoff < 1.
  void set_support_cutoff(double cutoff);

  /// The fused kernel RbfNetwork::SquaredError, chain-ruled to log sigma.
  bool EvaluateCostAndGradient(CRef theta, double* cost, Eigen::VectorXd* gradient) const override;

  /// theta of `network` (log sigma in place of sigma).
  static Eigen::VectorXd ThetaFromNetwork(const RbfNetwork& network);
  /// Writes theta into `network` (same structure as this objective's). Returns false, leaving
  /// it unchanged, if theta is not finite or a sigma overflows.
  bool ApplyTheta(CRef theta, RbfNetwork* network) const;

  const Eigen::MatrixXd& points() const { return points_; }
  const Eigen::VectorXd& targets() const { return targets_; }

 private:
  // The network at theta (nullptr if theta is not applicable), cached per thread.
  const RbfNetwork* NetworkAt(CRef theta) const;

  // Patterns per chunk of EvaluateNormalEquations (at most; k-d tree leaves hold 32 to 64).
  static constexpr int kMaxChunk = 64;

  RbfNetwork network_;
  std::uint64_t id_;  // Unique per constructed objective (copies share it: same data), for NetworkAt.
  Eigen::MatrixXd points_;
  Eigen::VectorXd targets_;
  Eigen::ArrayXd is_sigma_;  // 1 where theta holds a log sigma, 0 elsewhere.
  // Pattern indices in k-d tree leaf order, and where each leaf starts (one past the end last).
  std::vector<int> pattern_order_;
  std::vector<int> chunk_starts_;
  // exp(-q) below this counts as no dependence (1e-9: below double-precision noise of a sum of
  // O(1) terms, times the weight).
  double support_cutoff_ = 1e-9;
  bool separate_thresholds_ = false;
};

}  // namespace vfa
