#pragma once

// V1(d, alpha) of paper eq. 9-10: the value function for ONE perceived obstacle, learned as an RBF
// network from single-obstacle exploration episodes with a static obstacle (docs/pathplan.md).

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "vfa/dynamics/room.h"
#include "vfa/rbf_fitter.h"
#include "vfa/rbf_network.h"

namespace vfa::experiments::pathplan {

/// How the patterns <zeta, V(zeta)> of eq. 2 are made from single-obstacle exploration.
/// An episode: the robot alone with one static obstacle at a random perceived <d, alpha>; the
/// exploration policy turns uniformly in [-max_turn, max_turn] each cycle. Target (V = +1): the
/// obstacle is no longer perceived without a collision ("passed"). A collision never reaches the
/// target (V = 0), nor does an episode still running after `horizon` cycles.
struct V1DataOptions {
  /// "best-of" (default): each start state gets max over `rollouts` exploration rollouts of
  /// gamma^k (k = cycles to the target; 0 if none reached it): an estimate of the value under
  /// the best explored continuation, eq. 2 with the best known successor.
  /// "mean-of": each start state gets the mean over `rollouts` exploration rollouts of gamma^k
  /// (0 for a rollout that did not reach the target): a Monte Carlo estimate of the value of the
  /// exploration policy, more pessimistic than best-of.
  /// "trajectory": every perceived state of every rollout gets gamma^(cycles left to the target)
  /// of its own rollout (0 after a collision): the value of the exploration policy itself.
  /// "greedy": best-of, then `iterations` rounds of fitted value iteration (TrainV1): the start
  /// states are relabelled with rollouts of the greedy one-obstacle policy under the current V1
  /// (argmax over `greedy_candidates` turns of V1 at the successor), and V1 is refitted.
  std::string labels = "best-of";
  int start_states = 3000;   ///< Episodes' start states <d, alpha> (uniform over the perceived set).
  int rollouts = 4;          ///< Exploration rollouts per start state (4 vs 16: docs/pathplan.md).
  int horizon = 20;          ///< Cycles before a rollout counts as not reaching the target.
  double gamma = 0.9;        ///< Discount of eq. 2 (the paper's example value).
  double min_start_gap = -0.0;  ///< Start gaps are uniform in [min_start_gap, view_range] [m].
  /// Also add every pattern mirrored (alpha -> -alpha): the problem is symmetric, so this halves
  /// the sampling noise at no exploration cost.
  bool mirror = true;
  /// Collision patterns: the swept gap of the colliding cycle (< 0) with label 0, so V1 learns
  /// that negative gaps are worthless (the planner sees such gaps for colliding candidates).
  bool collision_patterns = true;
  /// Target patterns: the state where a rollout reached the target (the obstacle just out of
  /// perception) with label 1, so V1 is defined (and high) outside the perceived region too,
  /// e.g. behind the robot beyond near_range.
  bool target_patterns = true;
  /// The failure of eq. 2's episodes: a cycle whose swept gap to the obstacle falls below this
  /// [m] ends the episode like a collision (V = 0). 0 (default): a collision. > 0: near misses
  /// fail too, so V1 keeps the robot away from obstacles (docs/pathplan.md).
  double clearance = 0.0;
  std::uint64_t seed = 1001;  ///< Training seed, distinct from the evaluation seeds (docs).
  // Greedy relabelling (labels = greedy). Each start state gets `rollouts` greedy rollouts: the
  // first pure greedy, the others epsilon-greedy (a uniform random turn with probability
  // greedy_epsilon), so that the best of them can improve on the greedy policy.
  int iterations = 2;            ///< Relabel-and-refit rounds after the first fit.
  double greedy_epsilon = 0.1;   ///< Probability of a random turn in rollouts 2..rollouts.
  int greedy_candidates = 40;    ///< Turns compared per greedy decision (the paper's 40).
  /// true: a start state keeps its best label so far (each label is gamma^k of a trajectory that
  /// was actually flown in a deterministic world, so a lower bound of the optimal value, and the
  /// max of lower bounds is one); false: each round replaces the labels by the greedy rollouts'
  /// (the value of the current greedy policy, plain fitted value iteration).
  bool keep_best = true;
  /// Also add every perceived state of every greedy rollout that reached the target as a
  /// pattern (gamma^(cycles left)): more patterns along good trajectories, slower fits.
  bool greedy_trajectory_patterns = false;
  // Room patterns (v1_room_labels.h): > 0 adds, in every round of `iterations`, per-obstacle
  // patterns from this many episodes of the planner (depth room_depth, epsilon-greedy) under the
  // current V1 in the static paper's room, so V1 learns what an obstacle at <d, alpha> is worth
  // among the others. 0 (default): single-obstacle patterns only.
  int room_episodes = 0;
  int room_depth = 1;            ///< Planner lookahead in those episodes (1: the paper's rule).
  int room_patterns = 15000;     ///< At most this many room patterns per round (before mirroring).
  bool IsValid(std::string* error) const;
};

/// The patterns: points 2 x p (<d [m], alpha [rad]>), labels p.
struct V1Data {
  Eigen::MatrixXd points;
  Eigen::VectorXd labels;
  int rollouts = 0;
  int rollouts_reaching_target = 0;
  // The start states (best-of and greedy labels), for relabelling: start_points 2 x s, the
  // column of each start state's pattern and of its mirror (-1: none), and the fewest cycles to
  // the target found so far (-1: none).
  Eigen::MatrixXd start_points;
  std::vector<int> start_columns;
  std::vector<int> mirror_columns;
  std::vector<int> best_steps;
  /// Patterns that no relabelling touches (collision and target patterns, best-of start
  /// states): TrainV1 appends greedy trajectory patterns after them.
  Eigen::Index fixed_patterns = 0;
};

/// Single-obstacle exploration (static obstacle, the room's own step, collision and perception).
/// @throws std::invalid_argument on invalid options.
V1Data MakeV1Data(const dynamics::Room::Options& room, const V1DataOptions& options);

/// The RBF fit of V1.
struct V1FitOptions {
  int neurons = 80;             ///< Neurons placed on patterns (evenly spaced).
  double sigma = 0.08;          ///< Their initial width (feature space, [0, 1]^2).
  std::string trainer = "irprop+";  ///< solvers::MakeTrainer name.
  int epochs = 300;             ///< Trainer iterations per round.
  int rounds = 3;               ///< RbfFitter rounds (structure adaptation between them).
  int max_neurons = 200;        ///< Cap for insertion.
  /// Refits after a greedy relabelling (TrainV1): "warm" (default) continues training the
  /// current network (the labels change little between rounds), "fresh" places new neurons.
  std::string refit = "warm";
  int refit_epochs = 300;       ///< Trainer iterations per round of a refit.
  int refit_rounds = 2;         ///< RbfFitter rounds of a refit.
  bool IsValid(std::string* error) const;
};

struct V1Model {
  RbfNetwork network{2};
  RbfFitter::Summary fit;
  double label_mean = 0.0;
};

/// The input box of V1 (its feature scaling): d in [-1, view_range + 0.5] m, alpha in [-pi, pi].
Box V1InputBox(const dynamics::Room::Options& room);

/// Fits V1 to the data. @throws std::invalid_argument on invalid options or empty data.
V1Model FitV1(const dynamics::Room::Options& room, const V1Data& data, const V1FitOptions& options);

/// One greedy relabelling round (labels = greedy).
struct V1RelabelRound {
  int improved = 0;          ///< Start states whose label rose.
  int room_patterns = 0;     ///< Room patterns added (before mirroring).
  double room_success = -1;  ///< Share of the room episodes that reached the goal (-1: none).
  int reached = 0;           ///< Start states where some greedy rollout reached the target.
  double label_mean = 0.0;   ///< Mean label of the start states after the round.
  Eigen::Index patterns = 0; ///< Patterns fitted after the round.
  double rmse = -1.0;        ///< Training RMSE of the refit.
  int neurons = 0;
  double seconds = 0.0;
};

/// Relabels the start states of `data` (from MakeV1Data with labels best-of or greedy) with
/// rollouts of the greedy policy under `v1` (round `round` draws its own generator from the
/// seed). @throws std::invalid_argument on invalid options or data without start states.
V1RelabelRound RelabelV1Greedy(const dynamics::Room::Options& room, const V1DataOptions& options,
                               const RbfNetwork& v1, int round, V1Data* data);

/// The whole training: MakeV1Data, FitV1 and, for labels = greedy or room_episodes > 0,
/// `iterations` rounds of RelabelV1Greedy (labels = greedy) and AddV1RoomPatterns
/// (room_episodes > 0), each followed by a refit (fit_options.refit). @param[out] data (may be null)
/// gets the final patterns, @param[out] rounds (may be null) one record per round.
V1Model TrainV1(const dynamics::Room::Options& room, const V1DataOptions& data_options,
                const V1FitOptions& fit_options, V1Data* data,
                std::vector<V1RelabelRound>* rounds);

/// V1 as the planner uses it: the network symmetrised in alpha, (V(d, a) + V(d, -a)) / 2 (the
/// problem is mirror-symmetric, the fit is not exactly), clamped to [0, 1] (the value range of
/// eq. 2), alpha wrapped into (-pi, pi].
double EvaluateV1(const RbfNetwork& v1, double distance, double angle);
/// The same without wrapping alpha (which must lie in [-pi, pi]; the network is not periodic,
/// so -pi and +pi differ): for tabulating V1 on a grid that includes both ends.
double EvaluateV1Unwrapped(const RbfNetwork& v1, double distance, double angle);

}  // namespace vfa::experiments::pathplan
