#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "vfa/dynamics.h"
#include "vfa/random.h"
#include "vfa/types.h"
#include "vfa/uniform_grid.h"

namespace vfa {

/// What the task says about one transition (state, action) -> next_state.
struct QLearningFeedback {
  double reward = 0.0;    ///< r_{t+1} of eq. 13.
  bool terminal = false;  ///< The episode ends here: the update's target is r alone (no bootstrap).
  bool success = false;   ///< Counted in Summary::successes (e.g. a landing); implies nothing else.
};

/// The task Q-learning learns: a struct of two std::functions rather than an abstract class,
/// because a task is two small closures over the caller's own objects (for the aircraft, a start
/// sampler and AutolandTask::Classify turned into a reward) with no state of its own, as in
/// forward_exploration.h's StartSampler / EpisodeDone; a subclass per task would only wrap them.
struct QLearningTask {
  /// Draws an episode's start state (size state_size). Called once per episode with the
  /// learner's generator.
  std::function<Eigen::VectorXd(Rng* rng)> sample_start;
  /// Reward and ending of the `steps`-th transition of the episode (1-based). `next_state` is
  /// finite (failed steps never reach it, see Options::failed_step_reward).
  std::function<QLearningFeedback(CRef state, CRef action, CRef next_state, int steps)> feedback;
};

/// Tabular Q-learning (Watkins and Dayan 1992; the paper's related work, section 5, eq. 13):
///   Q(z_t, a_t) <- Q(z_t, a_t) + alpha (r_{t+1} + gamma max_a' Q(z_{t+1}, a') - Q(z_t, a_t))
/// over the cells of a UniformGrid (the state z stands for its cell) and a fixed, finite set of
/// candidate actions (the columns of `actions`, e.g. the grid-N candidate set of the greedy RBF
/// policy). Experience comes from forward episodes on a `vfa::Dynamics` (the true model): each
/// episode starts at task.sample_start, acts epsilon-greedily on Q and ends at a terminal
/// feedback, a failed step, or after max_steps (a cut, not an ending: the last update still
/// bootstraps, since the state itself is not terminal). The paper's point against it is the
/// number of cells in five dimensions; docs/q_learning.md measures that on the aircraft.
///
/// Memory: the table is actions x cells doubles plus a 32-bit visit count per entry (12 bytes per
/// entry); the constructor refuses tables of more than Options::max_table_entries entries.
/// Deterministic: one generator, Rng(seed), drives starts, exploration and tie-breaks, and Learn
/// runs on the calling thread. The const methods (policy lookup) are thread-safe.
class TabularQLearning {
 public:
  enum class LearningRateSchedule {
    kConstant,       ///< alpha = learning_rate.
    kInverseVisits,  ///< alpha = learning_rate / n^learning_rate_power, n = visits of (cell, a).
  };
  enum class ExplorationSchedule {
    /// epsilon falls linearly from epsilon_start at episode 0 to epsilon_end at episode
    /// epsilon_decay_fraction * episodes, then stays there.
    kLinear,
    /// epsilon = end + (start - end) * 0.01^(e / (epsilon_decay_fraction * episodes)): 1% of the
    /// gap is left at the same episode where the linear schedule arrives.
    kExponential,
  };

  struct Options {
    int episodes = 1000;       ///< Learning episodes.
    int max_steps = 1000;      ///< Steps after which an episode is cut (not terminal).
    double gamma = 0.99;       ///< Discount of eq. 13, in [0, 1].
    LearningRateSchedule learning_rate_schedule = LearningRateSchedule::kConstant;
    /// alpha of eq. 13 (kConstant) or its scale (kInverseVisits); in (0, 1].
    double learning_rate = 0.1;
    /// Exponent of the visit count (kInverseVisits); in (0.5, 1] satisfies the Robbins-Monro
    /// conditions of Watkins and Dayan's convergence proof, 1 is the sample average.
    double learning_rate_power = 1.0;
    double epsilon_start = 1.0;  ///< Probability of a uniform random action, first episode.
    double epsilon_end = 0.05;   ///< ... at the end of the decay.
    ExplorationSchedule epsilon_schedule = ExplorationSchedule::kLinear;
    double epsilon_decay_fraction = 0.8;  ///< Of `episodes`, in (0, 1].
    /// Q of every (cell, action) before learning. 0 is neutral for rewards in [0, 1]; a value at
    /// or above the largest possible return (1 for a single terminal reward of 1) is optimistic:
    /// untried actions look best, so the greedy choice itself explores.
    double initial_value = 0.0;
    /// Reward of a step that fails (Dynamics::TryStep not ok); the episode ends there (terminal).
    double failed_step_reward = 0.0;
    /// Refuse tables with more entries (cells x actions) than this: 2^25 entries are 400 MB.
    std::int64_t max_table_entries = std::int64_t{1} << 25;
    std::uint64_t seed = 1;    ///< Seeds the one generator (starts, exploration, tie-breaks).

    /// False, with the reason in *error (if non-null), for values outside the ranges above.
    bool IsValid(std::string* error) const;
  };

  /// One learning episode.
  struct EpisodeRecord {
    int steps = 0;
    double total_reward = 0.0;  ///< Undiscounted sum of rewards.
    bool success = false;       ///< Some transition's feedback had success set.
  };

  struct Summary {
    int episodes = 0;
    std::int64_t steps = 0;         ///< Transitions (= updates of eq. 13).
    int successes = 0;              ///< Episodes with a successful transition.
    int first_success_episode = -1; ///< Index of the first such episode (-1: none).
    int terminal_episodes = 0;      ///< Ended by a terminal feedback.
    int cut_episodes = 0;           ///< Cut after max_steps.
    int failed_steps = 0;           ///< Episodes ended by a failed step.
    /// Non-terminal steps whose successor lies in the same cell: the aliasing of a coarse grid
    /// (the update bootstraps from the entry's own cell).
    std::int64_t same_cell_steps = 0;
    std::int64_t cells = 0;         ///< Cells of the grid.
    std::int64_t visited_cells = 0; ///< Cells with at least one update (cumulative over Learn calls).
    std::int64_t visited_pairs = 0; ///< (cell, action) entries with at least one update.
    double final_epsilon = -1.0;    ///< Exploration probability of the last episode.
    double seconds = -1.0;          ///< Wall time of Learn.
    std::vector<EpisodeRecord> records;  ///< One per episode, in order.
    std::string message = "Learn() was not called.";

    std::string BriefReport() const;
  };

  /// `actions`: action_size x k, one candidate per column (k >= 1).
  /// @throws std::invalid_argument (naming TabularQLearning()) on invalid options, an empty or
  /// non-finite action set, or a table above options.max_table_entries.
  TabularQLearning(UniformGrid grid, Eigen::MatrixXd actions, Options options);

  /// Runs options().episodes episodes on `dynamics`, updating the table (which keeps what earlier
  /// calls learned; the generator continues too, while the epsilon schedule starts again). @throws std::invalid_argument if the task
  /// has an empty function, the dynamics' state size differs from the grid's dimension or the
  /// action size from the action set's, an action lies outside dynamics.action_bounds(), or a
  /// start state has the wrong size or is not finite.
  Summary Learn(const Dynamics& dynamics, const QLearningTask& task);

  /// argmax_a Q(cell(state), a), the first action on ties (so unvisited cells give action 0).
  /// @throws std::invalid_argument as UniformGrid::CellIndex.
  int GreedyActionIndex(CRef state) const;
  /// The column of actions() that GreedyActionIndex picks.
  Eigen::VectorXd GreedyAction(CRef state) const;
  /// max_a Q(cell(state), a).
  double StateValue(CRef state) const;
  /// True if the state's cell was updated at least once.
  bool IsVisited(CRef state) const;

  const UniformGrid& grid() const { return grid_; }
  const Eigen::MatrixXd& actions() const { return actions_; }
  int num_actions() const { return static_cast<int>(actions_.cols()); }
  const Options& options() const { return options_; }
  /// Q, num_actions x num_cells: column c holds Q(c, .).
  const Eigen::MatrixXd& table() const { return q_; }
  /// Updates of entry (cell, action). @throws std::invalid_argument if out of range.
  std::uint32_t visits(std::int64_t cell, int action) const;

 private:
  int ExploringAction(std::int64_t cell, double epsilon);
  double Epsilon(int episode) const;

  UniformGrid grid_;
  Eigen::MatrixXd actions_;
  Options options_;
  Eigen::MatrixXd q_;
  std::vector<std::uint32_t> visits_;  // Column-major like q_.
  std::vector<char> cell_visited_;
  Rng rng_;
};

/// "constant", "inverse-visits"; "linear", "exponential".
const char* ToString(TabularQLearning::LearningRateSchedule schedule);
const char* ToString(TabularQLearning::ExplorationSchedule schedule);
/// Parse ToString's names. @throws std::invalid_argument otherwise, listing the valid names.
TabularQLearning::LearningRateSchedule LearningRateScheduleFromString(const std::string& name);
TabularQLearning::ExplorationSchedule ExplorationScheduleFromString(const std::string& name);

}  // namespace vfa
