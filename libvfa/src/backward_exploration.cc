#include "vfa/backward_exploration.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <utility>
#include <vector>

#include "vfa/assert.h"
#include "vfa/random.h"

namespace vfa {
namespace {

void DrawUniformAction(const Box& bounds, const Eigen::MatrixXd& set, Rng* rng,
                       Eigen::VectorXd* action) {
  if (set.cols() > 0) {
    const Eigen::Index k = std::min<Eigen::Index>(
        static_cast<Eigen::Index>(Uniform01(rng) * static_cast<double>(set.cols())), set.cols() - 1);
    *action = set.col(k);
    return;
  }
  for (int i = 0; i < bounds.dim(); ++i) {
    (*action)(i) = Uniform(bounds.lower(i), bounds.upper(i), rng);
  }
  // Uniform() is half-open; clamp protects against round-off at a degenerate bound.
  *action = bounds.Clamp(*action);
}

constexpr long long kMaxAimCells = 1 << 20;

// The cells of a grid over a box, bins per dimension, numbered in mixed radix; states outside
// the box fall in the nearest edge cell.
class RegionGrid {
 public:
  RegionGrid(const Box& box, int bins) : box_(box), bins_(bins) {
    cells_ = box.dim() > 0 ? 1 : 0;
    for (int i = 0; i < box.dim() && cells_ <= kMaxAimCells; ++i) cells_ *= bins;
  }
  long long cells() const { return cells_; }
  std::size_t Cell(CRef z) const {
    std::size_t cell = 0;
    for (int i = 0; i < box_.dim(); ++i) {
      const double width = std::max(box_.upper(i) - box_.lower(i), 1e-12);
      const double u = (z(i) - box_.lower(i)) / width * bins_;
      const int bin = std::clamp(static_cast<int>(std::floor(u)), 0, bins_ - 1);
      cell = cell * static_cast<std::size_t>(bins_) + static_cast<std::size_t>(bin);
    }
    return cell;
  }

 private:
  const Box& box_;
  int bins_;
  long long cells_ = 0;
};

// Whether trajectory t aims at a point (kSampledPoint, kSparsestCell) or at the whole region:
// a draw of its own stream, so aim_share < 1 leaves the aimed trajectories' points unchanged.
bool AimsAtPoint(const BackwardExploration::Options& o, int t) {
  if (o.aim_share >= 1.0) return true;
  Rng share_rng = TrialRng(o.seed, static_cast<std::uint64_t>(t), 0xa1bu);
  return Uniform01(&share_rng) < o.aim_share;
}

// Squared distance from z to `aim`, per dimension in units of the box's width.
double ScaledDistanceSquared(const Box& box, CRef aim, CRef z) {
  double sum = 0.0;
  for (int i = 0; i < box.dim(); ++i) {
    const double d = (z(i) - aim(i)) / std::max(box.upper(i) - box.lower(i), 1e-12);
    sum += d * d;
  }
  return sum;
}

// Squared distance of z to the box, each dimension in units of the box's width there.
double ScaledDistanceSquared(const Box& box, CRef z) {
  double sum = 0.0;
  for (int i = 0; i < box.dim(); ++i) {
    const double width = std::max(box.upper(i) - box.lower(i), 1e-12);
    const double outside = std::max({box.lower(i) - z(i), 0.0, z(i) - box.upper(i)}) / width;
    sum += outside * outside;
  }
  return sum;
}

}  // namespace

bool BackwardExploration::Options::IsValid(std::string* error) const {
  std::ostringstream out;
  std::string detail;
  if (num_trajectories < 1) {
    out << "num_trajectories is " << num_trajectories << ", expected >= 1";
  } else if (max_steps < 1) {
    out << "max_steps is " << max_steps << ", expected >= 1";
  } else if (!(gamma > 0.0 && gamma <= 1.0)) {
    out << "gamma is " << gamma << ", expected in (0, 1]";
  } else if (!(persistence >= 0.0 && persistence <= 1.0)) {
    out << "persistence is " << persistence << ", expected in [0, 1]";
  } else if (action_set.cols() > 0 && action_policy == ActionPolicy::kOrnsteinUhlenbeck) {
    out << "action_set is not used with the Ornstein-Uhlenbeck action policy";
  } else if (!action_set.allFinite()) {
    out << "action_set is not finite";
  } else if (!(ou_theta >= 0.0 && ou_theta <= 1.0) || !(ou_sigma >= 0.0 && std::isfinite(ou_sigma))) {
    out << "ou_theta is " << ou_theta << " and ou_sigma " << ou_sigma
        << ", expected ou_theta in [0, 1] and ou_sigma >= 0";
  } else if (state_box.dim() > 0 && !state_box.IsValid(&detail)) {
    out << "state_box: " << detail;
  } else if (reach_region.dim() > 0 && !reach_region.IsValid(&detail)) {
    out << "reach_region: " << detail;
  } else if (retries < 0) {
    out << "retries is " << retries << ", expected >= 0";
  } else if (backtrack_steps < 0 || max_backtracks < 0) {
    out << "backtrack_steps and max_backtracks must be >= 0";
  } else if (bias_region.dim() > 0 && !bias_region.IsValid(&detail)) {
    out << "bias_region: " << detail;
  } else if (!(bias_probability >= 0.0 && bias_probability <= 1.0)) {
    out << "bias_probability is " << bias_probability << ", expected in [0, 1]";
  } else if (!(restart_probability >= 0.0 && restart_probability <= 1.0)) {
    out << "restart_probability is " << restart_probability << ", expected in [0, 1]";
  } else if (restart_tournament < 1) {
    out << "restart_tournament is " << restart_tournament << ", expected >= 1";
  } else if (restart_islands < 1 || restart_islands > num_trajectories) {
    out << "restart_islands is " << restart_islands << ", expected in [1, num_trajectories]";
  } else if (bias_horizon < 0) {
    out << "bias_horizon is " << bias_horizon << ", expected >= 0";
  } else if (bias_candidates < 1) {
    out << "bias_candidates is " << bias_candidates << ", expected >= 1";
  } else if (!(aim_share >= 0.0 && aim_share <= 1.0)) {
    out << "aim_share is " << aim_share << ", expected in [0, 1]";
  } else if (aim_candidates < 1 || aim_bins < 1) {
    out << "aim_candidates is " << aim_candidates << " and aim_bins " << aim_bins
        << ", expected both >= 1";
  } else if (record_every < 1) {
    out << "record_every is " << record_every << ", expected >= 1";
  } else if (predecessor_noise.size() > 0 &&
             !(predecessor_noise.allFinite() && predecessor_noise.minCoeff() >= 0.0)) {
    out << "predecessor_noise has an entry that is negative or not finite";
  } else {
    return true;
  }
  if (error != nullptr) *error = out.str();
  return false;
}

BackwardExploration::BackwardExploration() : BackwardExploration(Options()) {}

BackwardExploration::BackwardExploration(Options options) : options_(std::move(options)) {
  std::string error;
  VFA_THROW_UNLESS(options_.IsValid(&error), "BackwardExploration(): " << error);
}

BackwardExploration::Summary BackwardExploration::Run(const Dynamics& dynamics,
                                                      const TargetSampler& sample_target,
                                                      const StateFilter& accept,
                                                      LabelledPatterns* patterns) const {
  VFA_THROW_UNLESS(patterns != nullptr, "BackwardExploration::Run(): patterns is null");
  VFA_THROW_UNLESS(static_cast<bool>(sample_target),
                   "BackwardExploration::Run(): sample_target is empty");
  VFA_THROW_UNLESS(dynamics.can_step_back(),
                   "BackwardExploration::Run(): the dynamics cannot step back (no P-)");
  const int n = dynamics.state_size();
  const Options& o = options_;
  VFA_THROW_UNLESS(o.state_box.dim() == 0 || o.state_box.dim() == n,
                   "BackwardExploration::Run(): state_box has " << o.state_box.dim()
                       << " dimensions, the dynamics' state has " << n);
  VFA_THROW_UNLESS(o.reach_region.dim() == 0 || o.reach_region.dim() == n,
                   "BackwardExploration::Run(): reach_region has " << o.reach_region.dim()
                       << " dimensions, the dynamics' state has " << n);
  VFA_THROW_UNLESS(o.bias_region.dim() == 0 || o.bias_region.dim() == n,
                   "BackwardExploration::Run(): bias_region has " << o.bias_region.dim()
                       << " dimensions, the dynamics' state has " << n);
  VFA_THROW_UNLESS(o.action_set.cols() == 0 || o.action_set.rows() == dynamics.action_size(),
                   "BackwardExploration::Run(): action_set has " << o.action_set.rows()
                       << " rows, the dynamics take " << dynamics.action_size() << " actions");
  for (Eigen::Index c = 0; c < o.action_set.cols(); ++c) {
    VFA_THROW_UNLESS(dynamics.action_bounds().Contains(o.action_set.col(c)),
                     "BackwardExploration::Run(): action_set column " << c
                         << " lies outside the action bounds");
  }
  VFA_THROW_UNLESS(o.predecessor_noise.size() == 0 || o.predecessor_noise.size() == n,
                   "BackwardExploration::Run(): predecessor_noise has "
                       << o.predecessor_noise.size() << " entries, the dynamics' state has " << n);
  const bool use_reach = o.reach_region.dim() > 0;
  const bool use_bias = o.bias_region.dim() > 0 && o.bias_probability > 0.0;
  auto admissible = [&](const StepBackResult& result, const Eigen::VectorXd& z, bool* left_box) {
    if (!result.ok || !z.allFinite()) {
      *left_box = false;
      return false;
    }
    if ((o.state_box.dim() > 0 && !o.state_box.Contains(z)) || (accept && !accept(z))) {
      *left_box = true;
      return false;
    }
    return true;
  };
  Eigen::VectorXd candidate_action(dynamics.action_size()), candidate(n), rollout(n), rollout_next(n);
  const Box& bounds = dynamics.action_bounds();

  Summary summary;
  std::vector<Eigen::VectorXd> states;
  std::vector<double> values;
  std::vector<int> steps, trajectories;
  std::vector<Eigen::VectorXd> path;
  const bool use_restart = o.restart_probability > 0.0;
  // Every state of the kept trajectories, for restarts, per island (trajectory t restarts only
  // from states of its own island t % restart_islands), with the fresh trajectory each descends
  // from (its root).
  struct Pool {
    std::vector<Eigen::VectorXd> states;
    std::vector<int> steps, roots;
  };
  std::vector<Pool> pools(static_cast<std::size_t>(o.restart_islands));
  // Patterns inside bias_region per root: how many fresh trajectories the region's coverage
  // descends from (restarts from the states nearest the region let a few founders dominate).
  std::vector<int> bias_patterns_of_root(static_cast<std::size_t>(o.num_trajectories), 0);
  // kSparsestCell: patterns per grid cell of bias_region, of the trajectories kept so far.
  const RegionGrid grid(o.bias_region, o.aim_bins);
  std::vector<int> cell_patterns;
  if (o.bias_aim == BiasAim::kSparsestCell && o.bias_region.dim() > 0) {
    VFA_THROW_UNLESS(grid.cells() > 0 && grid.cells() <= kMaxAimCells,
                     "BackwardExploration::Run(): aim_bins " << o.aim_bins << " over "
                         << o.bias_region.dim() << " dimensions gives more than " << kMaxAimCells
                         << " cells");
    cell_patterns.assign(static_cast<std::size_t>(grid.cells()), 0);
  }
  Eigen::VectorXd action(dynamics.action_size()), previous(n);
  const bool noisy = o.predecessor_noise.size() > 0 && o.predecessor_noise.maxCoeff() > 0.0;
  for (int t = 0; t < o.num_trajectories; ++t) {
    std::seed_seq seeds{static_cast<std::uint32_t>(o.seed), static_cast<std::uint32_t>(o.seed >> 32),
                        static_cast<std::uint32_t>(t)};
    Rng rng(seeds);
    // P-, made stochastic by predecessor_noise; without noise (or with zeros) it draws nothing,
    // so the random stream and the patterns are those of the model's own P-.
    auto step_back = [&](CRef next, CRef a, Eigen::VectorXd* z) {
      const StepBackResult result = dynamics.StepBack(next, a, z);
      if (result.ok && noisy) {
        std::normal_distribution<double> normal(0.0, 1.0);
        for (int i = 0; i < n; ++i) (*z)(i) += o.predecessor_noise(i) * normal(rng);
      }
      return result;
    };
    Eigen::VectorXd aim;
    if (o.bias_aim != BiasAim::kRegion && o.bias_region.dim() > 0 && AimsAtPoint(o, t)) {
      Rng aim_rng = TrialRng(o.seed, static_cast<std::uint64_t>(t), 0xa1au);
      if (o.bias_aim == BiasAim::kSampledPoint) {
        aim = UniformPoints(o.bias_region, 1, &aim_rng).col(0);
      } else {
        const Eigen::MatrixXd points = UniformPoints(o.bias_region, o.aim_candidates, &aim_rng);
        Eigen::Index sparsest = 0;
        int fewest = cell_patterns[grid.Cell(points.col(0))];
        for (Eigen::Index c = 1; c < points.cols(); ++c) {
          const int count = cell_patterns[grid.Cell(points.col(c))];
          if (count < fewest) {
            fewest = count;
            sparsest = c;
          }
        }
        aim = points.col(sparsest);
      }
    }
    auto guide_distance = [&](const Eigen::VectorXd& z) {
      return aim.size() > 0 ? ScaledDistanceSquared(o.bias_region, aim, z)
                            : ScaledDistanceSquared(o.bias_region, z);
    };
    // Eq. 2's "states from which the value is already known": with restart_probability, start
    // from a labelled state of an earlier trajectory instead of a target (the closest to
    // bias_region among restart_tournament random ones, if a bias region is given).
    int k0 = 0, root = t;
    Eigen::VectorXd state;
    Pool& pool = pools[static_cast<std::size_t>(t % o.restart_islands)];
    if (use_restart && !pool.states.empty() && Uniform01(&rng) < o.restart_probability) {
      std::size_t pick = 0;
      double best = std::numeric_limits<double>::infinity();
      for (int c = 0; c < o.restart_tournament; ++c) {
        const std::size_t i =
            std::min(pool.states.size() - 1,
                     static_cast<std::size_t>(Uniform01(&rng) * static_cast<double>(pool.states.size())));
        const double d = o.bias_region.dim() > 0 ? guide_distance(pool.states[i]) : 0.0;
        if (d < best) {
          best = d;
          pick = i;
        }
      }
      if (pool.steps[pick] < o.max_steps) {
        state = pool.states[pick];
        k0 = pool.steps[pick];
        root = pool.roots[pick];
        ++summary.restarts;
      }
    }
    if (state.size() == 0) {
      state = sample_target(&rng);
      VFA_THROW_UNLESS(state.size() == n && state.allFinite(),
                       "BackwardExploration::Run(): the target sampler returned a state of size "
                           << state.size() << " (expected " << n << ") or a non-finite one");
    }
    ++summary.trajectories;
    path.assign(1, state);
    bool reached = use_reach && o.reach_region.Contains(state);
    DrawUniformAction(bounds, o.action_set, &rng, &action);
    int backtracks = 0;
    while (k0 + static_cast<int>(path.size()) - 1 < o.max_steps) {
      if (reached && o.stop_at_reach_region) break;
      if (o.action_policy == ActionPolicy::kOrnsteinUhlenbeck) {
        if (path.size() > 1) {
          std::normal_distribution<double> normal(0.0, 1.0);
          for (int i = 0; i < bounds.dim(); ++i) {
            const double centre = 0.5 * (bounds.lower(i) + bounds.upper(i));
            const double half = 0.5 * (bounds.upper(i) - bounds.lower(i));
            action(i) += o.ou_theta * (centre - action(i)) + o.ou_sigma * half * normal(rng);
          }
          action = bounds.Clamp(action);
        }
      } else if (path.size() > 1 &&
                 (o.action_policy == ActionPolicy::kRandom || Uniform01(&rng) >= o.persistence)) {
        DrawUniformAction(bounds, o.action_set, &rng, &action);
      }
      bool stepped = false, left_box = false;
      if (use_bias && Uniform01(&rng) < o.bias_probability) {
        // A biased step: of bias_candidates uniform actions, the admissible predecessor closest
        // to bias_region (the action is then kept as a persistent one would be).
        double best = std::numeric_limits<double>::infinity();
        for (int c = 0; c < o.bias_candidates; ++c) {
          DrawUniformAction(bounds, o.action_set, &rng, &candidate_action);
          bool unused = false;
          const StepBackResult result = step_back(state, candidate_action, &candidate);
          if (!admissible(result, candidate, &unused)) continue;
          double d = guide_distance(candidate);
          rollout = candidate;
          for (int h = 0; h < o.bias_horizon; ++h) {
            const StepBackResult further = step_back(rollout, candidate_action, &rollout_next);
            if (!admissible(further, rollout_next, &unused)) break;
            rollout = rollout_next;
            d = std::min(d, guide_distance(rollout));
          }
          if (d < best) {
            best = d;
            action = candidate_action;
            previous = candidate;
            stepped = true;
          }
        }
        if (stepped) ++summary.biased_steps;
      }
      // The action, then up to `retries` new uniform ones while the predecessor is missing or
      // inadmissible.
      for (int attempt = 0; attempt <= o.retries && !stepped; ++attempt) {
        if (attempt > 0) {
          DrawUniformAction(bounds, o.action_set, &rng, &action);
          ++summary.retries;
        }
        const StepBackResult result = step_back(state, action, &previous);
        stepped = admissible(result, previous, &left_box);
      }
      if (!stepped) {
        // A dead end often comes from an earlier step (e.g. a velocity that makes every
        // predecessor inadmissible): go back backtrack_steps states and explore anew.
        if (o.backtrack_steps > 0 && backtracks < o.max_backtracks && path.size() > 1) {
          ++backtracks;
          ++summary.backtracks;
          const std::size_t pop =
              std::min<std::size_t>(static_cast<std::size_t>(o.backtrack_steps), path.size() - 1);
          path.resize(path.size() - pop);
          state = path.back();
          reached = false;
          for (const Eigen::VectorXd& z : path) reached = reached || (use_reach && o.reach_region.Contains(z));
          DrawUniformAction(bounds, o.action_set, &rng, &action);
          continue;
        }
        ++(left_box ? summary.ended_left_box : summary.ended_no_predecessor);
        break;
      }
      ++summary.steps;
      state = previous;
      path.push_back(state);
      reached = reached || (use_reach && o.reach_region.Contains(state));
      if (reached && o.stop_at_reach_region) {
        ++summary.ended_in_reach_region;
      } else if (k0 + static_cast<int>(path.size()) - 1 == o.max_steps) {
        ++summary.ended_max_steps;
      }
    }
    // A start inside the reach region ends at once.
    if (path.size() == 1 && reached && o.stop_at_reach_region) ++summary.ended_in_reach_region;
    if (use_reach && !reached) continue;
    ++summary.kept_trajectories;
    summary.longest_kept = std::max(summary.longest_kept, k0 + static_cast<int>(path.size()) - 1);
    // A restarted trajectory's first state is already a pattern (of its parent).
    for (std::size_t i = k0 > 0 ? 1 : 0; i < path.size(); ++i) {
      const int k = k0 + static_cast<int>(i);
      if (use_restart) {
        pool.states.push_back(path[i]);
        pool.steps.push_back(k);
        pool.roots.push_back(root);
      }
      if (k % o.record_every != 0) continue;
      if (o.bias_region.dim() > 0 && o.bias_region.Contains(path[i])) {
        ++bias_patterns_of_root[static_cast<std::size_t>(root)];
        if (!cell_patterns.empty()) ++cell_patterns[grid.Cell(path[i])];
      }
      states.push_back(path[i]);
      values.push_back(std::pow(o.gamma, static_cast<double>(k)));
      steps.push_back(k);
      trajectories.push_back(t);
    }
  }
  const int count = static_cast<int>(values.size());
  patterns->Resize(n, count);
  for (int j = 0; j < count; ++j) {
    patterns->states.col(j) = states[j];
    patterns->values(j) = values[j];
    patterns->steps(j) = steps[j];
    patterns->trajectory(j) = trajectories[j];
  }
  summary.patterns = count;
  int bias_patterns = 0, top = 0;
  for (int c : bias_patterns_of_root) {
    summary.bias_region_roots += c > 0 ? 1 : 0;
    bias_patterns += c;
    top = std::max(top, c);
  }
  summary.bias_region_top_root_share = bias_patterns > 0 ? double(top) / bias_patterns : 0.0;
  std::ostringstream message;
  message << summary.kept_trajectories << " of " << summary.trajectories
          << " trajectories kept, " << count << " patterns, " << summary.steps
          << " backward steps, " << summary.retries << " retried actions, " << summary.backtracks
          << " backtracks, " << summary.biased_steps << " biased steps, " << summary.restarts << " restarts from labelled states (ended: " << summary.ended_no_predecessor << " no predecessor, "
          << summary.ended_left_box << " left box, " << summary.ended_max_steps << " max steps, "
          << summary.ended_in_reach_region << " in reach region), longest kept "
          << summary.longest_kept;
  if (o.bias_region.dim() > 0) {
    message << "; " << bias_patterns << " patterns in the bias region, from "
            << summary.bias_region_roots << " roots (the largest "
            << 100.0 * summary.bias_region_top_root_share << "%)";
  }
  summary.message = message.str();
  return summary;
}

const char* ToString(BackwardExploration::ActionPolicy policy) {
  switch (policy) {
    case BackwardExploration::ActionPolicy::kRandom: return "random";
    case BackwardExploration::ActionPolicy::kPersistent: return "persistent";
    case BackwardExploration::ActionPolicy::kOrnsteinUhlenbeck: return "ou";
  }
  return "unknown";
}

BackwardExploration::ActionPolicy BackwardActionPolicyFromString(const std::string& name) {
  if (name == "random") return BackwardExploration::ActionPolicy::kRandom;
  if (name == "persistent") return BackwardExploration::ActionPolicy::kPersistent;
  if (name == "ou") return BackwardExploration::ActionPolicy::kOrnsteinUhlenbeck;
  throw std::invalid_argument("BackwardActionPolicyFromString(): '" + name +
                              "' is not an action policy; expected random, persistent or ou");
}

}  // namespace vfa
