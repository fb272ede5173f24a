#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include <Eigen/Core>

#include "vfa/dynamics.h"
#include "vfa/random.h"
#include "vfa/types.h"

namespace vfa {

/// Value patterns <z, V(z)> from backward exploration (paper section 2, eq. 1-2), one per column.
struct LabelledPatterns {
  Eigen::MatrixXd states;     ///< state_size x n.
  Eigen::VectorXd values;     ///< V = gamma^k.
  Eigen::VectorXi steps;      ///< k: steps from the state to the target along its trajectory.
  Eigen::VectorXi trajectory; ///< Index of the backward trajectory the pattern came from.
  int size() const { return static_cast<int>(values.size()); }
  /// n patterns of state_size, contents unset (Eigen's resize), to be filled column by column.
  void Resize(int state_size, int n) {
    states.resize(state_size, n);
    values.resize(n);
    steps.resize(n);
    trajectory.resize(n);
  }
};

/// Backward exploration with an inverse projection P- (Dynamics::StepBack): each trajectory
/// starts at a target state z_0 (V = 1) and walks back z_{k+1} = P-(z_k, a_k) with exploration
/// actions a_k; every kept state z_k is labelled V = gamma^k (eq. 2 along the trajectory: the
/// successor of z_k is z_{k-1}, whose value is gamma^(k-1)). A trajectory ends when P- finds no
/// admissible predecessor (none, outside `state_box` or failing `accept`; after `retries`
/// redrawn actions and any backtracking), or after max_steps. The patterns are the final path.
/// Where the paper is silent (all options, docs/autoland.md):
/// - action policy: `kRandom` (uniform in the action bounds every step) or `kPersistent` (keep the
///   previous action with probability `persistence`, else draw a new uniform one; the paper's
///   "sequences" of explorations need runs of the same action to travel far);
/// - failed steps: with `retries`, a new uniform action is tried instead of ending at once;
/// - dead ends: with `backtrack_steps`, the trajectory backs up and explores anew;
/// - bias: optionally, some steps pick the predecessor closest to a region (`bias_region`);
/// - restarts: optionally from labelled states of earlier trajectories (eq. 2's known values);
/// - which trajectories are kept: all, or (with `reach_region`) only those that enter it; with
///   `stop_at_reach_region` a kept trajectory ends once it is inside it;
/// - eq. 2's "states from which the value is already known" is not matched across
///   trajectories (continuous states never repeat exactly); the value fit averages neighbours.
/// Deterministic given the options; trajectory t draws from Rng(seed_seq{seed, t}) (with restarts
/// it also depends on the earlier trajectories).
class BackwardExploration {
 public:
  /// kRandom: a new uniform action every step. kPersistent: keep the previous action with
  /// probability `persistence`, else draw a new uniform one. kOrnsteinUhlenbeck: temporally
  /// correlated noise around the centre c of the bounds, a <- clamp(a + ou_theta (c - a) +
  /// ou_sigma h N(0, 1)) per dimension with h the bound's half-width (DDPG's exploration noise),
  /// so actions drift slowly and rarely sit at the bounds for long.
  enum class ActionPolicy { kRandom, kPersistent, kOrnsteinUhlenbeck };
  /// What the bias and the restarts measure the distance to: the whole bias_region (a state
  /// anywhere inside it is at distance 0), or a point drawn uniformly in it for each trajectory,
  /// so the trajectories spread over the region instead of entering it where it is nearest, or
  /// (kSparsestCell) the point, of aim_candidates drawn uniformly in it, whose cell of a grid
  /// over the region (aim_bins per dimension) holds the fewest patterns so far, so the
  /// trajectories head for the region's least covered parts (a count-based novelty bonus).
  enum class BiasAim { kRegion, kSampledPoint, kSparsestCell };

  struct Options {
    int num_trajectories = 200;  ///< Restarts: trajectories started from target states.
    int max_steps = 300;         ///< K: the longest trajectory (steps back from the target).
    /// Discount of eq. 2. The paper's example 0.9 gives 0.9^300 = 2e-14 after a 300-step landing,
    /// so the value would carry no information at the start; 0.985^300 = 0.011.
    double gamma = 0.985;
    ActionPolicy action_policy = ActionPolicy::kPersistent;
    double persistence = 0.9;    ///< kPersistent: probability of keeping the previous action.
    double ou_theta = 0.15;      ///< kOrnsteinUhlenbeck: mean reversion per step, in [0, 1].
    double ou_sigma = 0.2;       ///< kOrnsteinUhlenbeck: noise per step in half-widths, >= 0.
    /// If non-empty (action dim x m, inside the model's bounds), every action, retry and bias
    /// candidate is drawn uniformly from these columns instead of the bounds, e.g. the greedy
    /// policy's candidate grid, so that a trajectory's steps are steps the greedy policy can
    /// take. Not with kOrnsteinUhlenbeck.
    Eigen::MatrixXd action_set;
    /// Predecessors must lie in this box (empty box = no limit).
    Box state_box;
    /// If non-empty, a trajectory is kept only if one of its states lies in it.
    Box reach_region;
    bool stop_at_reach_region = false;  ///< End a trajectory once it is inside reach_region.
    /// When the predecessor does not exist or is inadmissible (box, filter), try up to this many
    /// new uniform actions before ending the trajectory (rejection sampling of actions; 0 = end
    /// at the first failure). Without it random backward actions end most aircraft trajectories
    /// within a few steps of touchdown (docs/autoland.md).
    int retries = 0;
    /// When even the retries fail, drop the last `backtrack_steps` states of the trajectory and
    /// continue from there with a new action (a randomised depth-first search), at most
    /// `max_backtracks` times per trajectory; 0 = no backtracking. Needed where the dead end is
    /// caused by an earlier step (for the aircraft, a predecessor's height depends only on the
    /// current vertical speed, so no action can repair a climb that started one step earlier).
    int backtrack_steps = 0;
    int max_backtracks = 100;
    /// Biased exploration (off by default): with probability bias_probability a step tries
    /// bias_candidates uniform actions and takes the admissible predecessor closest to
    /// bias_region (distance per dimension in units of the region's width), e.g. the start
    /// region of a task, so trajectories head there instead of wandering.
    Box bias_region;
    double bias_probability = 0.0;
    int bias_candidates = 10;
    /// Biased steps compare candidates by the distance to bias_region of the state reached by
    /// holding the candidate action for this many further steps back (a short rollout, stopped
    /// early at an inadmissible state; 0 = the predecessor itself). Lets the bias see effects that
    /// take several steps (a vertical speed changes the height only a step later).
    int bias_horizon = 0;
    /// kRegion (default), kSampledPoint or kSparsestCell (distances per dimension in units of
    /// the region's width, to trajectory t's point, drawn from its own random stream; for
    /// kSparsestCell the cell counts also depend on the earlier trajectories). Without a
    /// bias_region there is nothing to aim at and the option has no effect. @throws (Run) if
    /// kSparsestCell's grid has more than 2^20 cells.
    BiasAim bias_aim = BiasAim::kRegion;
    /// With kSampledPoint or kSparsestCell, the share of trajectories that aim at a point; the
    /// others aim at the region as a whole (kRegion), so a dense tube and spread coverage mix.
    double aim_share = 1.0;
    int aim_candidates = 16;  ///< kSparsestCell: points compared per trajectory, >= 1.
    int aim_bins = 3;         ///< kSparsestCell: grid cells per dimension of bias_region, >= 1.
    /// Restarts from labelled states (eq. 2: "or to states from which the value is already
    /// known"; off by default): with this probability a trajectory starts from a state z of an
    /// earlier kept trajectory, labelled gamma^k, instead of a target, and continues with
    /// gamma^(k+1), ... The state is the closest to bias_region among restart_tournament random
    /// earlier states (any of them without a bias region). Grows a population of trajectories
    /// towards the region (as in Go-Explore) where a one-step bias cannot, because an action
    /// changes the predecessor's position only through later steps.
    double restart_probability = 0.0;
    int restart_tournament = 8;
    /// Islands of restarts: trajectory t restarts only from states of earlier trajectories of its
    /// own island, t % restart_islands, so the islands grow independent populations. With one
    /// island (the default) the states nearest bias_region are soon those of a few early
    /// trajectories, whose descendants then make up most of the coverage there (a founder
    /// effect; Summary::bias_region_top_root_share measures it).
    int restart_islands = 1;
    int record_every = 1;        ///< Keep every k-th state of a trajectory as a pattern (k = 0 kept).
    /// A stochastic inverse (empty or all zero = off, the default): every predecessor P-
    /// returns, in trajectory steps, retries, bias candidates and their rollouts alike, is moved
    /// by independent Gaussian noise with these standard deviations (one per state dimension, in
    /// the model's state units, all >= 0) before it is checked. Why: the exact inverse's
    /// trajectories form thin tubes, and a learned P-'s errors spread them (docs/autoland.md,
    /// "Noise in the backward steps"); this spreads them by a known amount, for any model.
    Eigen::VectorXd predecessor_noise;
    std::uint64_t seed = 1;

    bool IsValid(std::string* error) const;
  };

  struct Summary {
    int trajectories = 0;        ///< Started.
    int kept_trajectories = 0;
    int patterns = 0;
    int steps = 0;               ///< Accepted backward steps, all trajectories.
    int backtracks = 0;          ///< Dead ends left by backtracking.
    int restarts = 0;            ///< Trajectories started from a labelled state.
    int biased_steps = 0;        ///< Steps chosen by the bias towards bias_region.
    int retries = 0;             ///< Actions redrawn after a failed or inadmissible predecessor.
    int ended_no_predecessor = 0;
    int ended_left_box = 0;      ///< Left state_box or failed accept.
    int ended_max_steps = 0;
    int ended_in_reach_region = 0;
    int longest_kept = 0;        ///< Largest k of a kept trajectory (restarts included).
    /// Fresh trajectories (roots) that patterns inside bias_region descend from through restarts,
    /// and the share of those patterns from the largest root (0 without a bias region).
    int bias_region_roots = 0;
    double bias_region_top_root_share = 0.0;
    std::string message = "Run() was not called.";
  };

  /// Draws a target state (the trajectory's start, V = 1).
  using TargetSampler = std::function<Eigen::VectorXd(Rng* rng)>;
  /// An extra condition on predecessors (e.g. "airborne"); empty = accept all.
  using StateFilter = std::function<bool(CRef state)>;

  BackwardExploration();  ///< Default options.
  /// @throws std::invalid_argument unless options.IsValid().
  explicit BackwardExploration(Options options);
  const Options& options() const { return options_; }

  /// Runs the exploration and writes the patterns. @throws std::invalid_argument if the model
  /// cannot step back, an argument is null or empty, a box has the wrong size, or a sampled
  /// target has the wrong size or is not finite.
  Summary Run(const Dynamics& dynamics, const TargetSampler& sample_target,
              const StateFilter& accept, LabelledPatterns* patterns) const;

 private:
  Options options_;
};

const char* ToString(BackwardExploration::ActionPolicy policy);
/// "random" | "persistent" | "ou". @throws std::invalid_argument naming the accepted names otherwise.
BackwardExploration::ActionPolicy BackwardActionPolicyFromString(const std::string& name);

}  // namespace vfa
