#pragma once

// Value iteration on the states a value function's neurons sit on. Backward exploration labels a
// state gamma^k by the path it was found on (eq. 2); the greedy policy (eq. 3) then asks which
// of its candidate successors is worth most, and a sum of per-pattern Gaussians answers that
// from whichever trajectories happen to pass nearby, not from what the action leads to.
// Bellman backups over the greedy policy's own candidate actions and model make the values
// consistent with the decisions that use them (docs/autoland_sessions.md, "Value iteration").

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "vfa/dynamics.h"
#include "vfa/rbf_network.h"
#include "vfa/types.h"
#include "vfa/value_reading.h"

namespace vfa {

/// D_i = sum_j exp(-|u_i - mu_j|^2 / (2 sigma_j^2)) at every column i of `points`: the value a
/// copy of `network` with all weights 1 and no thresholds takes there, i.e. how densely the
/// neurons crowd around each point (>= 1 at a neuron's own centre).
/// `threads` share the points (the same values for every count).
/// @throws std::invalid_argument as RbfNetwork::EvaluateBatch.
Eigen::VectorXd NeuronDensity(const RbfNetwork& network, const Eigen::MatrixXd& points,
                              int threads = 1);
/// The same neurons (centres, widths, scaling) with weight 1 and no threshold: D(z) above.
RbfNetwork DensityNetwork(const RbfNetwork& network);

/// Value iteration over a value function with one neuron on each pattern state z_j:
///   V_j <- max_a  { r(z')              if z' = P+(z_j, a) ends the episode (`terminal`),
///                   gamma * V(z')      otherwise },
/// over a fixed action set (the greedy policy's candidates), where V(z) is read off the pattern
/// values V_i as Options::reading says: the floored average over the neurons' Gaussians
/// (default), the sum with w_i = V_i / D_i (NeuronDensity at the neuron's own state), or the
/// geometric mean times the relative density. Each way V at a pattern is about its value
/// however many patterns surround it, and
/// V falls to 0 away from every pattern (unknown states are worth nothing). Values are clamped
/// to [0, 1]. A pattern that is an ending itself (`terminal` of its
/// own state) keeps the ending's reward.
///
/// Sweeps are Gauss-Seidel over `levels` (e.g. the steps-to-go k of each pattern), lowest first:
/// all patterns of a level are backed up from the weights left by the lower levels and the
/// previous sweep, in parallel, and then written; so a sweep carries a change along a whole
/// trajectory found backwards, and the result does not depend on the thread count.
///
/// Successors, their terminal rewards and each pattern's candidate neurons (within
/// `cutoff_sigmas` widths of the box of its successors, sorted along the dimension the
/// successors spread most in) are computed once. A successor's backup sums the neurons within
/// `cutoff_sigmas` widths of it in every dimension; a sweep costs one Gaussian per (pattern,
/// successor, candidate in the successor's window of that order).
class PatternValueIteration {
 public:
  struct Options {
    double gamma = 0.985;       ///< Discount per step (the autoland default, docs/autoland.md).
    int max_sweeps = 5;         ///< Gauss-Seidel sweeps at most.
    double tolerance = 1e-4;    ///< Stop after a sweep whose largest |change| is below this.
    /// Neurons farther than this many widths from a successor in some dimension are left out
    /// of its backup (their terms are below exp(-cutoff^2 / 2) of their weight: 3.7e-6 at 5).
    double cutoff_sigmas = 5.0;
    int threads = 1;            ///< 0 = hardware concurrency.
    /// How V is read off the pattern values V_i (vfa::ValueReading). kSum: V(z) = sum_i (V_i /
    /// D_i) g_i(z), the density-weighted sum (not an averager: where neurons overlap unevenly
    /// its gain exceeds 1, gamma < 1 no longer contracts and the values inflate sweep after
    /// sweep). kNormalized (default): V(z) = sum_i V_i g_i(z) / max(density_floor, sum_i
    /// g_i(z)): the average of the pattern values where neurons crowd (D >= density_floor), the
    /// plain Gaussian sum, decaying to 0, where they are sparse. Its weights sum to at most 1,
    /// so each sweep is a gamma-contraction, and, unlike an average with a prior, it loses
    /// nothing along a dense tube of patterns (a factor D / (D + c) per step would compound over
    /// 200 steps). kGeometric: the geometric mean of the values times the relative density to a
    /// power; like the sum it can exceed the values nearby where D does.
    ValueReading reading;
    /// kSum and kGeometric: a successor is worth at most the largest value of the patterns
    /// within clip_sigmas widths of it (0 = no clip). Stops the inflation where neurons overlap
    /// unevenly: no backup exceeds gamma times a value that exists nearby.
    double clip_sigmas = 0.0;
    /// False (with the reason in *error, if non-null) unless gamma in (0, 1], max_sweeps >= 1,
    /// tolerance >= 0, cutoff_sigmas > 0, threads >= 0 and the reading is valid.
    bool IsValid(std::string* error) const;
  };

  struct Summary {
    int patterns = 0;
    int actions = 0;
    int sweeps = 0;
    std::vector<double> max_change;  ///< Largest |V_j change| of each sweep.
    double mean_value_before = 0.0;  ///< Mean of the given values.
    double mean_value_after = 0.0;
    int terminal_patterns = 0;       ///< Patterns that are endings themselves (kept fixed).
    int terminal_successors = 0;     ///< (pattern, action) pairs that end the episode,
    int rewarded_successors = 0;     ///< of which with reward > 0,
    int failed_successors = 0;       ///< and successors P+ could not compute (worth 0).
    /// Neurons per backup: the mean over successors that are not endings or failures of the
    /// neurons within the cutoff of them.
    double mean_neighbours = 0.0;
    double mean_candidates = 0.0;    ///< Candidate neurons per pattern (the successor box's).
    bool converged = false;          ///< The last sweep's change was below the tolerance.
    std::string BriefReport() const;
  };

  /// Ends the episode at `successor` with reward *reward (return true), or not (false).
  using Terminal = TerminalTest;

  PatternValueIteration();  ///< Default options.
  /// @throws std::invalid_argument if the options are invalid.
  explicit PatternValueIteration(Options options);
  const Options& options() const { return options_; }

  /// Backs up `values` (size n, one per column of `states`, the start values) with the model
  /// `forward` (P+, Clone()d per thread) over `actions` (action dim x m, inside its bounds), and
  /// writes the weights of the reading into `network` (ValueReading::Weights; V(z) is then
  /// reading.Value(network(z), DensityNetwork(network)(z))), whose neuron i must sit on
  /// states.col(i)
  /// (n neurons, no thresholds: e.g. PlaceNeuronsOnPatterns with every pattern). `terminal` is
  /// called from several threads.
  /// @throws std::invalid_argument on size mismatches, null pointers, non-finite input, a
  /// network with thresholds or neurons off the states.
  Summary Run(const Dynamics& forward, const Eigen::MatrixXd& actions, const Terminal& terminal,
              const Eigen::MatrixXd& states, const std::vector<int>& levels,
              Eigen::VectorXd* values, RbfNetwork* network) const;

 private:
  Options options_;
};

}  // namespace vfa
