#include "vfa/pattern_value_iteration.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <thread>

#include "vfa/assert.h"

namespace vfa {
namespace {

// Runs body(begin, end) over [0, n) split into `threads` contiguous parts.
template <typename Body>
void ParallelFor(int n, int threads, const Body& body) {
  threads = std::max(1, std::min(threads, n));
  if (threads == 1) {
    body(0, n, 0);
    return;
  }
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    const int begin = static_cast<int>(static_cast<long long>(n) * t / threads);
    const int end = static_cast<int>(static_cast<long long>(n) * (t + 1) / threads);
    pool.emplace_back([&body, begin, end, t] { body(begin, end, t); });
  }
  for (std::thread& thread : pool) thread.join();
}

}  // namespace

RbfNetwork DensityNetwork(const RbfNetwork& network) {
  RbfNetwork unit(network.dim(), network.shape());
  unit.set_input_scaling(network.input_offset(), network.input_scale());
  for (int i = 0; i < network.num_neurons(); ++i) {
    unit.AddNeuron(network.center(i), network.sigma(i), 1.0, 0.0);
  }
  return unit;
}

Eigen::VectorXd NeuronDensity(const RbfNetwork& network, const Eigen::MatrixXd& points) {
  Eigen::VectorXd density;
  DensityNetwork(network).EvaluateBatch(points, &density);
  return density;
}

bool PatternValueIteration::Options::IsValid(std::string* error) const {
  std::ostringstream out;
  if (!(gamma > 0.0 && gamma <= 1.0)) {
    out << "gamma is " << gamma << ", expected in (0, 1]";
  } else if (max_sweeps < 1) {
    out << "max_sweeps is " << max_sweeps << ", expected >= 1";
  } else if (!(tolerance >= 0.0)) {
    out << "tolerance is " << tolerance << ", expected >= 0";
  } else if (!(cutoff_sigmas > 0.0 && std::isfinite(cutoff_sigmas))) {
    out << "cutoff_sigmas is " << cutoff_sigmas << ", expected > 0";
  } else if (threads < 0) {
    out << "threads is " << threads << ", expected >= 0";
  } else if (!(clip_sigmas >= 0.0 && std::isfinite(clip_sigmas))) {
    out << "clip_sigmas is " << clip_sigmas << ", expected >= 0";
  } else if (!(density_floor > 0.0 && std::isfinite(density_floor))) {
    out << "density_floor is " << density_floor << ", expected > 0";
  }
  if (error != nullptr) *error = out.str();
  return out.tellp() == 0;
}

std::string PatternValueIteration::Summary::BriefReport() const {
  std::ostringstream out;
  out << patterns << " patterns x " << actions << " actions, " << sweeps << " sweeps (last max "
      << "change " << (max_change.empty() ? 0.0 : max_change.back())
      << (converged ? ", converged" : ", not converged") << "), mean V " << mean_value_before
      << " -> " << mean_value_after << ", " << terminal_patterns << " terminal patterns, "
      << terminal_successors << " terminal successors ("
      << rewarded_successors << " rewarded), " << mean_neighbours << " neurons per backup";
  return out.str();
}

PatternValueIteration::PatternValueIteration() : PatternValueIteration(Options()) {}

PatternValueIteration::PatternValueIteration(Options options) : options_(options) {
  std::string error;
  VFA_THROW_UNLESS(options_.IsValid(&error), "PatternValueIteration: " << error);
}

PatternValueIteration::Summary PatternValueIteration::Run(
    const Dynamics& forward, const Eigen::MatrixXd& actions, const Terminal& terminal,
    const Eigen::MatrixXd& states, const std::vector<int>& levels, Eigen::VectorXd* values,
    RbfNetwork* network) const {
  VFA_THROW_UNLESS(values != nullptr && network != nullptr,
                   "PatternValueIteration::Run(): values and network must not be null");
  VFA_THROW_UNLESS(static_cast<bool>(terminal), "PatternValueIteration::Run(): no terminal test");
  const int n = static_cast<int>(states.cols());
  const int m = static_cast<int>(actions.cols());
  const int d = network->dim();
  VFA_THROW_UNLESS(n > 0 && m > 0, "PatternValueIteration::Run(): " << n << " states and " << m
                                                                    << " actions");
  VFA_THROW_UNLESS(states.rows() == forward.state_size() && d == forward.state_size(),
                   "PatternValueIteration::Run(): states have " << states.rows()
                       << " rows, the network " << d << ", the model " << forward.state_size());
  VFA_THROW_UNLESS(actions.rows() == forward.action_size(),
                   "PatternValueIteration::Run(): actions have " << actions.rows()
                       << " rows, the model takes " << forward.action_size());
  VFA_THROW_UNLESS(values->size() == n && static_cast<int>(levels.size()) == n,
                   "PatternValueIteration::Run(): " << values->size() << " values and "
                       << levels.size() << " levels for " << n << " states");
  VFA_THROW_UNLESS(states.allFinite() && values->allFinite() && actions.allFinite(),
                   "PatternValueIteration::Run(): states, values or actions are not finite");
  VFA_THROW_UNLESS(network->num_neurons() == n,
                   "PatternValueIteration::Run(): the network has " << network->num_neurons()
                       << " neurons, expected one per state (" << n << ")");
  const int s_size = network->sigma_size();
  Eigen::MatrixXd centers(d, n), widths(s_size, n);  // feature space, one neuron per column
  for (int i = 0; i < n; ++i) {
    VFA_THROW_UNLESS(network->threshold(i) == 0.0,
                     "PatternValueIteration::Run(): neuron " << i << " has a threshold");
    centers.col(i) = network->center(i);
    widths.col(i) = network->sigma(i);
    VFA_THROW_UNLESS((centers.col(i) - network->ToFeatureSpace(states.col(i))).norm() <=
                         1e-9 * (1.0 + centers.col(i).norm()),
                     "PatternValueIteration::Run(): neuron " << i << " is not on state " << i);
  }
  const int threads = options_.threads > 0
                          ? options_.threads
                          : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));

  // Once: successors in feature space, terminal rewards (NaN = not terminal), neighbours.
  Eigen::MatrixXd successors(d, static_cast<Eigen::Index>(n) * m);
  Eigen::VectorXd reward = Eigen::VectorXd::Constant(static_cast<Eigen::Index>(n) * m,
                                                     std::numeric_limits<double>::quiet_NaN());
  std::vector<std::vector<int>> neighbours(n);
  std::vector<double> fixed(n, std::numeric_limits<double>::quiet_NaN());
  std::vector<char> failed(static_cast<std::size_t>(n) * m, 0);  // P+ gave no successor
  // Neurons sorted by their first feature coordinate, so a pattern's neighbours come from a
  // window of that order instead of a pass over all n.
  std::vector<int> by_first(n);
  std::iota(by_first.begin(), by_first.end(), 0);
  std::sort(by_first.begin(), by_first.end(),
            [&](int a, int b) { return centers(0, a) < centers(0, b); });
  Eigen::VectorXd first(n);
  for (int k = 0; k < n; ++k) first(k) = centers(0, by_first[k]);
  const double max_width = widths.maxCoeff();
  const double cut = options_.cutoff_sigmas;
  std::vector<std::unique_ptr<Dynamics>> models(threads);
  for (auto& model : models) model = forward.Clone();
  ParallelFor(n, threads, [&](int begin, int end, int t) {
    Eigen::MatrixXd next(d, m);
    for (int j = begin; j < end; ++j) {
      double r = 0.0;
      if (terminal(states.col(j), &r)) {
        fixed[j] = r;  // an ending keeps its reward; it has no successors
        continue;
      }
      models[t]->StepMany(states.col(j), actions, &next);
      Eigen::VectorXd low = Eigen::VectorXd::Constant(d, std::numeric_limits<double>::infinity());
      Eigen::VectorXd high = -low;
      for (int a = 0; a < m; ++a) {
        const Eigen::Index c = static_cast<Eigen::Index>(j) * m + a;
        if (!next.col(a).allFinite()) {
          failed[c] = 1;  // worth 0
          successors.col(c).setZero();
          continue;
        }
        reward(c) = terminal(next.col(a), &r) ? r : std::numeric_limits<double>::quiet_NaN();
        successors.col(c) = network->ToFeatureSpace(next.col(a));
        if (std::isnan(reward(c))) {
          low = low.cwiseMin(successors.col(c));
          high = high.cwiseMax(successors.col(c));
        }
      }
      if (!(low(0) <= high(0))) continue;  // every successor terminal or failed
      const auto lo = std::lower_bound(first.data(), first.data() + n, low(0) - cut * max_width);
      const auto hi = std::upper_bound(first.data(), first.data() + n, high(0) + cut * max_width);
      for (auto it = lo; it != hi; ++it) {
        const int i = by_first[it - first.data()];
        bool near = true;
        for (int k = 0; k < d && near; ++k) {
          const double s = widths(s_size == 1 ? 0 : k, i);
          const double outside = std::max({low(k) - centers(k, i), 0.0, centers(k, i) - high(k)});
          near = outside <= cut * s;
        }
        if (near) neighbours[j].push_back(i);
      }
    }
  });
  models.clear();

  Summary summary;
  summary.patterns = n;
  summary.actions = m;
  summary.mean_value_before = values->mean();
  for (Eigen::Index c = 0; c < reward.size(); ++c) {
    if (failed[c]) {
      ++summary.failed_successors;
    } else if (!std::isnan(reward(c))) {
      ++summary.terminal_successors;
      if (reward(c) > 0.0) ++summary.rewarded_successors;
    }
  }
  for (double f : fixed) summary.terminal_patterns += std::isnan(f) ? 0 : 1;
  std::size_t total_neighbours = 0;
  for (const auto& list : neighbours) total_neighbours += list.size();
  summary.mean_neighbours = static_cast<double>(total_neighbours) / n;

  const bool normalized = options_.normalized;
  // Only the density-weighted sum needs D at the patterns (one O(n^2) pass).
  const Eigen::VectorXd density =
      normalized ? Eigen::VectorXd::Ones(n) : NeuronDensity(*network, states);
  Eigen::VectorXd& v = *values;
  v = v.cwiseMax(0.0).cwiseMin(1.0);
  Eigen::VectorXd weight = v.cwiseQuotient(density);
  // Patterns grouped by level, lowest first (ties in index order).
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return levels[a] < levels[b]; });
  // V at pattern j's successors: sum over its neighbours i of weight_i exp(-e_ia), as matrix
  // products and one vectorised exp. Isotropic: |s - c|^2 = |s|^2 + |c|^2 - 2 c.s, scaled per
  // neuron. Diagonal: sum_k (s_k - c_k)^2 / sigma_k^2 = P^T s^2 - 2 (C P)^T s + sum_k c_k^2 P_k
  // with P = 1 / sigma^2 (each term >= 0 up to rounding, which the clamp at 0 absorbs).
  struct Workspace {
    Eigen::MatrixXd c, e, p, cp;
    Eigen::VectorXd w, inv2s2, c_term;
    Eigen::RowVectorXd q, mass;
  };
  // Diagonal neurons' per-neuron factors depend on the network only: computed once, gathered
  // per backup.
  Eigen::MatrixXd inverse_squares, scaled_centers;
  Eigen::VectorXd center_terms;
  if (s_size != 1) {
    inverse_squares = widths.array().square().inverse().matrix();
    scaled_centers = centers.cwiseProduct(inverse_squares);
    center_terms = centers.cwiseProduct(scaled_centers).colwise().sum().transpose();
  }
  const double floor = options_.density_floor;
  const bool clip = !normalized && options_.clip_sigmas > 0.0;
  const double clip_gaussian = std::exp(-0.5 * options_.clip_sigmas * options_.clip_sigmas);
  std::vector<Workspace> workspaces(threads);
  auto BackedUpValues = [&](int j, Workspace* ws) {
    const std::vector<int>& list = neighbours[j];
    const int count = static_cast<int>(list.size());
    const auto s = successors.middleCols(static_cast<Eigen::Index>(j) * m, m);
    ws->q.setZero(m);
    ws->mass.setZero(m);
    if (count == 0) return;
    ws->w.resize(count);
    for (int l = 0; l < count; ++l) ws->w(l) = normalized ? v(list[l]) : weight(list[l]);
    if (s_size == 1) {
      ws->c.resize(d, count);
      ws->inv2s2.resize(count);
      for (int l = 0; l < count; ++l) {
        ws->c.col(l) = centers.col(list[l]);
        ws->inv2s2(l) = 0.5 / (widths(0, list[l]) * widths(0, list[l]));
      }
      ws->e.noalias() = -2.0 * ws->c.transpose() * s;
      ws->e.colwise() += ws->c.colwise().squaredNorm().transpose();
      ws->e.rowwise() += s.colwise().squaredNorm();
      ws->e = (-(ws->e.array().max(0.0).colwise() * ws->inv2s2.array())).exp().matrix();
    } else {
      ws->p.resize(d, count);
      ws->cp.resize(d, count);
      ws->c_term.resize(count);
      for (int l = 0; l < count; ++l) {
        ws->p.col(l) = inverse_squares.col(list[l]);
        ws->cp.col(l) = scaled_centers.col(list[l]);
        ws->c_term(l) = center_terms(list[l]);
      }
      ws->e.noalias() = ws->p.transpose() * s.cwiseAbs2();
      ws->e.noalias() -= 2.0 * ws->cp.transpose() * s;
      ws->e.colwise() += ws->c_term;
      ws->e = (-0.5 * ws->e.array().max(0.0)).exp().matrix();
    }
    ws->q.noalias() = ws->w.transpose() * ws->e;
    if (normalized) ws->mass += ws->e.colwise().sum();
    if (clip) {
      for (int a = 0; a < m; ++a) {
        double top = 0.0;
        for (int l = 0; l < count; ++l) {
          if (ws->e(l, a) >= clip_gaussian) top = std::max(top, v(list[l]));
        }
        ws->q(a) = std::min(ws->q(a), top);
      }
    }
  };
  std::vector<double> backed(n);
  std::vector<double> thread_change(threads);
  for (int sweep = 0; sweep < options_.max_sweeps; ++sweep) {
    double max_change = 0.0;
    for (int start = 0; start < n;) {
      int stop = start;
      while (stop < n && levels[order[stop]] == levels[order[start]]) ++stop;
      std::fill(thread_change.begin(), thread_change.end(), 0.0);
      ParallelFor(stop - start, threads, [&](int begin, int end, int t) {
        Workspace& w = workspaces[t];
        for (int k = start + begin; k < start + end; ++k) {
          const int j = order[k];
          if (!std::isnan(fixed[j])) {
            backed[j] = fixed[j];
            continue;
          }
          BackedUpValues(j, &w);
          double best = 0.0;
          for (int a = 0; a < m; ++a) {
            const Eigen::Index c = static_cast<Eigen::Index>(j) * m + a;
            const double q = failed[c]                 ? 0.0
                             : !std::isnan(reward(c)) ? reward(c)
                                                      : options_.gamma * w.q(a) /
                                                            (normalized ? std::max(floor, w.mass(a)) : 1.0);
            best = std::max(best, q);
          }
          backed[j] = std::min(best, 1.0);
          thread_change[t] = std::max(thread_change[t], std::abs(backed[j] - v(j)));
        }
      });
      for (int k = start; k < stop; ++k) {
        const int j = order[k];
        v(j) = backed[j];
        weight(j) = v(j) / density(j);
      }
      for (double c : thread_change) max_change = std::max(max_change, c);
      start = stop;
    }
    summary.max_change.push_back(max_change);
    summary.sweeps = sweep + 1;
    if (max_change < options_.tolerance) {
      summary.converged = true;
      break;
    }
  }
  summary.mean_value_after = v.mean();
  network->set_weights(normalized ? v : weight);
  return summary;
}

}  // namespace vfa
