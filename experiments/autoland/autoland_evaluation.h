#pragma once

// Stage 4 and 5 of `vfa autoland`: the greedy policy of eq. 3 as an AircraftController, and
// seeded, threaded episodes on the true simulator with their statistics.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "autoland/autoland_config.h"
#include "vfa/action_maximizer.h"
#include "vfa/dynamics.h"
#include "vfa/dynamics/aircraft_controllers.h"
#include "vfa/dynamics/aircraft_dynamics.h"
#include "vfa/dynamics/autoland.h"
#include "vfa/dynamics/autoland_episodes.h"
#include "vfa/local_rbf_network.h"
#include "vfa/rbf_network.h"
#include "vfa/value_reading.h"

namespace vfa::experiments {

/// a = argmax_a V(P+(z, a)) (eq. 3) with any forward model (the learned P+ by default) and a
/// maximiser by name. If no candidate has a finite value, it keeps the previous action (the
/// bounds' midpoint at the first step) and counts the decision as failed.
class GreedyController final : public dynamics::AircraftController {
 public:
  /// @throws std::invalid_argument on null pointers, mismatched sizes or an unknown argmax name.
  /// With `local_neurons` > 0 and at least that many neurons, each decision evaluates V with
  /// LocalRbfNetwork over a box around the successors of the action bounds' corners and centre
  /// (twice their spread; successors outside it use the whole network), which gives the same
  /// values to ~1e-14 and is much faster for value functions of many narrow neurons. The local
  /// networks come from a LocalRbfIndex built once per value function and shared by clones.
  /// V is read off value_function as `reading` says (vfa::ValueReading, with D =
  /// DensityNetwork(value_function) unless it is a plain sum), as vfa::PatternValueIteration
  /// backed its values up.
  /// @throws std::invalid_argument also if the reading is invalid.
  GreedyController(std::shared_ptr<const Dynamics> projection,
                   std::shared_ptr<const RbfNetwork> value_function, std::string argmax,
                   int local_neurons = 0, ValueReading reading = SumReading());
  /// The plain sum V = value_function(z).
  static ValueReading SumReading() {
    ValueReading sum;
    sum.kind = ValueReading::Kind::kSum;
    return sum;
  }
  std::string name() const override { return "greedy"; }
  /// Decides by the one-step Bellman backup (ProjectedValue::set_terminal: reward at an ending,
  /// else gamma V) instead of V(P+(z, a)); an empty `terminal` restores eq. 3.
  /// @throws std::invalid_argument unless the reading is the sum (the others are not backed up
  /// this way) and 0 < gamma <= 1.
  void set_terminal(TerminalTest terminal, double gamma);
  /// Adds a value function: q(a) is then the maximum over all of them of V_k(P+(z, a)) (or of
  /// their backups with set_terminal), and its gradient that of the largest (draw_combine=max).
  /// @throws std::invalid_argument on a null network, a dimension that is not the state's, or a
  /// reading other than the sum (draw_combine=max is defined for the sum only).
  void AddValueFunction(std::shared_ptr<const RbfNetwork> value_function);
  int num_value_functions() const { return static_cast<int>(value_functions_.size()); }
  void Reset() override;
  std::unique_ptr<dynamics::AircraftController> Clone() const override;
  int failed_decisions() const { return failed_decisions_; }

 private:
  void DoAct(CRef state, std::mt19937_64* rng, Eigen::VectorXd* action) override;
  // An index for a value function of at least local_neurons_ neurons, else null.
  std::shared_ptr<const LocalRbfIndex> LocalIndexFor(
      const std::shared_ptr<const RbfNetwork>& value_function) const;

  std::shared_ptr<const Dynamics> projection_;  // Clone()d per controller (thread safety).
  // The constructor's first, then AddValueFunction's.
  std::vector<std::shared_ptr<const RbfNetwork>> value_functions_;
  std::shared_ptr<const RbfNetwork> density_;  // Null for the plain sum.
  // One per value function (null where it has fewer than local_neurons_ neurons), and the
  // density's; built once, shared by clones.
  std::vector<std::shared_ptr<const LocalRbfIndex>> local_indexes_;
  std::shared_ptr<const LocalRbfIndex> local_density_index_;
  ValueReading reading_;
  std::string argmax_name_;
  int local_neurons_ = 0;
  TerminalTest terminal_;
  double gamma_ = 1.0;
  std::unique_ptr<ActionMaximizer> argmax_;
  Eigen::VectorXd previous_;
  bool has_previous_ = false;
  int failed_decisions_ = 0;
};

/// What a landing is worth in a backup. Flat (every landing 1) unless `preferred` is set: a box
/// on the aircraft state inside the task's target region (d_h ignored). Then a touchdown inside
/// it is worth 1, and the reward falls linearly to `edge_reward` at the target region's edge,
/// the dimension furthest on its way to the edge deciding. Landings keep a reward > 0 (at least
/// edge_reward); the grading only says which landings the values should prefer.
struct LandingReward {
  Box preferred;             ///< Empty (dim 0): every landing is worth 1.
  double edge_reward = 1.0;  ///< The reward at the target region's edge, in [0, 1].

  /// The reward of `touchdown`, a landing inside `target`. @throws std::invalid_argument if
  /// `preferred` is set but not of the state's size.
  double operator()(CRef touchdown, const Box& target) const;
};

/// The LandingReward of keys preferred_touchdown_region and edge_landing_reward (flat if the
/// region is ""). @throws std::invalid_argument if the region is malformed or not inside the
/// training target region (training_target_region, else the task's).
LandingReward ConfiguredLandingReward(const AutolandConfig& config);

/// The task's endings for a backup: reward `landing` for a landing (table 1's target region), 0
/// for every other ending (crash, overshoot, leaving the state box); false while in flight. Used
/// by the value iteration and by the greedy policy with greedy_backup=bellman. Copies the task.
TerminalTest TaskEndings(const dynamics::AutolandTask& task, LandingReward landing = {});

/// The task's failing endings only (crash, overshoot, leaving the state box; reward 0): with
/// gamma 1 in a backup, q(a) is 0 where P+(z, a) fails and V(P+(z, a)) everywhere else,
/// landings included (greedy_backup=veto).
TerminalTest TaskFailures(const dynamics::AutolandTask& task);

/// The greedy policy of the configuration: P+ `forward` (HeldActionDynamics over it if
/// greedy_hold > 1), V `value_function`, keys argmax, local_neurons, value_average (the reading)
/// and greedy_backup (bellman: TaskEndings(task) and gamma^greedy_hold; veto:
/// TaskFailures(task)).
/// @throws std::invalid_argument if the configuration is invalid, and as GreedyController.
std::unique_ptr<GreedyController> MakeGreedy(const AutolandConfig& config,
                                             const dynamics::AutolandTask& task,
                                             std::shared_ptr<const Dynamics> forward,
                                             std::shared_ptr<const RbfNetwork> value_function);
/// The same with several value functions, q(a) the maximum over them (AddValueFunction).
/// @throws std::invalid_argument if `value_functions` is empty, and as the single-network form.
std::unique_ptr<GreedyController> MakeGreedy(
    const AutolandConfig& config, const dynamics::AutolandTask& task,
    std::shared_ptr<const Dynamics> forward,
    const std::vector<std::shared_ptr<const RbfNetwork>>& value_functions);

/// Start states of the evaluation: start k is task.SampleStart(Rng(seed_seq{seed, 0x5eed, k})),
/// so they depend on nothing but the evaluation seed.
std::vector<Eigen::VectorXd> EvaluationStarts(const dynamics::AutolandTask& task, int runs,
                                              std::uint64_t seed);
/// Start k is task.SampleStart(Rng(seed_seq{seed, seed >> 32, stream, k})): one stream of starts.
std::vector<Eigen::VectorXd> SeededStarts(const dynamics::AutolandTask& task, int runs,
                                          std::uint64_t seed, std::uint32_t stream);

/// Flies one episode per start with clones of `controller` and `truth` on `threads` threads
/// (0 = hardware concurrency); episode k's controller rng is Rng(seed_seq{seed, 0xe1, k}), so the
/// result does not depend on the thread count. The first `traces` episodes are traced.
/// `label` names the policy in the progress lines on stderr.
std::vector<dynamics::AutolandEpisode> FlyEpisodes(const Dynamics& truth,
                                                   const dynamics::AutolandTask& task,
                                                   const dynamics::AircraftController& controller,
                                                   const std::vector<Eigen::VectorXd>& starts,
                                                   std::uint64_t seed, int threads, int traces,
                                                   const std::string& label);

/// The baselines on the same starts, episode k seeded as FlyEpisodes does: `random` (uniform
/// actions), `constant` (p = 0, r = 0: the paper's "simple policy") and the hand-made
/// `reference` controller. Appends their names and episodes; returns {name: EpisodeStatistics}.
nlohmann::json FlyBaselines(const dynamics::AircraftDynamics& truth,
                            const dynamics::AutolandTask& task,
                            const std::vector<Eigen::VectorXd>& starts, std::uint64_t seed,
                            int threads, std::vector<std::string>* names,
                            std::vector<std::vector<dynamics::AutolandEpisode>>* episodes);

/// One summary line: "  NAME  s / n = rate  (95% Wilson [lo, hi])  outcomes: ..." for an
/// EpisodeStatistics block.
std::string SuccessRateLine(const std::string& name, const nlohmann::json& statistics);

/// "stage times [s]: NAME T ..." for a results.json `seconds` object, with a newline.
std::string StageTimesLine(const nlohmann::json& seconds);

/// success_rate, successes, runs, ci95_low/high, outcomes (every ending), mean_steps, steps of
/// landed episodes, and touchdown statistics (mean/min/max per state component, paper units).
nlohmann::json EpisodeStatistics(const std::vector<dynamics::AutolandEpisode>& episodes);

/// Which of the target region's limits the crashed episodes' touchdowns miss: for d_x, alpha,
/// V_x and V_h (the region ignores d_h), the keys "<name>_low" and "<name>_high" count the
/// crashes below and above that limit (a crash can miss several), with "crashed" their number
/// and "limits" the region in paper units. Why: a crash is a touchdown outside the region, and
/// which edge it misses tells a too-early or too-hard touchdown from a too-fast one.
nlohmann::json CrashLimits(const std::vector<dynamics::AutolandEpisode>& episodes,
                           const dynamics::AutolandTask& task);

/// "crashes miss the target region's limits: d_x > 3 km N ..." for a CrashLimits block with
/// at least one crash, with a newline; "" otherwise.
std::string CrashLimitsLine(const nlohmann::json& crash_limits);

}  // namespace vfa::experiments
