#include "autoland/autoland_exploration.h"

#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>
#include <utility>

#include "autoland/autoland_evaluation.h"
#include "vfa/assert.h"
#include "vfa/random.h"

namespace vfa::experiments {

std::vector<Eigen::VectorXd> TrainingStarts(const dynamics::AutolandTask& task, int count,
                                            std::uint64_t seed) {
  return SeededStarts(task, count, seed, 0x7a1u);
}

LabelledPatterns LabelLandedEpisodes(const std::vector<dynamics::AutolandEpisode>& episodes,
                                     double gamma, int record_every, int trajectory_offset) {
  VFA_THROW_UNLESS(gamma > 0.0 && gamma <= 1.0,
                   "LabelLandedEpisodes(): gamma is " << gamma << ", expected in (0, 1]");
  VFA_THROW_UNLESS(record_every >= 1,
                   "LabelLandedEpisodes(): record_every is " << record_every << ", expected >= 1");
  std::vector<int> columns, steps, trajectories;
  std::vector<const Eigen::MatrixXd*> sources;
  for (std::size_t e = 0; e < episodes.size(); ++e) {
    const dynamics::AutolandEpisode& episode = episodes[e];
    if (episode.outcome != dynamics::AutolandOutcome::kLanded) continue;
    const int last = static_cast<int>(episode.states.cols()) - 1;
    if (last < 0) continue;  // Not traced.
    for (int t = last; t >= 0; --t) {
      const int k = last - t;  // Steps from state t to the touchdown state.
      if (k % record_every != 0) continue;
      sources.push_back(&episode.states);
      columns.push_back(t);
      steps.push_back(k);
      trajectories.push_back(trajectory_offset + static_cast<int>(e));
    }
  }
  LabelledPatterns p;
  const int n = static_cast<int>(columns.size());
  const int dim = n > 0 ? static_cast<int>(sources[0]->rows()) : 0;
  p.states.resize(dim, n);
  p.values.resize(n);
  p.steps.resize(n);
  p.trajectory.resize(n);
  for (int j = 0; j < n; ++j) {
    p.states.col(j) = sources[j]->col(columns[j]);
    p.values(j) = std::pow(gamma, steps[j]);
    p.steps(j) = steps[j];
    p.trajectory(j) = trajectories[j];
  }
  return p;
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

// Every labelled pattern (before max_patterns' subset) in SI units, the value function's input:
// for `vfa compare-fitters` and anyone refitting the value function.
std::string PatternsCsv(const LabelledPatterns& p) {
  std::ostringstream out;
  out.precision(17);
  out << "d_x_m,d_h_m,alpha_rad,v_x_mps,v_h_mps,value,steps,trajectory\n";
  for (int j = 0; j < p.size(); ++j) {
    for (int i = 0; i < p.states.rows(); ++i) out << p.states(i, j) << ',';
    out << p.values(j) << ',' << p.steps(j) << ',' << p.trajectory(j) << '\n';
  }
  return out.str();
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

// exploration=combined (the paper's future work): rounds of greedy episodes with the current
// value function on P+ from fresh training starts (epsilon-noisy), whose landed states are
// labelled gamma^(steps to touchdown) and added to the patterns; the value function is refitted
// from all patterns after each round that added any.
nlohmann::json CombineExploration(const AutolandConfig& config, const dynamics::AutolandTask& task,
                                  const std::shared_ptr<const Dynamics>& forward,
                                  const ValueFit& fit, LabelledPatterns* patterns,
                                  std::shared_ptr<RbfNetwork>* value_function,
                                  nlohmann::json* fit_info) {
  VFA_THROW_UNLESS(forward != nullptr && fit && patterns != nullptr && value_function != nullptr &&
                       *value_function != nullptr && fit_info != nullptr,
                   "CombineExploration(): null argument");
  nlohmann::json rounds = nlohmann::json::array();
  const int n = config.combined_episodes;
  const std::vector<Eigen::VectorXd> all_starts =
      TrainingStarts(task, n * config.combined_rounds, config.seed);
  for (int r = 0; r < config.combined_rounds; ++r) {
    const std::vector<Eigen::VectorXd> starts(all_starts.begin() + r * n, all_starts.begin() + (r + 1) * n);
    const EpsilonController policy(
        std::make_unique<GreedyController>(forward, *value_function, config.argmax),
        config.combined_epsilon);
    const std::vector<dynamics::AutolandEpisode> episodes =
        FlyEpisodes(*forward, task, policy, starts, config.seed + 1 + r, config.threads, n,
                    "combined round " + std::to_string(r + 1));
    const int offset = patterns->size() > 0 ? patterns->trajectory.maxCoeff() + 1 : 0;
    const LabelledPatterns landed = LabelLandedEpisodes(episodes, config.gamma, config.record_every, offset);
    const nlohmann::json stats = EpisodeStatistics(episodes);
    std::fprintf(stderr, "[2/5] combined round %d: %d of %d greedy episodes on P+ landed, %d new patterns\n",
                 r + 1, stats["successes"].get<int>(), n, landed.size());
    rounds.push_back({{"round", r + 1}, {"episodes", n}, {"landed", stats["successes"]},
                      {"outcomes", stats["outcomes"]}, {"new_patterns", landed.size()}});
    if (landed.size() == 0) continue;
    AppendPatterns(landed, patterns);
    *value_function = std::make_shared<RbfNetwork>(fit(*patterns, fit_info));
  }
  return {{"rounds", rounds}, {"epsilon", config.combined_epsilon}, {"patterns", patterns->size()}};
}

}  // namespace vfa::experiments
