#pragma once

// `vfa pathplan`: learn V1 from static single-obstacle exploration, plan with V = min over
// perceived obstacles of V1 (eq. 10) over 40 candidate turns, evaluate in the paper's room with
// static and dynamic obstacles next to baselines on the same seeds (docs/pathplan.md).

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "common/prefixed_archive.h"
#include "common/room_config.h"
#include "pathplan/planner_policy.h"
#include "pathplan/v1_training.h"

namespace vfa::experiments::pathplan {

struct PathplanConfig {
  std::string obstacles = "both";  ///< static | dynamic | both
  int trials = 3000;
  std::uint64_t seed = 1;          ///< Evaluation seed (tuning used other seeds: docs).
  int threads = 2;
  int traces = 3;
  std::string baselines = "exploration,straight,potential-field";
  int avoidance_candidates = 40;
  int gif_frames = 80;             ///< At most this many cycles in the animation.

  // V1 data (eq. 2) and fit.
  V1DataOptions data;
  V1FitOptions fit;
  // The planner.
  PlannerOptions planner;
  RoomConfig room;

  PathplanConfig();

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("obstacles", &obstacles, "static, dynamic or both");
    a->Visit("trials", &trials, "evaluation trials per obstacle mode");
    a->Visit("seed", &seed, "evaluation seed: trial k's room comes from (seed, k)");
    a->Visit("threads", &threads, "trials in parallel (results do not depend on it)");
    a->Visit("traces", &traces, "trials per mode whose paths are written");
    a->Visit("baselines", &baselines,
             "comma-separated room policies run on the same seeds (or 'none')");
    a->Visit("avoidance_candidates", &avoidance_candidates,
             "turns tried to call a collision unavoidable");
    a->Visit("gif_frames", &gif_frames, "cycles at most in pathplan_dynamic.gif");
    a->Visit("v1.labels", &data.labels,
             "best-of, mean-of, trajectory or greedy (best-of, then greedy relabelling): eq. 2 "
             "labels");
    a->Visit("v1.start_states", &data.start_states, "single-obstacle start states");
    a->Visit("v1.rollouts", &data.rollouts, "exploration rollouts per start state");
    a->Visit("v1.horizon", &data.horizon, "cycles before a rollout fails");
    a->Visit("v1.gamma", &data.gamma, "discount of eq. 2");
    a->Visit("v1.min_start_gap", &data.min_start_gap, "smallest start gap [m]");
    a->Visit("v1.mirror", &data.mirror, "add alpha -> -alpha mirrored patterns");
    a->Visit("v1.collision_patterns", &data.collision_patterns, "add gap < 0 patterns, label 0");
    a->Visit("v1.target_patterns", &data.target_patterns, "add target-state patterns, label 1");
    a->Visit("v1.clearance", &data.clearance,
             "a cycle passing closer than this [m] fails like a collision (0: collisions only)");
    a->Visit("v1.seed", &data.seed, "training seed (not an evaluation seed)");
    a->Visit("v1.iterations", &data.iterations, "greedy: relabel-and-refit rounds");
    a->Visit("v1.greedy_epsilon", &data.greedy_epsilon,
             "greedy: random-turn probability in rollouts after the first");
    a->Visit("v1.greedy_candidates", &data.greedy_candidates, "greedy: turns per decision");
    a->Visit("v1.keep_best", &data.keep_best,
             "greedy: a start state keeps its best label so far (else the latest round's)");
    a->Visit("v1.greedy_trajectory_patterns", &data.greedy_trajectory_patterns,
             "greedy: also fit every state of the reaching greedy rollouts");
    a->Visit("v1.neurons", &fit.neurons, "initial neurons on patterns");
    a->Visit("v1.sigma", &fit.sigma, "initial width (feature space)");
    a->Visit("v1.trainer", &fit.trainer, "MakeTrainer name (irprop+, ceres-lm, ...)");
    a->Visit("v1.epochs", &fit.epochs, "trainer iterations per round");
    a->Visit("v1.rounds", &fit.rounds, "structure adaptation rounds");
    a->Visit("v1.max_neurons", &fit.max_neurons, "neuron cap for insertion");
    a->Visit("v1.room_episodes", &data.room_episodes,
             "per round, planner episodes in the static room whose per-obstacle patterns V1 also "
             "fits (0: none)");
    a->Visit("v1.room_depth", &data.room_depth, "room patterns: planner depth in those episodes");
    a->Visit("v1.room_patterns", &data.room_patterns, "room patterns: at most this many per round");
    a->Visit("v1.refit", &fit.refit, "greedy: refit warm (from the current V1) or fresh");
    a->Visit("v1.refit_epochs", &fit.refit_epochs, "greedy: trainer iterations per refit round");
    a->Visit("v1.refit_rounds", &fit.refit_rounds, "greedy: structure adaptation rounds per refit");
    a->Visit("planner.candidates", &planner.candidates, "candidate turns per decision (paper 40)");
    a->Visit("planner.generator", &planner.generator, "grid, grid+previous or random");
    a->Visit("planner.prediction", &planner.prediction,
             "obstacle motion: static, constant-velocity or oracle");
    a->Visit("planner.unknown_velocity", &planner.unknown_velocity,
             "constant-velocity, first sight: static, towards-robot or inflate");
    a->Visit("planner.inflate_margin", &planner.inflate_margin,
             "inflate: extra radius of a first-sight obstacle [m]");
    a->Visit("planner.goal_term", &planner.goal_term, "product, additive or none");
    a->Visit("planner.goal_gamma", &planner.goal_gamma, "product: factor per metre to the goal");
    a->Visit("planner.goal_weight", &planner.goal_weight, "additive: value per metre of progress");
    a->Visit("planner.avoid_walls", &planner.avoid_walls, "successors outside the room get 0");
    a->Visit("planner.successor_perception", &planner.successor_perception,
             "only obstacles perceived from the successor enter the min");
    a->Visit("planner.depth", &planner.depth, "lookahead cycles (1: the paper's one step)");
    a->Visit("planner.lookahead_candidates", &planner.lookahead_candidates,
             "turns tried at each further lookahead cycle");
    a->Visit("planner.survival_depth", &planner.survival_depth,
             "doomed unless a collision-free continuation lasts this many further cycles (0: off)");
    a->Visit("planner.survival_budget", &planner.survival_budget,
             "survival check: nodes per check (out of budget counts as surviving)");
    a->Visit("planner.memory", &planner.memory,
             "obstacles seen in the last N cycles stay known (0: perception only)");
    a->Visit("planner.walls_as_obstacles", &planner.walls_as_obstacles,
             "wall points enter the min like obstacles");
    a->Visit("planner.v1_table", &planner.v1_table, "evaluate V1 from a bilinear table");
    a->Visit("planner.extra_prediction_cycles", &planner.extra_prediction_cycles,
             "V1 sees obstacles this many cycles further along their motion");
    SerializeNested(a, "room", &room);
  }
  bool IsValid(std::string* error) const;
};

/// Runs the experiment into out_dir; `load_dir` (may be empty) takes V1 from load_dir/v1.txt
/// instead of training. Progress on stderr, the summary on stdout.
void RunPathplan(const PathplanConfig& config, const std::string& out_dir,
                 const std::string& load_dir);

}  // namespace vfa::experiments::pathplan
