#include "vfa/structure_adaptation.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <utility>
#include <vector>

#include "vfa/assert.h"

namespace vfa {

const char* ToString(NeuronPlacement::Selection selection) {
  switch (selection) {
    case NeuronPlacement::Selection::kFirst: return "first";
    case NeuronPlacement::Selection::kEvenlySpaced: return "evenly_spaced";
    case NeuronPlacement::Selection::kRandom: return "random";
  }
  return "unknown";
}

NeuronPlacement::Selection NeuronSelectionFromString(const std::string& name) {
  for (auto s : {NeuronPlacement::Selection::kFirst, NeuronPlacement::Selection::kEvenlySpaced,
                 NeuronPlacement::Selection::kRandom}) {
    if (name == ToString(s)) return s;
  }
  VFA_THROW_UNLESS(false, "NeuronSelectionFromString(): unknown selection '"
                              << name << "', expected first, evenly_spaced or random");
  return NeuronPlacement::Selection::kFirst;  // unreachable
}

bool NeuronPlacement::IsValid(std::string* error) const {
  if (count < 1) {
    *error = "NeuronPlacement: count must be >= 1";
    return false;
  }
  if (!(sigma > 0) || !std::isfinite(sigma)) {
    *error = "NeuronPlacement: sigma must be finite and > 0";
    return false;
  }
  return true;
}

void PlaceNeuronsOnPatterns(const NeuronPlacement& placement, const Eigen::MatrixXd& points,
                            const Eigen::VectorXd& targets, RbfNetwork* network) {
  VFA_THROW_UNLESS(network != nullptr, "PlaceNeuronsOnPatterns(): network is null");
  std::string error;
  VFA_THROW_UNLESS(placement.IsValid(&error), "PlaceNeuronsOnPatterns(): " << error);
  VFA_THROW_UNLESS(points.rows() == network->dim(),
                   "PlaceNeuronsOnPatterns(): points have " << points.rows()
                                                            << " rows, the network has dimension "
                                                            << network->dim());
  VFA_THROW_UNLESS(points.cols() == targets.size() && targets.size() > 0,
                   "PlaceNeuronsOnPatterns(): " << points.cols() << " points and "
                                                << targets.size() << " targets");
  VFA_THROW_UNLESS(points.allFinite() && targets.allFinite(),
                   "PlaceNeuronsOnPatterns(): patterns are not finite");
  const int p = static_cast<int>(points.cols());
  const int count = std::min(placement.count, p);
  std::vector<int> chosen(count);
  switch (placement.selection) {
    case NeuronPlacement::Selection::kFirst:
      std::iota(chosen.begin(), chosen.end(), 0);
      break;
    case NeuronPlacement::Selection::kEvenlySpaced:
      for (int i = 0; i < count; ++i) {
        chosen[i] = static_cast<int>(static_cast<long long>(i) * p / count);
      }
      break;
    case NeuronPlacement::Selection::kRandom: {
      std::vector<int> all(p);
      std::iota(all.begin(), all.end(), 0);
      std::mt19937_64 rng(placement.seed);
      // Partial Fisher-Yates with our own index draw, so the subset is the same on every
      // standard library (std::uniform_int_distribution is implementation-defined).
      for (int i = 0; i < count; ++i) {
        const int j = i + static_cast<int>(rng() % static_cast<std::uint64_t>(p - i));
        std::swap(all[i], all[j]);
      }
      chosen.assign(all.begin(), all.begin() + count);
      break;
    }
  }
  const Eigen::VectorXd sigma = Eigen::VectorXd::Constant(network->sigma_size(), placement.sigma);
  for (int k : chosen) {
    network->AddNeuron(network->ToFeatureSpace(points.col(k)), sigma, targets(k), 0.0);
  }
}

int MergeCloseNeurons(double distance, RbfNetwork* network) {
  VFA_THROW_UNLESS(network != nullptr, "MergeCloseNeurons(): network is null");
  VFA_THROW_UNLESS(distance >= 0 && std::isfinite(distance),
                   "MergeCloseNeurons(): distance must be finite and >= 0");
  const int d = network->dim();
  const int s = network->sigma_size();
  const double limit2 = distance * distance;
  int merges = 0;
  // Passes over all pairs: neuron j is folded into the earlier neuron i it is close to (i's
  // centre moving to the weighted mean), until a pass merges nothing. One pass is O(n^2 d).
  for (bool merged_in_pass = true; merged_in_pass;) {
    merged_in_pass = false;
    const int n = network->num_neurons();
    const int block = network->parameters_per_neuron();
    // One column per neuron: [mu (d), sigma (s), w, theta].
    Eigen::MatrixXd p = Eigen::Map<const Eigen::MatrixXd>(network->parameters().data(), block, n);
    std::vector<bool> alive(n, true);
    for (int i = 0; i < n; ++i) {
      if (!alive[i]) continue;
      for (int j = i + 1; j < n; ++j) {
        if (!alive[j] || (p.col(i).head(d) - p.col(j).head(d)).squaredNorm() >= limit2) continue;
        const double ai = std::abs(p(d + s, i)), aj = std::abs(p(d + s, j));
        const double fi = ai + aj > 0 ? ai / (ai + aj) : 0.5;
        p.col(i).head(d + s) = fi * p.col(i).head(d + s) + (1 - fi) * p.col(j).head(d + s);
        p.col(i).tail(2) += p.col(j).tail(2);  // w and theta add up
        alive[j] = false;
        ++merges;
        merged_in_pass = true;
      }
    }
    if (!merged_in_pass) break;
    RbfNetwork merged(d, network->shape());
    merged.set_input_scaling(network->input_offset(), network->input_scale());
    for (int i = 0; i < n; ++i) {
      if (alive[i]) {
        merged.AddNeuron(p.col(i).head(d), p.col(i).segment(d, s), p(d + s, i), p(d + s + 1, i));
      }
    }
    *network = std::move(merged);
  }
  return merges;
}

Box FeatureBoundingBox(const RbfNetwork& network, const Eigen::MatrixXd& points) {
  VFA_THROW_UNLESS(points.rows() == network.dim() && points.cols() > 0,
                   "FeatureBoundingBox(): points must be " << network.dim() << " x p with p > 0");
  Eigen::MatrixXd u(points.rows(), points.cols());
  for (Eigen::Index j = 0; j < points.cols(); ++j) {
    u.col(j) = network.ToFeatureSpace(points.col(j));
  }
  return Box(u.rowwise().minCoeff(), u.rowwise().maxCoeff());
}

int PruneNeurons(double min_abs_weight, const Box& data_box, double max_distance_outside,
                 RbfNetwork* network) {
  VFA_THROW_UNLESS(network != nullptr, "PruneNeurons(): network is null");
  std::string error;
  VFA_THROW_UNLESS(data_box.IsValid(&error), "PruneNeurons(): invalid data box: " << error);
  VFA_THROW_UNLESS(data_box.dim() == network->dim(), "PruneNeurons(): data box has dimension "
                                                         << data_box.dim() << ", expected "
                                                         << network->dim());
  VFA_THROW_UNLESS(min_abs_weight >= 0 && max_distance_outside >= 0,
                   "PruneNeurons(): thresholds must be >= 0");
  int removed = 0;
  for (int i = network->num_neurons() - 1; i >= 0 && network->num_neurons() > 1; --i) {
    const Eigen::VectorXd mu = network->center(i);
    const double outside = (mu - data_box.Clamp(mu)).norm();
    if (std::abs(network->weight(i)) >= min_abs_weight && outside <= max_distance_outside) continue;
    const double theta = network->threshold(i);
    network->RemoveNeuron(i);
    // Keep the constant part of V: the removed threshold moves to neuron 0.
    if (theta != 0.0) {
      Eigen::VectorXd params = network->parameters();
      params(network->parameters_per_neuron() - 1) += theta;
      network->set_parameters(params);
    }
    ++removed;
  }
  return removed;
}

int InsertNeuronsAtLargestErrors(const Eigen::MatrixXd& points, const Eigen::VectorXd& residuals,
                                 double min_abs_residual, int max_new, double sigma,
                                 double min_distance, RbfNetwork* network) {
  VFA_THROW_UNLESS(network != nullptr, "InsertNeuronsAtLargestErrors(): network is null");
  VFA_THROW_UNLESS(points.rows() == network->dim() && points.cols() == residuals.size(),
                   "InsertNeuronsAtLargestErrors(): points are " << points.rows() << " x "
                                                                 << points.cols() << " for "
                                                                 << residuals.size()
                                                                 << " residuals");
  VFA_THROW_UNLESS(sigma > 0 && std::isfinite(sigma),
                   "InsertNeuronsAtLargestErrors(): sigma must be finite and > 0");
  VFA_THROW_UNLESS(residuals.allFinite() && points.allFinite(),
                   "InsertNeuronsAtLargestErrors(): inputs are not finite");
  std::vector<int> order(residuals.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return std::abs(residuals(a)) > std::abs(residuals(b));
  });
  const Eigen::VectorXd sigma_vec = Eigen::VectorXd::Constant(network->sigma_size(), sigma);
  const double min2 = min_distance * min_distance;
  int inserted = 0;
  for (int k : order) {
    if (inserted >= max_new || std::abs(residuals(k)) <= min_abs_residual) break;
    const Eigen::VectorXd u = network->ToFeatureSpace(points.col(k));
    bool too_close = false;
    for (int i = 0; i < network->num_neurons() && !too_close; ++i) {
      too_close = (network->center(i) - u).squaredNorm() < min2;
    }
    if (too_close) continue;
    network->AddNeuron(u, sigma_vec, -residuals(k), 0.0);
    ++inserted;
  }
  return inserted;
}

}  // namespace vfa
