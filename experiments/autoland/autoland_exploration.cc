#include "autoland/autoland_exploration.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <unordered_map>
#include <cstdio>
#include <random>
#include <sstream>
#include <utility>

#include "autoland/autoland_evaluation.h"
#include "autoland/autoland_projections.h"
#include "autoland/autoland_value_function.h"
#include "common/patterns_csv.h"
#include "vfa/assert.h"
#include "vfa/dynamics/aircraft_model.h"
#include "vfa/pattern_value_iteration.h"
#include "vfa/random.h"

namespace vfa::experiments {

std::vector<Eigen::VectorXd> TrainingStarts(const dynamics::AutolandTask& task, int count,
                                            std::uint64_t seed) {
  return SeededStarts(task, count, seed, 0x7a1u);
}

Box StartTargetHull(const dynamics::AutolandTask& task) {
  const Box& start = task.options().start_region;
  const Box& target = task.options().target_region;
  Eigen::VectorXd lower = dynamics::AircraftStateToPaperUnits(start.lower.cwiseMin(target.lower));
  Eigen::VectorXd upper = dynamics::AircraftStateToPaperUnits(start.upper.cwiseMax(target.upper));
  lower(dynamics::kDh) = 0.0;  // The target region's d_h entry is not a height range.
  const Eigen::VectorXd margin = 0.1 * (upper - lower);
  lower -= margin;
  upper += margin;
  lower(dynamics::kDh) = 0.0;
  lower(dynamics::kVx) = std::max(lower(dynamics::kVx), 0.0);
  return Box(dynamics::AircraftStateFromPaperUnits(lower), dynamics::AircraftStateFromPaperUnits(upper));
}

LabelledPatterns LabelLandedEpisodes(const std::vector<dynamics::AutolandEpisode>& episodes,
                                     double gamma, int record_every, int trajectory_offset,
                                     int failed_level) {
  VFA_THROW_UNLESS(gamma > 0.0 && gamma <= 1.0,
                   "LabelLandedEpisodes(): gamma is " << gamma << ", expected in (0, 1]");
  VFA_THROW_UNLESS(record_every >= 1,
                   "LabelLandedEpisodes(): record_every is " << record_every << ", expected >= 1");
  std::vector<int> columns, steps, trajectories;
  std::vector<bool> landed;
  std::vector<const Eigen::MatrixXd*> sources;
  for (std::size_t e = 0; e < episodes.size(); ++e) {
    const dynamics::AutolandEpisode& episode = episodes[e];
    const bool success = episode.outcome == dynamics::AutolandOutcome::kLanded;
    if (!success && failed_level < 0) continue;
    const int last = static_cast<int>(episode.states.cols()) - 1;
    if (last < 0) continue;  // Not traced.
    for (int t = last; t >= 0; --t) {
      const int k = last - t;  // Steps from state t to the episode's last state.
      if (k % record_every != 0) continue;
      sources.push_back(&episode.states);
      columns.push_back(t);
      steps.push_back(success ? k : failed_level + k);
      landed.push_back(success);
      trajectories.push_back(trajectory_offset + static_cast<int>(e));
    }
  }
  LabelledPatterns p;
  const int n = static_cast<int>(columns.size());
  const int dim = n > 0 ? static_cast<int>(sources[0]->rows()) : 0;
  p.Resize(dim, n);
  for (int j = 0; j < n; ++j) {
    p.states.col(j) = sources[j]->col(columns[j]);
    p.values(j) = landed[j] ? std::pow(gamma, steps[j]) : 0.0;
    p.steps(j) = steps[j];
    p.trajectory(j) = trajectories[j];
  }
  return p;
}

LabelledPatterns ThinHighPatterns(const LabelledPatterns& patterns, double height, int every) {
  VFA_THROW_UNLESS(every >= 1, "ThinHighPatterns(): every is " << every << ", expected >= 1");
  VFA_THROW_UNLESS(patterns.size() == 0 || patterns.states.rows() == 5,
                   "ThinHighPatterns(): states of size " << patterns.states.rows()
                                                         << ", expected 5");
  std::vector<int> kept;
  for (int j = 0; j < patterns.size(); ++j) {
    if (patterns.states(dynamics::kDh, j) <= height || patterns.steps(j) % every == 0) {
      kept.push_back(j);
    }
  }
  return SubsetPatterns(patterns, kept);
}

LabelledPatterns SubsetPatterns(const LabelledPatterns& patterns, const std::vector<int>& kept) {
  for (int j : kept) {
    VFA_THROW_UNLESS(j >= 0 && j < patterns.size(),
                     "SubsetPatterns(): index " << j << " of " << patterns.size() << " patterns");
  }
  LabelledPatterns out;
  out.states = patterns.states(Eigen::all, kept);
  out.values = patterns.values(kept);
  out.steps = patterns.steps(kept);
  out.trajectory = patterns.trajectory(kept);
  return out;
}

std::vector<int> LeastDensePoints(const RbfNetwork& network, const Eigen::MatrixXd& points,
                                  int count) {
  VFA_THROW_UNLESS(count >= 0 && count <= points.cols(),
                   "LeastDensePoints(): count is " << count << ", expected 0 to "
                                                   << points.cols());
  const Eigen::VectorXd density = NeuronDensity(network, points);
  std::vector<int> order(points.cols());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return density(a) < density(b); });
  order.resize(count);
  return order;
}

LabelledPatterns PatternsWhereThin(const LabelledPatterns& patterns, const RbfNetwork& network,
                                   double fill, int threads) {
  VFA_THROW_UNLESS(fill > 0.0, "PatternsWhereThin(): fill is " << fill << ", expected > 0");
  if (patterns.size() == 0) return patterns;
  const Eigen::VectorXd density = NeuronDensity(network, patterns.states, threads);
  std::vector<int> kept;
  for (int j = 0; j < patterns.size(); ++j) {
    if (density(j) < fill) kept.push_back(j);
  }
  return SubsetPatterns(patterns, kept);
}

LabelledPatterns FailedStatesNear(const LabelledPatterns& patterns, int failed_level,
                                  const RbfNetwork& landed_neurons, double near) {
  VFA_THROW_UNLESS(near > 0.0 && failed_level >= 0,
                   "FailedStatesNear(): near is " << near << " and failed_level " << failed_level
                                                  << ", expected > 0 and >= 0");
  std::vector<int> failed, kept;
  for (int j = 0; j < patterns.size(); ++j) {
    (patterns.steps(j) >= failed_level ? failed : kept).push_back(j);
  }
  if (!failed.empty() && landed_neurons.num_neurons() > 0) {
    const Eigen::VectorXd density =
        NeuronDensity(landed_neurons, SubsetPatterns(patterns, failed).states);
    for (std::size_t i = 0; i < failed.size(); ++i) {
      if (density(static_cast<Eigen::Index>(i)) >= near) kept.push_back(failed[i]);
    }
    std::sort(kept.begin(), kept.end());
  }
  return SubsetPatterns(patterns, kept);
}

void AppendPatterns(const LabelledPatterns& more, LabelledPatterns* patterns) {
  VFA_THROW_UNLESS(patterns != nullptr, "AppendPatterns(): patterns is null");
  if (more.size() == 0) return;
  if (patterns->size() == 0) {
    *patterns = more;
    return;
  }
  VFA_THROW_UNLESS(more.states.rows() == patterns->states.rows(),
                   "AppendPatterns(): states of size " << more.states.rows() << " and "
                                                       << patterns->states.rows());
  const int old = patterns->size(), added = more.size();
  patterns->states.conservativeResize(Eigen::NoChange, old + added);
  patterns->states.rightCols(added) = more.states;
  patterns->values.conservativeResize(old + added);
  patterns->values.tail(added) = more.values;
  patterns->steps.conservativeResize(old + added);
  patterns->steps.tail(added) = more.steps;
  patterns->trajectory.conservativeResize(old + added);
  patterns->trajectory.tail(added) = more.trajectory;
}

EpsilonController::EpsilonController(std::unique_ptr<dynamics::AircraftController> inner,
                                     double epsilon)
    : AircraftController(inner ? inner->action_bounds() : Box()),
      inner_(std::move(inner)),
      epsilon_(epsilon) {
  VFA_THROW_UNLESS(inner_ != nullptr, "EpsilonController(): null controller");
  VFA_THROW_UNLESS(epsilon_ >= 0.0 && epsilon_ <= 1.0,
                   "EpsilonController(): epsilon is " << epsilon_ << ", expected in [0, 1]");
}

std::unique_ptr<dynamics::AircraftController> EpsilonController::Clone() const {
  return std::make_unique<EpsilonController>(inner_->Clone(), epsilon_);
}

void EpsilonController::DoAct(CRef state, std::mt19937_64* rng, Eigen::VectorXd* action) {
  // The inner controller decides every step (so a stateful one keeps its history); the noise
  // replaces its action.
  inner_->Act(state, rng, action);
  if (epsilon_ > 0.0 && Uniform01(rng) < epsilon_) {
    const Box& bounds = action_bounds();
    for (int i = 0; i < bounds.dim(); ++i) (*action)(i) = Uniform(bounds.lower(i), bounds.upper(i), rng);
    *action = bounds.Clamp(*action);
  }
}


// exploration=forward: random-policy episodes on the method's P+ from training starts; the
// states of those that land are labelled gamma^(steps to touchdown) (eq. 2 forwards).
LabelledPatterns ExploreForwards(const AutolandConfig& config, const dynamics::AutolandTask& task,
                                 const Dynamics& forward, nlohmann::json* info) {
  const dynamics::RandomController random(forward.action_bounds());
  const std::vector<Eigen::VectorXd> starts = TrainingStarts(task, config.forward_episodes, config.seed);
  const std::vector<dynamics::AutolandEpisode> episodes =
      FlyEpisodes(forward, task, random, starts, config.seed, config.threads,
                  config.forward_episodes, "forward exploration");
  LabelledPatterns patterns = LabelLandedEpisodes(episodes, config.gamma, config.record_every, 0);
  const nlohmann::json stats = EpisodeStatistics(episodes);
  std::fprintf(stderr, "[2/5] forward exploration: %d of %d random episodes on P+ landed, %d patterns\n",
               stats["successes"].get<int>(), config.forward_episodes, patterns.size());
  *info = {{"mode", "forward"}, {"episodes", config.forward_episodes},
           {"landed", stats["successes"]}, {"outcomes", stats["outcomes"]},
           {"patterns", patterns.size()}};
  return patterns;
}

namespace {

// combined_zeros_near_fill: the failed episodes' states of `round` kept only where the neurons
// its landed states would get in the refit (UntrainedNeurons, in the refit's scaling box) are
// dense, so that the zeros weigh against V where the round raised it and nowhere else.
LabelledPatterns ZerosNearFill(const AutolandConfig& config, const LabelledPatterns& patterns,
                               const LabelledPatterns& round, int failed_level) {
  std::vector<int> landed;
  for (int j = 0; j < round.size(); ++j) {
    if (round.steps(j) < failed_level) landed.push_back(j);
  }
  RbfNetwork neurons(5);
  if (!landed.empty()) {
    LabelledPatterns all = patterns;
    AppendPatterns(round, &all);
    const LabelledPatterns fill = SubsetPatterns(round, landed);
    neurons = UntrainedNeurons(config, fill.states, fill.values, PatternScalingBox(all.states),
                               fill.size());
  }
  return FailedStatesNear(round, failed_level, neurons, config.combined_zeros_near_fill);
}

}  // namespace

// exploration=combined (the paper's future work): rounds of greedy episodes with the current
// value function on P+ from fresh training starts (epsilon-noisy), whose landed states are
// labelled gamma^(steps to touchdown) and added to the patterns; the value function is refitted
// from all patterns after each round that added any.
nlohmann::json CombineExploration(const AutolandConfig& config, const dynamics::AutolandTask& task,
                                  const std::shared_ptr<const Dynamics>& forward,
                                  const Dynamics& plant, const ValueFit& fit, LabelledPatterns* patterns,
                                  std::shared_ptr<RbfNetwork>* value_function,
                                  nlohmann::json* fit_info) {
  VFA_THROW_UNLESS(forward != nullptr && fit && patterns != nullptr && value_function != nullptr &&
                       *value_function != nullptr && fit_info != nullptr,
                   "CombineExploration(): null argument");
  nlohmann::json rounds = nlohmann::json::array();
  const int n = config.combined_episodes;
  const bool thin_starts = config.combined_starts == "thin";
  const int drawn = thin_starts ? n * config.combined_start_pool : n;  // Starts drawn per round.
  const std::vector<Eigen::VectorXd> all_starts =
      TrainingStarts(task, drawn * config.combined_rounds, config.seed);
  for (int r = 0; r < config.combined_rounds; ++r) {
    std::vector<Eigen::VectorXd> starts(all_starts.begin() + r * drawn,
                                        all_starts.begin() + (r + 1) * drawn);
    if (thin_starts) {
      Eigen::MatrixXd points(starts.front().size(), drawn);
      for (int k = 0; k < drawn; ++k) points.col(k) = starts[k];
      std::vector<Eigen::VectorXd> thinnest;
      for (int k : LeastDensePoints(**value_function, points, n)) thinnest.push_back(starts[k]);
      starts = std::move(thinnest);
    }
    const EpsilonController policy(
        MakeGreedy(config, task, forward, *value_function),
        config.combined_epsilon);
    const std::vector<dynamics::AutolandEpisode> episodes =
        FlyEpisodes(plant, task, policy, starts, config.seed + 1 + r, config.threads, n,
                    "combined round " + std::to_string(r + 1));
    const int offset = patterns->size() > 0 ? patterns->trajectory.maxCoeff() + 1 : 0;
    // Failed episodes' states go after every existing level (value iteration's order).
    const int failed_level = config.combined_label == "visited"
                                 ? (patterns->size() > 0 ? patterns->steps.maxCoeff() + 1 : 0)
                                 : -1;
    const LabelledPatterns labelled =
        LabelLandedEpisodes(episodes, config.gamma, config.record_every, offset, failed_level);
    LabelledPatterns landed =
        config.combined_fill > 0.0
            ? PatternsWhereThin(labelled, **value_function, config.combined_fill, config.Threads())
            : labelled;
    if (config.combined_zeros_near_fill > 0.0) {
      landed = ZerosNearFill(config, *patterns, landed, failed_level);
    }
    const nlohmann::json stats = EpisodeStatistics(episodes);
    std::fprintf(stderr, "[2/5] combined round %d: %d of %d greedy episodes on the %s landed, "
                 "%d new patterns of %d labelled\n",
                 r + 1, stats["successes"].get<int>(), n,
                 FlightPlantName(config.combined_plant, config).c_str(), landed.size(),
                 labelled.size());
    rounds.push_back({{"round", r + 1}, {"episodes", n}, {"landed", stats["successes"]},
                      {"outcomes", stats["outcomes"]}, {"labelled", labelled.size()},
                      {"new_patterns", landed.size()}});
    if (failed_level >= 0) {
      rounds.back()["zero_patterns"] = (landed.steps.array() >= failed_level).count();
    }
    if (landed.size() == 0) continue;
    AppendPatterns(landed, patterns);
    *value_function = std::make_shared<RbfNetwork>(fit(*patterns, fit_info));
  }
  return {{"rounds", rounds}, {"epsilon", config.combined_epsilon}, {"plant", config.combined_plant},
          {"label", config.combined_label}, {"starts", config.combined_starts},
          {"fill", config.combined_fill}, {"zeros_near_fill", config.combined_zeros_near_fill},
          {"patterns", patterns->size()}};
}

TimeReversed::TimeReversed(std::shared_ptr<const Dynamics> model)
    : Dynamics(model ? model->state_size() : 1, model ? model->action_size() : 1,
               model ? model->time_step() : 1.0, model ? model->action_bounds() : Box()),
      model_(std::move(model)) {
  VFA_THROW_UNLESS(model_ != nullptr, "TimeReversed(): null model");
}

std::unique_ptr<Dynamics> TimeReversed::Clone() const {
  return std::make_unique<TimeReversed>(std::shared_ptr<const Dynamics>(model_->Clone()));
}

void TimeReversed::DoStep(CRef state, CRef action, Eigen::VectorXd* next_state) const {
  if (!model_->can_step_back() || !model_->StepBack(state, action, next_state).ok) {
    next_state->setConstant(state.size(), std::numeric_limits<double>::quiet_NaN());
  }
}

StepBackResult TimeReversed::DoStepBack(CRef next_state, CRef action, Eigen::VectorXd* state) const {
  return model_->TryStep(next_state, action, state);
}

LabelledPatterns JoinTrajectories(const LabelledPatterns& forward, const LabelledPatterns& labelled,
                                  const Box& scale, double radius, double gamma,
                                  int trajectory_offset) {
  VFA_THROW_UNLESS(radius > 0.0 && std::isfinite(radius),
                   "JoinTrajectories(): radius is " << radius << ", expected > 0");
  VFA_THROW_UNLESS(gamma > 0.0 && gamma <= 1.0,
                   "JoinTrajectories(): gamma is " << gamma << ", expected in (0, 1]");
  const int n = scale.dim();
  VFA_THROW_UNLESS((forward.size() == 0 || forward.states.rows() == n) &&
                       (labelled.size() == 0 || labelled.states.rows() == n),
                   "JoinTrajectories(): states and scale box sizes differ");
  LabelledPatterns out;
  out.states.resize(n, 0);
  if (forward.size() == 0 || labelled.size() == 0) return out;
  const Eigen::VectorXd width = (scale.upper - scale.lower).cwiseMax(1e-300);
  auto cell_of = [&](CRef z, int axis) {
    return static_cast<long long>(std::floor((z(axis) - scale.lower(axis)) / width(axis) / radius));
  };
  auto key_of = [&](const std::vector<long long>& cell) {
    std::uint64_t key = 1469598103934665603ULL;  // FNV-1a over the cell coordinates.
    for (long long c : cell) key = (key ^ static_cast<std::uint64_t>(c)) * 1099511628211ULL;
    return key;
  };
  std::unordered_map<std::uint64_t, std::vector<int>> grid;
  std::vector<long long> cell(n);
  for (int j = 0; j < labelled.size(); ++j) {
    for (int i = 0; i < n; ++i) cell[i] = cell_of(labelled.states.col(j), i);
    grid[key_of(cell)].push_back(j);
  }
  // Fewest steps to the target through a labelled state within radius of z (-1 if none): the
  // 3^n neighbouring cells hold every candidate.
  auto best_join = [&](CRef z) {
    std::vector<long long> base(n), c(n);
    for (int i = 0; i < n; ++i) base[i] = cell_of(z, i);
    int best = -1;
    int combos = 1;
    for (int i = 0; i < n; ++i) combos *= 3;
    for (int m = 0; m < combos; ++m) {
      int rest = m;
      for (int i = 0; i < n; ++i, rest /= 3) c[i] = base[i] + rest % 3 - 1;
      const auto it = grid.find(key_of(c));
      if (it == grid.end()) continue;
      for (int j : it->second) {
        const double d = ((labelled.states.col(j) - z).cwiseAbs().cwiseQuotient(width)).maxCoeff();
        const int k = labelled.steps(j);
        if (d <= radius && k >= 0 && (best < 0 || k < best)) best = k;
      }
    }
    return best;
  };
  // Group the forward patterns by trajectory, in step order.
  std::unordered_map<int, std::vector<int>> by_trajectory;
  std::vector<int> order;
  for (int j = 0; j < forward.size(); ++j) {
    auto [it, inserted] = by_trajectory.try_emplace(forward.trajectory(j));
    if (inserted) order.push_back(forward.trajectory(j));
    it->second.push_back(j);
  }
  std::vector<Eigen::VectorXd> states;
  std::vector<int> steps, trajectories;
  for (int id : order) {
    std::vector<int>& members = by_trajectory[id];
    std::sort(members.begin(), members.end(),
              [&](int a, int b) { return forward.steps(a) < forward.steps(b); });
    // to_go[i]: fewest steps to the target from member i through a join at it or later.
    std::vector<long long> to_go(members.size(), -1);
    for (int i = static_cast<int>(members.size()) - 1; i >= 0; --i) {
      const int here = best_join(forward.states.col(members[i]));
      long long best = here;
      if (i + 1 < static_cast<int>(members.size()) && to_go[i + 1] >= 0) {
        const long long later =
            to_go[i + 1] + forward.steps(members[i + 1]) - forward.steps(members[i]);
        if (best < 0 || later < best) best = later;
      }
      to_go[i] = best;
    }
    for (std::size_t i = 0; i < members.size(); ++i) {
      if (to_go[i] < 0) continue;
      states.push_back(forward.states.col(members[i]));
      steps.push_back(static_cast<int>(to_go[i]));
      trajectories.push_back(trajectory_offset + id);
    }
  }
  const int count = static_cast<int>(states.size());
  out.Resize(n, count);
  for (int j = 0; j < count; ++j) {
    out.states.col(j) = states[j];
    out.steps(j) = steps[j];
    out.values(j) = std::pow(gamma, steps[j]);
    out.trajectory(j) = trajectories[j];
  }
  return out;
}

BackwardExploration::Options SearchOptions(const AutolandConfig& config) {
  BackwardExploration::Options o;
  o.num_trajectories = config.trajectories;
  o.max_steps = config.max_steps_back;
  o.gamma = config.gamma;
  o.action_policy = BackwardActionPolicyFromString(config.action_policy);
  o.persistence = config.persistence;
  o.ou_theta = config.ou_theta;
  o.ou_sigma = config.ou_sigma;
  o.retries = config.retries;
  o.backtrack_steps = config.backtrack_steps;
  o.max_backtracks = config.max_backtracks;
  return o;
}

LabelledPatterns ExploreBidirectional(const AutolandConfig& config, const dynamics::AutolandTask& task,
                                      const std::shared_ptr<const Dynamics>& forward,
                                      const Box& box, const LabelledPatterns& backward,
                                      nlohmann::json* info) {
  VFA_THROW_UNLESS(forward != nullptr && info != nullptr, "ExploreBidirectional(): null argument");
  BackwardExploration::Options o = SearchOptions(config);
  o.num_trajectories = config.forward_trajectories;
  o.state_box = box;
  o.record_every = 1;
  o.seed = config.seed ^ 0xf0d0ULL;
  auto sample_start = [&task](Rng* rng) { return task.SampleStart(rng); };
  auto airborne = [](CRef z) { return z(dynamics::kDh) > 0.0; };
  LabelledPatterns trajectories;
  const BackwardExploration::Summary s =
      BackwardExploration(o).Run(TimeReversed(forward), sample_start, airborne, &trajectories);
  const int offset = backward.size() > 0 ? backward.trajectory.maxCoeff() + 1 : 0;
  LabelledPatterns joined =
      JoinTrajectories(trajectories, backward, box, config.join_radius, config.gamma, offset);
  if (config.record_every > 1 && joined.size() > 0) {
    // Thin like backward exploration (every record_every-th state of each trajectory).
    std::vector<int> keep;
    for (int j = 0; j < joined.size(); ++j) {
      if (j % config.record_every == 0) keep.push_back(j);
    }
    joined = SubsetPatterns(joined, keep);
  }
  int joined_trajectories = 0, in_start = 0;
  for (int j = 0; j < joined.size(); ++j) {
    joined_trajectories += j == 0 || joined.trajectory(j) != joined.trajectory(j - 1);
    in_start += task.options().start_region.Contains(joined.states.col(j));
  }
  std::fprintf(stderr, "[2/5] forward exploration: %s; %d trajectories joined the backward patterns, "
               "%d patterns (%d in the start region)\n", s.message.c_str(), joined_trajectories,
               joined.size(), in_start);
  *info = {{"message", s.message}, {"trajectories", s.trajectories}, {"steps", s.steps},
           {"joined_trajectories", joined_trajectories}, {"patterns", joined.size()},
           {"patterns_in_start_region", in_start}, {"join_radius", config.join_radius}};
  return joined;
}

}  // namespace vfa::experiments
