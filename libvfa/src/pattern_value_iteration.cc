#include "vfa/pattern_value_iteration.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <sstream>
#include <thread>

#include "vfa/assert.h"

#include "backup_kernel.h"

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

Eigen::VectorXd NeuronDensity(const RbfNetwork& network, const Eigen::MatrixXd& points,
                              int threads) {
  Eigen::VectorXd density;
  DensityNetwork(network).EvaluateBatch(points, &density, threads);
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
  } else {
    std::string reason;
    if (!reading.IsValid(&reason)) out << "reading: " << reason;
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
      << rewarded_successors << " rewarded), " << mean_neighbours << " neurons per successor ("
      << mean_candidates << " candidates per pattern)";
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

  // Once: successors in feature space, terminal rewards (NaN = not terminal), candidates.
  Eigen::MatrixXd successors(d, static_cast<Eigen::Index>(n) * m);
  Eigen::VectorXd reward = Eigen::VectorXd::Constant(static_cast<Eigen::Index>(n) * m,
                                                     std::numeric_limits<double>::quiet_NaN());
  std::vector<std::vector<int>> candidates(n);
  std::vector<double> fixed(n, std::numeric_limits<double>::quiet_NaN());
  std::vector<char> failed(static_cast<std::size_t>(n) * m, 0);  // P+ gave no successor
  // Neurons sorted by their first feature coordinate, so a pattern's candidates come from a
  // window of that order instead of a pass over all n; their centres and cut-off reaches
  // cut sigma_k in that order, one dimension per row, so the tests over a window vectorise.
  const double cut = options_.cutoff_sigmas;
  // Per dimension: the neurons by centre (ties by index), and each neuron's place in that order.
  std::vector<std::vector<int>> along(d), rank(d);
  for (int k = 0; k < d; ++k) {
    along[k].resize(n);
    std::iota(along[k].begin(), along[k].end(), 0);
    std::sort(along[k].begin(), along[k].end(), [&](int a, int b) {
      return centers(k, a) < centers(k, b) || (centers(k, a) == centers(k, b) && a < b);
    });
    rank[k].resize(n);
    for (int o = 0; o < n; ++o) rank[k][along[k][o]] = o;
  }
  const std::vector<int>& by_first = along[0];
  Eigen::VectorXd first(n);
  using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  RowMatrix sorted_centers(d, n), sorted_reach(d, n);
  for (int o = 0; o < n; ++o) {
    const int i = by_first[o];
    first(o) = centers(0, i);
    sorted_centers.col(o) = centers.col(i);
    for (int k = 0; k < d; ++k) sorted_reach(k, o) = cut * widths(s_size == 1 ? 0 : k, i);
  }
  const double max_width = widths.maxCoeff();
  // Each pattern's candidates are sorted along the dimension its successors spread most in
  // (in the candidates' widest width), so that a successor's own neighbours lie within `reach`
  // of it in that order.
  std::vector<int> sort_dim(n, 0);
  std::vector<double> reach(n, 0.0);
  struct Scratch {
    std::vector<char> near;              // per neuron of the window
    std::vector<std::uint64_t> members;  // bit r: the neuron of rank r is a candidate
  };
  std::vector<Scratch> scratch(threads);
  for (Scratch& s : scratch) s.members.assign((n + 63) / 64, 0);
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
      const double* const f0 = first.data();
      const Eigen::Index lo = std::lower_bound(f0, f0 + n, low(0) - cut * max_width) - f0;
      const Eigen::Index hi = std::upper_bound(f0, f0 + n, high(0) + cut * max_width) - f0;
      std::vector<char>& near = scratch[t].near;
      near.assign(hi - lo, 1);
      for (int k = 0; k < d; ++k) {
        const double* c = sorted_centers.row(k).data() + lo;
        const double* reach_k = sorted_reach.row(k).data() + lo;
        const double below = low(k), above = high(k);
        for (Eigen::Index o = 0; o < hi - lo; ++o) {
          const double outside = std::max(below - c[o], c[o] - above);
          near[o] &= static_cast<char>(outside <= reach_k[o]);
        }
      }
      std::vector<int>& list = candidates[j];
      for (Eigen::Index o = 0; o < hi - lo; ++o) {
        if (near[o]) list.push_back(by_first[lo + o]);
      }
      if (list.empty()) continue;
      Eigen::VectorXd widest = Eigen::VectorXd::Zero(d);  // over the candidates
      for (int i : list) {
        for (int k = 0; k < d; ++k) widest(k) = std::max(widest(k), widths(s_size == 1 ? 0 : k, i));
      }
      const Eigen::VectorXd spread = (high - low).cwiseQuotient(widest);
      spread.maxCoeff(&sort_dim[j]);
      const int key = sort_dim[j];
      reach[j] = cut * widest(key);
      // Into the order along `key` through a bitmap of ranks: O(n / 64 + candidates).
      std::vector<std::uint64_t>& members = scratch[t].members;
      for (int i : list) members[rank[key][i] >> 6] |= std::uint64_t{1} << (rank[key][i] & 63);
      list.clear();
      for (std::size_t w = 0; w < members.size(); ++w) {
        for (std::uint64_t bits = members[w]; bits != 0; bits &= bits - 1) {
          list.push_back(along[key][w * 64 + static_cast<std::size_t>(__builtin_ctzll(bits))]);
        }
        members[w] = 0;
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
  std::size_t total_candidates = 0;
  for (const auto& list : candidates) total_candidates += list.size();
  summary.mean_candidates = static_cast<double>(total_candidates) / n;

  const ValueReading& reading = options_.reading;
  const bool normalized = reading.kind == ValueReading::Kind::kNormalized;
  // Only the sum and the geometric reading need D at the patterns (one O(n^2) pass).
  const Eigen::VectorXd density =
      normalized ? Eigen::VectorXd::Ones(n) : NeuronDensity(*network, states, threads);
  Eigen::VectorXd& v = *values;
  v = v.cwiseMax(0.0).cwiseMin(1.0);
  Eigen::VectorXd weight = reading.Weights(v, density);
  // Patterns grouped by level, lowest first (ties in index order).
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return levels[a] < levels[b]; });
  // V at pattern j's successors: per successor, one fused pass (backup_kernel.h) over the window
  // of j's candidates, sorted along sort_dim[j], that can hold the successor's neighbours, on a
  // copy of their centres, precisions and weights gathered into contiguous arrays and padded to
  // whole packets with neurons that add 0.
  const Eigen::MatrixXd precisions = (0.5 * widths.array().square().inverse()).matrix();
  struct Workspace {
    // Column-major, `total` rows: c has d columns, p s_size; std::vector keeps its capacity.
    std::vector<double> c, p, w, unit, value;
    Eigen::RowVectorXd q, mass, top;  // top: the clip's largest nearby value
    double inside = 0.0;  // neurons in the successors' backups, summed
  };
  const bool clip = !normalized && options_.clip_sigmas > 0.0;
  const double clip_gaussian = clip ? std::exp(-0.5 * options_.clip_sigmas * options_.clip_sigmas)
                                    : std::numeric_limits<double>::infinity();
  const double half_cut2 = 0.5 * cut * cut;
  constexpr int kPacket = internal::kRbfPacket;
  std::vector<Workspace> workspaces(threads);
  auto BackedUpValues = [&](int j, Workspace* ws) {
    const std::vector<int>& list = candidates[j];
    const int count = static_cast<int>(list.size());
    ws->q.setZero(m);
    ws->mass.setZero(m);
    ws->top.setZero(m);
    if (count == 0) return;
    const int total = (count + kPacket - 1) / kPacket * kPacket;
    ws->c.assign(static_cast<std::size_t>(total) * d, 0.0);
    ws->p.assign(static_cast<std::size_t>(total) * s_size, 0.0);
    ws->w.assign(total, 0.0);
    ws->unit.assign(total, 0.0);
    ws->value.assign(total, 0.0);
    for (int l = 0; l < count; ++l) {
      const int i = list[l];
      for (int k = 0; k < d; ++k) ws->c[static_cast<std::size_t>(k) * total + l] = centers(k, i);
      for (int k = 0; k < s_size; ++k) {
        ws->p[static_cast<std::size_t>(k) * total + l] = precisions(k, i);
      }
      ws->w[l] = weight(i);
      ws->unit[l] = 1.0;
      ws->value[l] = v(i);
    }
    const int key_dim = sort_dim[j];
    const double* key = ws->c.data() + static_cast<std::size_t>(key_dim) * total;
    const double* const key_end = key + count;
    for (int a = 0; a < m; ++a) {
      const Eigen::Index c = static_cast<Eigen::Index>(j) * m + a;
      if (failed[c] || !std::isnan(reward(c))) continue;  // no value read off the network
      const double* u = successors.col(c).data();
      const int lo = static_cast<int>(std::lower_bound(key, key_end, u[key_dim] - reach[j]) - key);
      const int hi = static_cast<int>(std::upper_bound(key, key_end, u[key_dim] + reach[j]) - key);
      const int begin = lo / kPacket * kPacket;
      const int end = std::min(total, (hi + kPacket - 1) / kPacket * kPacket);
      if (end <= begin) continue;
      double top = 0.0, inside = 0.0;
      internal::BackupSumsAnyDim(ws->c.data(), ws->p.data(), ws->w.data(), ws->unit.data(),
                                 ws->value.data(), total, begin, end - begin, d, s_size != 1, u,
                                 half_cut2, clip_gaussian, &ws->q(a), &ws->mass(a), &inside,
                                 &top);
      ws->top(a) = top;
      ws->inside += inside;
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
            double read = reading.Value(w.q(a), w.mass(a));
            if (clip) read = std::min(read, w.top(a));
            const double q = failed[c]                 ? 0.0
                             : !std::isnan(reward(c)) ? reward(c)
                                                      : options_.gamma * read;
            best = std::max(best, q);
          }
          backed[j] = std::min(best, 1.0);
          thread_change[t] = std::max(thread_change[t], std::abs(backed[j] - v(j)));
        }
      });
      for (int k = start; k < stop; ++k) {
        const int j = order[k];
        v(j) = backed[j];
        weight(j) = reading.Weight(v(j), density(j));
      }
      for (double c : thread_change) max_change = std::max(max_change, c);
      start = stop;
    }
    if (sweep == 0) {
      double inside = 0.0;
      for (const Workspace& w : workspaces) inside += w.inside;
      const int open = n * m - summary.terminal_successors - summary.failed_successors -
                       summary.terminal_patterns * m;
      summary.mean_neighbours = open > 0 ? inside / open : 0.0;
    }
    summary.max_change.push_back(max_change);
    summary.sweeps = sweep + 1;
    if (max_change < options_.tolerance) {
      summary.converged = true;
      break;
    }
  }
  summary.mean_value_after = v.mean();
  network->set_weights(weight);
  return summary;
}

}  // namespace vfa
