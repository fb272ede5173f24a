#pragma once

#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "vfa/rbf_network.h"
#include "vfa/types.h"

namespace vfa {

/// The paper's automatic structure adaptation of RBF++ (section 3), as three operations on a
/// network. All distances and widths are in the network's feature space (docs/rbf_training.md).

/// Initialisation of section 3: neurons on patterns, mu = u(z_k), w = V_k, theta = 0, one width
/// for all.
struct NeuronPlacement {
  enum class Selection { kFirst, kEvenlySpaced, kRandom };
  /// Which patterns get a neuron: the first `count`, every (p / count)-th, or a seeded random
  /// subset. Default kEvenlySpaced: deterministic and spread over the data.
  Selection selection = Selection::kEvenlySpaced;
  int count = 100;        ///< Neurons to place (at most the number of patterns).
  double sigma = 0.1;     ///< Initial width (feature space; 0.1 of a [0, 1] scaled box).
  std::uint64_t seed = 1; ///< For kRandom.
  bool IsValid(std::string* error) const;
};
const char* ToString(NeuronPlacement::Selection selection);
NeuronPlacement::Selection NeuronSelectionFromString(const std::string& name);

/// Appends neurons to `network` as the placement says. @throws std::invalid_argument on invalid
/// options, mismatched sizes or non-finite patterns.
void PlaceNeuronsOnPatterns(const NeuronPlacement& placement, const Eigen::MatrixXd& points,
                            const Eigen::VectorXd& targets, RbfNetwork* network);

/// Merges every pair of neurons whose centres are closer than `distance` into one: centre and
/// width are the |w|-weighted means, w and theta the sums (so coincident neurons of equal width
/// merge without changing V). Repeats until no pair is closer. Returns the number of merges.
int MergeCloseNeurons(double distance, RbfNetwork* network);

/// Removes neurons that do nothing useful: |w_i| < `min_abs_weight`, or a centre farther than
/// `max_distance_outside` from the data's feature-space bounding box `data_box`. The removed
/// neurons' thresholds are folded into a remaining neuron so the constant part of V is kept;
/// the last neuron is never removed. Returns the number removed.
int PruneNeurons(double min_abs_weight, const Box& data_box, double max_distance_outside,
                 RbfNetwork* network);

/// Inserts up to `max_new` neurons at the patterns with the largest |residual| above
/// `min_abs_residual` (residual = V(z_k) - V_k), each with mu = u(z_k), w = -residual, theta = 0
/// and width `sigma`, skipping patterns closer than `min_distance` to an existing or newly placed
/// centre. Returns the number inserted.
int InsertNeuronsAtLargestErrors(const Eigen::MatrixXd& points, const Eigen::VectorXd& residuals,
                                 double min_abs_residual, int max_new, double sigma,
                                 double min_distance, RbfNetwork* network);

/// The feature-space bounding box of a set of raw points (dim x p).
Box FeatureBoundingBox(const RbfNetwork& network, const Eigen::MatrixXd& points);

}  // namespace vfa
