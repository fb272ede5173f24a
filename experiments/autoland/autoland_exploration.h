#pragma once

// Exploration modes of `vfa autoland` besides the paper's backward exploration (key
// `exploration`, docs/autoland.md): forward exploration alone (label the states of forward
// episodes that happen to land) and the paper's future work, combined forward and backward
// exploration (label the states of greedy episodes that land with the model, then refit).

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "autoland/autoland_config.h"
#include "vfa/rbf_network.h"

#include "vfa/backward_exploration.h"
#include "vfa/dynamics/aircraft_controllers.h"
#include "vfa/dynamics/autoland.h"
#include "vfa/dynamics/autoland_episodes.h"

namespace vfa::experiments {

/// Training starts of forward exploration: start k is task.SampleStart(Rng(seed_seq{seed,
/// 0x7a1, k})), a different stream from EvaluationStarts' for any pair of seeds.
std::vector<Eigen::VectorXd> TrainingStarts(const dynamics::AutolandTask& task, int count,
                                            std::uint64_t seed);

/// The bounding box of the task's start and target regions, widened by 10% of each range, d_h
/// and V_x from 0 (SI units): where landings fly. Backward exploration's `backward_box=hull`,
/// the `projection_data=box` exploration and Q-learning's `regions` grid use it.
Box StartTargetHull(const dynamics::AutolandTask& task);

/// Eq. 2 along landed episodes: every state of a traced episode that landed after T steps gets
/// V = gamma^(T - t) (the touchdown state itself V = 1), every record_every-th t kept; episodes
/// that are not traced add nothing. Episodes that did not land add nothing if failed_level < 0;
/// otherwise their states are added too, with V = 0 and steps = failed_level + (T - t), as start
/// values for value iteration to back up (combined_label=visited): the levels put them after
/// every backward pattern, the state nearest the failure first. `trajectory_offset` numbers the
/// episodes' trajectories after the existing ones. @throws std::invalid_argument on gamma
/// outside (0, 1] or record_every < 1.
LabelledPatterns LabelLandedEpisodes(const std::vector<dynamics::AutolandEpisode>& episodes,
                                     double gamma, int record_every, int trajectory_offset,
                                     int failed_level = -1);

/// The patterns higher than `height` (d_h, m) kept only where steps % every == 0, all others
/// kept, in order (record_high_every): along a trajectory high up the successive states are
/// close in widths and thinning them costs little coverage, while near the ground, where the
/// d_h widths shrink, each state counts. every = 1 keeps everything. @throws
/// std::invalid_argument if every < 1 or the state size is not 5.
LabelledPatterns ThinHighPatterns(const LabelledPatterns& patterns, double height, int every);

/// The patterns whose indices are `kept`, in that order. @throws std::invalid_argument on an
/// index outside the patterns.
LabelledPatterns SubsetPatterns(const LabelledPatterns& patterns, const std::vector<int>& kept);

/// The indices of the `count` points (columns) where `network`'s neurons are least dense
/// (NeuronDensity), in increasing density, ties in index order (combined_starts=thin).
/// @throws std::invalid_argument unless 0 <= count <= the number of points.
std::vector<int> LeastDensePoints(const RbfNetwork& network, const Eigen::MatrixXd& points,
                                  int count);

/// The patterns at whose states `network`'s NeuronDensity is below `fill`, in order
/// (combined_fill), the densities computed on `threads` threads.
/// @throws std::invalid_argument unless fill > 0 and threads >= 1.
LabelledPatterns PatternsWhereThin(const LabelledPatterns& patterns, const RbfNetwork& network,
                                   double fill, int threads = 1);

/// The patterns with steps < failed_level (landed episodes' states) all kept, and those with
/// steps >= failed_level (failed episodes' states, LabelLandedEpisodes) kept only where
/// `landed_neurons`' NeuronDensity is at least `near`, in order (combined_zeros_near_fill).
/// @throws std::invalid_argument unless near > 0 and failed_level >= 0.
LabelledPatterns FailedStatesNear(const LabelledPatterns& patterns, int failed_level,
                                  const RbfNetwork& landed_neurons, double near);

/// Appends `more` to `patterns` (sizes must agree unless one is empty).
void AppendPatterns(const LabelledPatterns& more, LabelledPatterns* patterns);

/// exploration=forward: config.forward_episodes random-policy episodes on `forward` (the
/// method's P+) from TrainingStarts(config.seed); the states of those that land become patterns.
LabelledPatterns ExploreForwards(const AutolandConfig& config, const dynamics::AutolandTask& task,
                                 const Dynamics& forward, nlohmann::json* info);

/// The search settings backward exploration and bidirectional exploration share (trajectories,
/// K, gamma, action policy, retries, backtracking) from the config; the caller adds the rest.
BackwardExploration::Options SearchOptions(const AutolandConfig& config);

/// exploration=bidirectional: forward trajectories from training starts on `forward` (P+, with
/// backward exploration's retries, backtracking, persistence and box), joined to the backward
/// patterns by JoinTrajectories; returns the joined patterns (to add to the backward ones).
LabelledPatterns ExploreBidirectional(const AutolandConfig& config, const dynamics::AutolandTask& task,
                                      const std::shared_ptr<const Dynamics>& forward,
                                      const Box& box, const LabelledPatterns& backward,
                                      nlohmann::json* info);

/// Fits a value function to all patterns (autoland's stage 3), filling its info.
using ValueFit = std::function<RbfNetwork(const LabelledPatterns&, nlohmann::json*)>;

/// exploration=combined, after the backward patterns were fitted: config.combined_rounds rounds
/// of config.combined_episodes epsilon-greedy episodes (the greedy planning with `forward`, P+)
/// flown on `plant` (P+ itself, or the simulator: combined_plant) from fresh training starts
/// (all of them, or the least dense under the round's value function: combined_starts); the
/// episodes' states (config.combined_label; with combined_fill, only where the round's value
/// function is thin) are added to *patterns and *value_function is
/// refitted with `fit` after every round that added any. Returns the rounds' statistics.
nlohmann::json CombineExploration(const AutolandConfig& config, const dynamics::AutolandTask& task,
                                  const std::shared_ptr<const Dynamics>& forward,
                                  const Dynamics& plant,
                                  const ValueFit& fit, LabelledPatterns* patterns,
                                  std::shared_ptr<RbfNetwork>* value_function,
                                  nlohmann::json* fit_info);

/// A model run backwards in time: Step is the wrapped model's StepBack (NaN where it has none)
/// and StepBack its Step, so BackwardExploration's search (retries, backtracking, persistence)
/// explores forwards from start states with it.
class TimeReversed final : public Dynamics {
 public:
  /// @throws std::invalid_argument on a null model.
  explicit TimeReversed(std::shared_ptr<const Dynamics> model);
  std::unique_ptr<Dynamics> Clone() const override;

 private:
  void DoStep(CRef state, CRef action, Eigen::VectorXd* next_state) const override;
  bool DoCanStepBack() const override { return true; }
  StepBackResult DoStepBack(CRef next_state, CRef action, Eigen::VectorXd* state) const override;
  std::shared_ptr<const Dynamics> model_;
};

/// Joins forward trajectories to labelled patterns (eq. 2: "states from which the value is
/// already known"). `forward` holds trajectories (patterns' `trajectory` and `steps` = steps
/// from the trajectory's start, as BackwardExploration writes them for a TimeReversed model).
/// A forward state within `radius` (max-norm, each dimension in units of `scale`'s width) of a
/// labelled state with k steps to the target is k steps from it too; every earlier state s of
/// the trajectory gets V = gamma^(min over such joins at t >= s of t - s + k). Unjoined states
/// are dropped. @throws std::invalid_argument on a bad radius, gamma or sizes.
LabelledPatterns JoinTrajectories(const LabelledPatterns& forward, const LabelledPatterns& labelled,
                                  const Box& scale, double radius, double gamma,
                                  int trajectory_offset);

/// A controller that, with probability epsilon per step, takes a uniform random action instead
/// of the wrapped controller's (exploration noise for combined exploration).
class EpsilonController final : public dynamics::AircraftController {
 public:
  /// @throws std::invalid_argument on a null controller or epsilon outside [0, 1].
  EpsilonController(std::unique_ptr<dynamics::AircraftController> inner, double epsilon);
  std::string name() const override { return "epsilon-" + inner_->name(); }
  void Reset() override { inner_->Reset(); }
  std::unique_ptr<dynamics::AircraftController> Clone() const override;

 private:
  void DoAct(CRef state, std::mt19937_64* rng, Eigen::VectorXd* action) override;
  std::unique_ptr<dynamics::AircraftController> inner_;
  double epsilon_;
};

}  // namespace vfa::experiments
