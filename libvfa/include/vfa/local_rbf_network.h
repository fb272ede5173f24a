#pragma once

// A truncated view of an RbfNetwork for evaluations inside a region: only the neurons that can
// matter there. Greedy decisions evaluate V at successors that all lie near the current state,
// and a value function with tens of thousands of narrow neurons on patterns spends nearly all its
// time on neurons whose Gaussian factor there is below 1e-14.

#include <memory>
#include <vector>

#include "vfa/dynamics.h"
#include "vfa/rbf_network.h"
#include "vfa/types.h"

namespace vfa {

/// A network equal to `network` at every point of `region` (state space) up to the dropped
/// neurons' Gaussian terms: it keeps every neuron whose centre lies within `cutoff_sigmas` of its
/// widths of the region (per dimension, in feature space), and folds the thresholds of the
/// dropped ones into a kept one (thresholds are constants, so that part is exact). A dropped
/// neuron's term at any point of the region is at most |w_i| exp(-cutoff_sigmas^2 / 2)
/// (1.3e-14 |w_i| at the default 8). Same shape and input scaling as `network`.
/// Visits every neuron; for many regions of one network, LocalRbfIndex gives the same network
/// without doing so.
/// @throws std::invalid_argument on a region of the wrong size, an invalid region or
/// cutoff_sigmas <= 0.
RbfNetwork LocalRbfNetwork(const RbfNetwork& network, const Box& region, double cutoff_sigmas = 8.0);

/// LocalRbfNetwork for many regions of one network (a greedy decision builds one per step). A
/// k-d tree over the neurons' centres, each node bounding its neurons' reach (centre +-
/// cutoff_sigmas widths), finds a region's neurons without visiting the others. Local(region)
/// is exactly LocalRbfNetwork(network, region, cutoff_sigmas): the same neurons in the same
/// order, the same folded thresholds (tested). Immutable after construction, so one index
/// serves any number of threads. The network must not change while the index is used; the
/// index shares ownership of it.
class LocalRbfIndex {
 public:
  /// @throws std::invalid_argument on a null network or cutoff_sigmas <= 0 (or not finite).
  explicit LocalRbfIndex(std::shared_ptr<const RbfNetwork> network, double cutoff_sigmas = 8.0);

  /// @throws std::invalid_argument as LocalRbfNetwork.
  RbfNetwork Local(const Box& region) const;
  const RbfNetwork& network() const { return *network_; }
  double cutoff_sigmas() const { return cutoff_; }

 private:
  struct Node {
    int begin = 0, end = 0;       // Range of order_.
    int left = -1, right = -1;    // Children (-1: a leaf).
  };
  int Build(int begin, int end);

  std::shared_ptr<const RbfNetwork> network_;
  double cutoff_ = 8.0;
  int dim_ = 0;
  int sigma_size_ = 1;
  bool any_threshold_ = false;
  std::vector<double> centers_;  // Neuron-major copies (dim_ and sigma_size_ per neuron).
  std::vector<double> sigmas_;
  std::vector<int> order_;       // Neuron indices, grouped by node.
  std::vector<Node> nodes_;
  std::vector<double> reach_;    // Per node: dim_ lower bounds, then dim_ upper bounds.
};

/// Where one greedy decision's successors lie: the bounding box of the successors of the action
/// box's corners and centre, widened on each side by its own extent (a tiny floor for
/// degenerate directions). For models whose successor is monotone in each action (the aircraft)
/// it holds every successor; callers evaluate successors outside it with the whole network
/// (ProjectedValue::set_local does), so it only affects speed. Returns false if a probe step
/// failed (no region). @throws std::invalid_argument on a null output or a bad state.
bool SuccessorRegion(const Dynamics& model, CRef state, Box* region);

}  // namespace vfa
