#include "vfa/local_rbf_network.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "vfa/assert.h"

namespace vfa {

RbfNetwork LocalRbfNetwork(const RbfNetwork& network, const Box& region, double cutoff_sigmas) {
  const int d = network.dim();
  std::string error;
  VFA_THROW_UNLESS(region.dim() == d, "LocalRbfNetwork(): region has " << region.dim()
                                          << " dimensions, the network " << d);
  VFA_THROW_UNLESS(region.IsValid(&error), "LocalRbfNetwork(): region: " << error);
  VFA_THROW_UNLESS(cutoff_sigmas > 0.0 && std::isfinite(cutoff_sigmas),
                   "LocalRbfNetwork(): cutoff_sigmas is " << cutoff_sigmas << ", expected > 0");
  // The region in feature space (a negative scale swaps the bounds).
  const Eigen::VectorXd a = network.ToFeatureSpace(region.lower), b = network.ToFeatureSpace(region.upper);
  const Eigen::VectorXd low = a.cwiseMin(b), high = a.cwiseMax(b);
  RbfNetwork local(d, network.shape());
  local.set_input_scaling(network.input_offset(), network.input_scale());
  double dropped_thresholds = 0.0;
  for (int i = 0; i < network.num_neurons(); ++i) {
    const Eigen::VectorXd mu = network.center(i);
    const Eigen::VectorXd sigma = network.sigma(i);
    bool near = true;
    for (int k = 0; k < d && near; ++k) {
      const double s = sigma(sigma.size() == 1 ? 0 : k);
      const double outside = std::max({low(k) - mu(k), 0.0, mu(k) - high(k)});
      near = outside <= cutoff_sigmas * s;
    }
    if (near) {
      local.AddNeuron(mu, sigma, network.weight(i), network.threshold(i));
    } else {
      dropped_thresholds += network.threshold(i);
    }
  }
  if (dropped_thresholds != 0.0) {
    // V = sum_i (w_i g_i - theta_i): the dropped thresholds stay, as one zero-weight neuron's.
    Eigen::VectorXd sigma = Eigen::VectorXd::Ones(local.sigma_size());
    local.AddNeuron(Eigen::VectorXd::Zero(d), sigma, 0.0, dropped_thresholds);
  }
  return local;
}

bool SuccessorRegion(const Dynamics& model, CRef state, Box* region) {
  VFA_THROW_UNLESS(region != nullptr, "SuccessorRegion(): region is null");
  const Box& bounds = model.action_bounds();
  const int m = bounds.dim();
  VFA_THROW_UNLESS(m < 16, "SuccessorRegion(): " << m << " action dimensions (2^m probes)");
  Eigen::MatrixXd probes(m, (1 << m) + 1);
  for (int c = 0; c < (1 << m); ++c) {
    for (int i = 0; i < m; ++i) probes(i, c) = (c >> i) & 1 ? bounds.upper(i) : bounds.lower(i);
  }
  probes.col(1 << m) = 0.5 * (bounds.lower + bounds.upper);
  Eigen::MatrixXd successors;
  model.StepMany(state, probes, &successors);
  if (!successors.allFinite()) return false;
  const Eigen::VectorXd low = successors.rowwise().minCoeff(), high = successors.rowwise().maxCoeff();
  const Eigen::VectorXd pad = (high - low).cwiseMax(1e-9 * (1.0 + low.cwiseAbs().maxCoeff()));
  *region = Box(low - pad, high + pad);
  return true;
}

}  // namespace vfa
