#include "vfa/local_rbf_network.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>

#include "vfa/assert.h"

namespace vfa {
namespace {

// Leaves this small keep the exact checks few while the tree stays shallow.
constexpr int kLeafSize = 16;

// The region in feature space (a negative scale swaps the bounds), after the checks every
// caller shares; `method` names the caller in their messages.
void FeatureRegion(const char* method, const RbfNetwork& network, const Box& region,
                   double cutoff_sigmas, Eigen::VectorXd* low, Eigen::VectorXd* high) {
  std::string error;
  VFA_THROW_UNLESS(region.dim() == network.dim(), method << ": region has " << region.dim()
                                                         << " dimensions, the network "
                                                         << network.dim());
  VFA_THROW_UNLESS(region.IsValid(&error), method << ": region: " << error);
  VFA_THROW_UNLESS(cutoff_sigmas > 0.0 && std::isfinite(cutoff_sigmas),
                   method << ": cutoff_sigmas is " << cutoff_sigmas << ", expected > 0");
  const Eigen::VectorXd a = network.ToFeatureSpace(region.lower);
  const Eigen::VectorXd b = network.ToFeatureSpace(region.upper);
  *low = a.cwiseMin(b);
  *high = a.cwiseMax(b);
}

// Whether a neuron (centre mu, widths sigma of size 1 or d) is kept for [low, high]: every
// coordinate within cutoff_sigmas of its width of the region. The one definition of "near".
bool Reaches(const double* mu, const double* sigma, int sigma_size, const Eigen::VectorXd& low,
             const Eigen::VectorXd& high, double cutoff_sigmas) {
  for (int k = 0; k < low.size(); ++k) {
    const double s = sigma[sigma_size == 1 ? 0 : k];
    const double outside = std::max({low(k) - mu[k], 0.0, mu[k] - high(k)});
    if (!(outside <= cutoff_sigmas * s)) return false;
  }
  return true;
}

// The local network of the neurons `kept` (ascending), with the thresholds of all others folded
// into one zero-weight neuron, summed in index order. `any_threshold` false: all are zero.
// neuron(i, &mu, &sigma) gives neuron i's centre and widths.
template <typename NeuronSource>
RbfNetwork Assemble(const RbfNetwork& network, const std::vector<int>& kept, bool any_threshold,
                    const NeuronSource& neuron) {
  RbfNetwork local(network.dim(), network.shape());
  local.set_input_scaling(network.input_offset(), network.input_scale());
  local.Reserve(static_cast<int>(kept.size()) + 1);
  Eigen::VectorXd mu(network.dim()), sigma(network.sigma_size());
  for (int i : kept) {
    neuron(i, &mu, &sigma);
    local.AddNeuron(mu, sigma, network.weight(i), network.threshold(i));
  }
  double dropped_thresholds = 0.0;
  if (any_threshold) {
    std::size_t next = 0;
    for (int i = 0; i < network.num_neurons(); ++i) {
      if (next < kept.size() && kept[next] == i) {
        ++next;
      } else {
        dropped_thresholds += network.threshold(i);
      }
    }
  }
  if (dropped_thresholds != 0.0) {
    // V = sum_i (w_i g_i - theta_i): the dropped thresholds stay, as one zero-weight neuron's.
    sigma.setOnes();
    local.AddNeuron(Eigen::VectorXd::Zero(network.dim()), sigma, 0.0, dropped_thresholds);
  }
  return local;
}

}  // namespace

RbfNetwork LocalRbfNetwork(const RbfNetwork& network, const Box& region, double cutoff_sigmas) {
  Eigen::VectorXd low, high;
  FeatureRegion("LocalRbfNetwork()", network, region, cutoff_sigmas, &low, &high);
  std::vector<int> kept;
  for (int i = 0; i < network.num_neurons(); ++i) {
    const Eigen::VectorXd mu = network.center(i);
    const Eigen::VectorXd sigma = network.sigma(i);
    if (Reaches(mu.data(), sigma.data(), static_cast<int>(sigma.size()), low, high,
                cutoff_sigmas)) {
      kept.push_back(i);
    }
  }
  return Assemble(network, kept, /*any_threshold=*/true,
                  [&](int i, Eigen::VectorXd* mu, Eigen::VectorXd* sigma) {
                    *mu = network.center(i);
                    *sigma = network.sigma(i);
                  });
}

LocalRbfIndex::LocalRbfIndex(std::shared_ptr<const RbfNetwork> network, double cutoff_sigmas)
    : network_(std::move(network)), cutoff_(cutoff_sigmas) {
  VFA_THROW_UNLESS(network_ != nullptr, "LocalRbfIndex(): null network");
  VFA_THROW_UNLESS(cutoff_sigmas > 0.0 && std::isfinite(cutoff_sigmas),
                   "LocalRbfIndex(): cutoff_sigmas is " << cutoff_sigmas << ", expected > 0");
  dim_ = network_->dim();
  sigma_size_ = network_->sigma_size();
  const int n = network_->num_neurons();
  centers_.resize(static_cast<std::size_t>(n) * dim_);
  sigmas_.resize(static_cast<std::size_t>(n) * sigma_size_);
  order_.resize(n);
  for (int i = 0; i < n; ++i) {
    const Eigen::VectorXd mu = network_->center(i), sigma = network_->sigma(i);
    std::copy(mu.data(), mu.data() + dim_, centers_.begin() + static_cast<std::ptrdiff_t>(i) * dim_);
    std::copy(sigma.data(), sigma.data() + sigma_size_,
              sigmas_.begin() + static_cast<std::ptrdiff_t>(i) * sigma_size_);
    any_threshold_ = any_threshold_ || network_->threshold(i) != 0.0;
    order_[i] = i;
  }
  if (n > 0) Build(0, n);
}

int LocalRbfIndex::Build(int begin, int end) {
  const int id = static_cast<int>(nodes_.size());
  nodes_.push_back(Node{begin, end, -1, -1});
  reach_.resize(reach_.size() + 2 * static_cast<std::size_t>(dim_));
  // The node's reach, padded far beyond rounding so that pruning never drops a neuron the
  // exact test (Reaches) would keep.
  Eigen::VectorXd lo = Eigen::VectorXd::Constant(dim_, HUGE_VAL);
  Eigen::VectorXd hi = Eigen::VectorXd::Constant(dim_, -HUGE_VAL);
  Eigen::VectorXd centre_lo = lo, centre_hi = hi;
  for (int j = begin; j < end; ++j) {
    const double* mu = &centers_[static_cast<std::size_t>(order_[j]) * dim_];
    const double* sigma = &sigmas_[static_cast<std::size_t>(order_[j]) * sigma_size_];
    for (int k = 0; k < dim_; ++k) {
      const double r = cutoff_ * sigma[sigma_size_ == 1 ? 0 : k];
      lo(k) = std::min(lo(k), mu[k] - r);
      hi(k) = std::max(hi(k), mu[k] + r);
      centre_lo(k) = std::min(centre_lo(k), mu[k]);
      centre_hi(k) = std::max(centre_hi(k), mu[k]);
    }
  }
  double* reach = &reach_[static_cast<std::size_t>(id) * 2 * dim_];
  for (int k = 0; k < dim_; ++k) {
    reach[k] = lo(k) - 1e-9 * (1.0 + std::abs(lo(k)));
    reach[dim_ + k] = hi(k) + 1e-9 * (1.0 + std::abs(hi(k)));
  }
  if (end - begin <= kLeafSize) return id;
  int axis = 0;
  (centre_hi - centre_lo).maxCoeff(&axis);
  if (centre_hi(axis) <= centre_lo(axis)) return id;  // All centres equal: nothing to split.
  const int middle = begin + (end - begin) / 2;
  std::nth_element(order_.begin() + begin, order_.begin() + middle, order_.begin() + end,
                   [&](int a, int b) {
                     return centers_[static_cast<std::size_t>(a) * dim_ + axis] <
                            centers_[static_cast<std::size_t>(b) * dim_ + axis];
                   });
  const int left = Build(begin, middle);
  const int right = Build(middle, end);
  nodes_[id].left = left;
  nodes_[id].right = right;
  return id;
}

RbfNetwork LocalRbfIndex::Local(const Box& region) const {
  Eigen::VectorXd low, high;
  FeatureRegion("LocalRbfIndex::Local()", *network_, region, cutoff_, &low, &high);
  // Kept neurons are marked in a bitmap and read out in index order, which Assemble needs and
  // which a sort of the leaves' finds took as long as the search itself.
  std::vector<std::uint64_t> marks((network_->num_neurons() + 63) / 64, 0);
  int count = 0;
  std::vector<int> stack;
  if (!nodes_.empty()) stack.push_back(0);
  while (!stack.empty()) {
    const Node& node = nodes_[stack.back()];
    const double* reach = &reach_[static_cast<std::size_t>(stack.back()) * 2 * dim_];
    stack.pop_back();
    bool overlaps = true;
    for (int k = 0; k < dim_ && overlaps; ++k) {
      overlaps = reach[k] <= high(k) && reach[dim_ + k] >= low(k);
    }
    if (!overlaps) continue;
    if (node.left >= 0) {
      stack.push_back(node.right);
      stack.push_back(node.left);
      continue;
    }
    for (int j = node.begin; j < node.end; ++j) {
      const int i = order_[j];
      if (Reaches(&centers_[static_cast<std::size_t>(i) * dim_],
                  &sigmas_[static_cast<std::size_t>(i) * sigma_size_], sigma_size_, low, high,
                  cutoff_)) {
        marks[i >> 6] |= std::uint64_t{1} << (i & 63);
        ++count;
      }
    }
  }
  std::vector<int> kept;
  kept.reserve(count);
  for (std::size_t w = 0; w < marks.size(); ++w) {
    for (std::uint64_t bits = marks[w]; bits != 0; bits &= bits - 1) {
      kept.push_back(static_cast<int>(w * 64) + __builtin_ctzll(bits));
    }
  }
  return Assemble(*network_, kept, any_threshold_,
                  [this](int i, Eigen::VectorXd* mu, Eigen::VectorXd* sigma) {
                    const double* c = &centers_[static_cast<std::size_t>(i) * dim_];
                    const double* s = &sigmas_[static_cast<std::size_t>(i) * sigma_size_];
                    std::copy(c, c + dim_, mu->data());
                    std::copy(s, s + sigma_size_, sigma->data());
                  });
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
