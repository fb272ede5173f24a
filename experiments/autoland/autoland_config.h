#pragma once

// Configuration of `vfa autoland` (docs/autoland.md): the method of the paper end to end on the
// aircraft (section 4.2). One field list; nested keys `projections.*` (the learn-projections
// config, reused as is) and `task.*` (table 1 regions, state box, step limit).

#include <cstdint>
#include <string>
#include <vector>

#include "autoland/autoland_qlearning_config.h"
#include "common/aircraft_config.h"
#include "common/prefixed_archive.h"
#include "projections/learn_projections.h"
#include "vfa/dynamics/autoland.h"
#include "vfa/value_reading.h"

namespace vfa::experiments {

struct AutolandConfig {
  /// rbf (the paper's method: stages 1-4 below) | q-learning (the discretised eq. 13 baseline
  /// of section 5, keys qlearning.*, docs/q_learning.md; evaluated by the same stage 5).
  std::string method = "rbf";
  AutolandQLearningConfig qlearning;

  // Stage 5: evaluation on the true simulator.
  int runs = 500;                 ///< Evaluation episodes.
  std::uint64_t eval_seed = 1;    ///< Seeds the evaluation starts only (never used in training).
  std::string integrator = "euler";  ///< The true simulator for evaluation.
  int threads = 0;                ///< Evaluation threads; 0 = hardware concurrency.
  bool baselines = true;          ///< Random, constant and reference policies on the same starts.
  int traces = 4;                 ///< Evaluation episodes (the first ones) traced: plots, model error.

  // Stage 1: the projections.
  std::string projection = "learned";      ///< learned | true (the true P+/P-: an ablation).
  /// box (the default since session 12): states uniform in the start and target regions' hull,
  /// uniform random actions, no policy | episodes (states along the reference controller's
  /// landings, learn-projections' data; the default before session 12). The issue allows no
  /// reference controller anywhere in the default pipeline (docs/autoland_sessions.md, "Projections
  /// without the reference controller, and where the failures start").
  std::string projection_data = "box";
  /// projection_data=box: the box the states are drawn from, lo:hi per state in paper units
  /// like the task's regions. Empty (the default): the hull of table 1's start and target
  /// regions, widened by 10% (StartTargetHull). Session 13 measured a box with steeper dives
  /// (V_h from -390 km/h): fewer landings, harder touchdowns (docs/autoland.md).
  std::string projection_box;
  /// Load p_plus.txt / p_minus.txt from here instead of training. Several directories joined
  /// by ':' load one pair each, and P+ and P- are the pairs' mean (vfa::ProjectionEnsemble).
  std::string projection_dir;
  /// Independently trained P+ / P- pairs whose mean is the method's P+ and P-
  /// (vfa::ProjectionEnsemble; session 18). Pair k is trained as with projections.seed + k, so
  /// pair 0 is the one-pair default's. 1 (the default): one pair, the pipeline of session 17.
  int projection_members = 1;
  /// Tube data (session 20; 0, the default, is off): after the pair is learned from the box
  /// data, a scouting backward exploration (the config's, seeded from projections.seed alone)
  /// shows where the backward tubes run, and this many more forward-exploration transitions
  /// from its patterns' states, uniform actions, are added to the box data; the pair is then
  /// retrained on both (docs/autoland_sessions.md, "Forward exploration along the backward tubes").
  int tube_transitions = 0;
  /// tube_transitions > 0: which networks are retrained on box + tube data: inverse (P-, the
  /// one backward exploration steps with) or both.
  std::string tube_refit = "inverse";
  LearnProjectionsConfig projections = DefaultProjections();

  // Stage 2: exploration (docs/autoland.md).
  /// backward (the paper; with value_iteration below) | forward | combined (default since
  /// session 31: backward, then greedy episodes on P+ labelled and refitted, the paper's future
  /// work, as a fill of the thin places: combined_starts, combined_fill) | bidirectional.
  std::string exploration = "combined";
  int forward_episodes = 2000;    ///< exploration=forward: random-policy episodes on P+.
  int forward_trajectories = 2000;  ///< exploration=bidirectional: forward trajectories on P+.
  double join_radius = 0.02;      ///< exploration=bidirectional: join distance (box widths).
  // The combined defaults are session 30's fill, the default since session 31
  // (docs/autoland_sessions.md, "The greedy's own landings where the patterns are thin");
  // session 7 measured 1-3 rounds of 500 episodes with epsilon 0.1 and every landed state kept.
  int combined_rounds = 1;        ///< exploration=combined: greedy-episode / refit rounds.
  int combined_episodes = 200;    ///< Greedy episodes per round (training starts).
  double combined_epsilon = 0.0;  ///< Probability of a uniform random action per step.
  /// exploration=combined: which greedy episodes become patterns. landed (the paper's future
  /// work): the landed ones, labelled gamma^(steps to touchdown). visited: every episode; the
  /// states of the failed ones start at V = 0 and value iteration backs them up (needs
  /// epochs=0 and value_iteration > 0; docs/autoland.md).
  std::string combined_label = "landed";
  /// exploration=combined: where the greedy episodes fly. learned: on the learned P+ (no more
  /// contact with the plant than forward exploration's). simulator: on the true simulator
  /// (`integrator`), from training starts: more interaction with the plant, as the paper's
  /// forward exploration has (docs/autoland.md).
  std::string combined_plant = "learned";
  /// exploration=combined: where the greedy episodes start. uniform: training starts as drawn.
  /// thin: of combined_start_pool x combined_episodes training starts per round, the
  /// combined_episodes where the round's value function has the fewest neurons (the least
  /// NeuronDensity), since the failures start where the backward patterns are thin
  /// (docs/autoland.md, "Why it fails").
  std::string combined_starts = "thin";
  int combined_start_pool = 5;    ///< combined_starts=thin: candidate starts per episode.
  /// exploration=combined: a labelled state becomes a pattern only where the round's value
  /// function has less than this NeuronDensity (about that many neurons' worth of overlap), so
  /// the greedy's own paths fill thin places and do not pile up on the dense tubes (session 7's
  /// inflation). 0: every labelled state (no filter). The density is the one before the round;
  /// states of different episodes of a round may stack in the same thin place.
  double combined_fill = 1.0;
  /// exploration=combined with combined_label=visited: a failed episode's state (V = 0) becomes
  /// a pattern only where the neurons of the round's kept landed states (placed and widened as
  /// the refit places them, UntrainedNeurons) have at least this NeuronDensity, so the zeros
  /// weigh against V where the round raised it and not on the backward patterns (session 31's
  /// visited arm mended pair 1's near, high, fast corner but spread zeros everywhere). 0: every
  /// failed state (session 7's visited).
  double combined_zeros_near_fill = 0.0;
  /// exploration=combined with training draws: kept (the default since session 35: the judge
  /// chooses among the unfilled draws and only the draws it keeps are filled, one round and refit
  /// instead of one per candidate under draw_combine=best, every draw under draw_combine=max;
  /// session 34) or each (every draw is filled, then judged; sessions 31-34). Without the fill
  /// (exploration other than combined) the two are the same.
  std::string combined_draws = "kept";
  /// Backward trajectories (restarts from target states). 8000 since session 13 (4000 since
  /// session 7, 2000 before): with the box projection data the start region's corners near and
  /// fast starts fly from are covered only by the larger populations (docs/autoland.md).
  int trajectories = 8000;
  int max_steps_back = 400;       ///< K.
  double gamma = 0.985;           ///< Discount of eq. 2 (0.985^300 = 0.011).
  std::string action_policy = "persistent";  ///< random | persistent | ou.
  /// continuous (uniform in the bounds) | grid (the greedy's grid of value_iteration_actions
  /// candidates, so backward steps are steps the greedy policy can take).
  std::string backward_actions = "continuous";
  double persistence = 0.95;      ///< Probability of keeping the previous backward action.
  double ou_theta = 0.15;         ///< action_policy=ou: mean reversion per step.
  double ou_sigma = 0.2;          ///< action_policy=ou: noise per step (half-widths of the bounds).
  /// task (the task's state box, airborne) | near (the task box up to the far d_x bound of the
  /// hull) | hull (also inside the start and target regions' bounding box widened by 10%) |
  /// domain (the task box and P-'s data box).
  std::string backward_box = "near";  ///< Session 7 (task before): half the patterns' cost.
  /// Backward predecessors must sink slower than the box's limit by this many km/h (0 = the
  /// box itself, the default before session 7; docs/autoland.md).
  double backward_vh_margin = 150.0;
  /// Backward predecessors must climb slower than the box's V_h limit by this many km/h (0 =
  /// the box itself, the default; docs/autoland_sessions.md, "Sink-rate resolution near the ground, and
  /// zooms": measured worse).
  double backward_climb_margin = 0.0;
  /// learned (P- alone, the paper) | refined (P-'s predecessor refined by Gauss-Newton until the
  /// same pair's P+ maps it back, vfa::RefinedInverse; docs/autoland_sessions.md, session 19) |
  /// simulator (the simulator's exact inverse, an ablation: P+ stays learned; session 22).
  std::string backward_inverse = "learned";
  int refine_iterations = 3;      ///< backward_inverse=refined: Gauss-Newton iterations (0 = check only).
  /// backward_inverse=refined: accepted round-trip residual per dimension, in widths of the
  /// task's state box.
  double refine_tolerance = 1e-4;
  /// Gaussian noise added to the backward predecessors of the draws draw_noise gives it to: ""
  /// (off) or five standard deviations "d_x,d_h,alpha,V_x,V_h" in paper units (km, km, deg,
  /// km/h, km/h), all >= 0 (session 23, docs/autoland_sessions.md, "Noise in the backward
  /// steps"). The default since session 35 is level A, about pair 1's held-out P- RMSE, which
  /// with draw_noise=both goes to half of the judge's candidates; "" before.
  std::string backward_noise = "0.001,0.001,0.1,1,3";
  std::string keep = "all";       ///< all | start-region (only trajectories that enter it).
  int retries = 5;                ///< New random actions tried before a trajectory ends.
  int backtrack_steps = 1;        ///< On a dead end, back up this many states and explore anew.
  int max_backtracks = 50;        ///< Per trajectory.
  double restart_probability = 0.9;  ///< Start from a labelled state (eq. 2) instead of a target.
  int restart_tournament = 32;    ///< Labelled states compared per restart.
  /// Independent restart populations (BackwardExploration::Options::restart_islands). 10 since
  /// session 10 (1 before, one population whose start-region coverage descended 75-100% from a
  /// single target state): chosen on validation seed 98 over training seeds 1-10.
  int restart_islands = 10;
  double bias_probability = 0.4;  ///< Steps that take the predecessor closest to the start region.
  int bias_candidates = 10;
  int bias_horizon = 30;          ///< Biased steps look this many held-action steps further back.
  /// What biased steps and restarts head for: `region` (table 1's start region as a whole),
  /// `point` (a point drawn uniformly in it per trajectory) or `sparse` (of aim_candidates such
  /// points, the one in the cell of an aim_bins grid over the region with the fewest patterns so
  /// far); BackwardExploration::BiasAim. With point or sparse, only a share aim_share of the
  /// trajectories aims at a point, the others at the region (docs/autoland_sessions.md, session 15).
  std::string bias_aim = "region";
  double aim_share = 1.0;
  int aim_candidates = 16;
  int aim_bins = 3;
  int record_every = 2;           ///< Keep every k-th backward state as a pattern.
  /// Above record_high_above km of d_h, keep only the states with k % record_high_every == 0
  /// (1 = as record_every): more trajectories for the same number of patterns, thinned only
  /// where the widths are widest (docs/autoland_sessions.md, session 7).
  int record_high_every = 1;
  double record_high_above = 1.0;

  /// Independent training draws (stages 2 and 3 with seeds DrawSeed(seed, k), draw 0 with
  /// `seed` itself); the draw whose greedy lands most of draw_runs training starts flown on
  /// draw_plant is kept (SelectDraw, docs/autoland.md). 2 since session 16: on validation the
  /// judge replaces the two weakest seeds' draws and keeps draw 0 elsewhere (4830 against 4668
  /// landings of 5000), and the default run takes 463 s. Three draws changed one validation
  /// seed of ten (4840 against 4830, session 17), for about 90 s more. 1 = train once and fly
  /// nothing (sessions 13-15; 3 in sessions 11-12, with 4000 trajectories).
  int draws = 2;
  int draw_runs = 200;            ///< Training starts each draw is judged on (draws > 1).
  /// Where the judging flights fly: learned (the learned P+: no more contact with the plant than
  /// forward exploration's) or simulator (the true simulator, `integrator`, from training
  /// starts: plant contact beyond the paper's, reported as such).
  std::string draw_plant = "learned";
  /// What the draws make (draws > 1): best (keep the draw whose greedy lands most judging
  /// flights, SelectDraw) or max (keep them all, V(z) = max_k V_k(z), and fly no judging
  /// flights: the greedy switches to whichever draw's value function promises most at each
  /// step; docs/autoland_sessions.md, session 16).
  std::string draw_combine = "best";
  /// How draw_combine=best scores a draw's judging flights: landings (the landings) or margin
  /// (the landings that touch down inside the target region shrunk by draw_margin of its
  /// extent on each side of d_x, alpha, V_x and V_h: a landing at the edge of the region on P+
  /// may miss it on the plant; LandingsWithMargin). Ties keep the earlier draw either way.
  /// Measured in session 17 and not adopted: it chose the worse draw wherever it overruled the
  /// landings (4734 against 4830 landings over ten validation seeds with two draws).
  std::string draw_score = "landings";
  /// same (every draw steps back with backward_inverse) | both (each draw seed is trained twice,
  /// with backward_inverse=learned and =refined, and the judge keeps one of the 2 x draws;
  /// session 19, docs/autoland.md). Needs draw_combine=best.
  std::string draw_inverse = "same";
  /// all (every draw steps back with backward_noise) | odd (draws 0, 2, ... without noise, draws
  /// 1, 3, ... with backward_noise, so the judge chooses between them; session 25,
  /// docs/autoland_sessions.md, "The next test's rule (written in session 25 ...)") | both (each
  /// draw seed once without noise and once with it, the noiseless ones first, so the judge keeps
  /// a noisy draw only if it beats every noiseless one; session 26) | doubt (as both, but the
  /// noisy half trains only if the best noiseless draw scores below extra_draws_below x
  /// draw_runs, so a run the judge trusts costs nothing more; session 27). odd, both and doubt
  /// need backward_noise, draw_combine=best and draw_inverse=same; odd needs draws >= 2, both
  /// and doubt extra_draws=0. The default since session 35 is both (with combined_draws=kept;
  /// docs/autoland_sessions.md, "Noisy candidates judged before the fill"); all before, which
  /// with backward_noise="" is the noiseless draws of sessions 16-34.
  std::string draw_noise = "both";
  double draw_margin = 0.1;  ///< draw_score=margin: the share of each extent, in [0, 0.5).
  /// More draws where the judge doubts (session 20; 0, the default, is off): if the best of the
  /// `draws` draws scores below extra_draws_below x draw_runs, draws `draws` to `draws` +
  /// extra_draws - 1 (DrawSeed) are trained and judged too, and the best of them all is kept.
  /// draw_combine=best and draw_inverse=same only.
  int extra_draws = 0;
  /// extra_draws > 0 or draw_noise=doubt: the share of draw_runs, in (0, 1].
  double extra_draws_below = 0.95;

  // Stage 3: the value function.
  int failure_patterns = 0;       ///< Touchdowns outside the target region labelled V = 0.
  /// With epochs=0 and value_average=sum: up to this many negative neurons on the touchdown
  /// patterns of the target region's far half mirrored beyond its far d_x edge (d_x' = 2 X - d_x),
  /// weighted -V / D so that V there is about 0, as a crash is worth (AddEdgeCorrection). Why: a
  /// d_x width is about 1 km, so the touchdown patterns' V = 1 reaches past the edge, and the
  /// greedy touches down there. 0 = off, the default: 1000 landed as many as without it, the far
  /// touchdowns stayed (docs/autoland_sessions.md, "Projections without the reference controller...").
  int edge_neurons = 0;
  /// The target region training aims at: backward exploration starts in it and value iteration
  /// rewards touchdowns in it; "" (default) = task.target_region. Same format as the task's
  /// regions. Evaluation always judges landings by task.target_region, so a region inside it
  /// makes the values prefer touchdowns away from its edges (docs/autoland.md).
  std::string training_target_region;
  /// A graded landing reward for value iteration (and greedy_backup=bellman): "" (default) =
  /// every landing is worth 1. Else a region inside the training target region, same format:
  /// touchdowns in it are worth 1, and the reward falls linearly to edge_landing_reward at the
  /// target region's edge (LandingReward, docs/autoland.md).
  std::string preferred_touchdown_region;
  double edge_landing_reward = 0.5;  ///< The reward at the target region's edge, in [0, 1].
  std::string fitter = "irprop+"; ///< MakeTrainer name.
  int max_patterns = 100000;      ///< Random subset of the patterns used for the fit (all by default).
  std::string shape = "isotropic";  ///< Neuron shape: isotropic (the paper) | diagonal (ellipsoid).
  bool merge = true;              ///< Structure adaptation: merge close neurons (RbfFitter).
  bool prune = true;              ///< Structure adaptation: prune ineffective neurons.
  bool insert = true;             ///< Structure adaptation: insert neurons where errors stay high.
  int neurons = 100000;           ///< Initial neurons, placed on patterns (one per pattern by default).
  double sigma = 0.03;            ///< Initial width, feature space (the pattern box scaled to [0, 1]^5).
  /// With epochs=0: neuron i's width along d_h is sigma * clamp((h_i + height_width_offset) /
  /// height_width_scale, height_width_floor, 1) for its pattern's height h_i [km], so V resolves
  /// altitude near the ground (SetHeightWidths; the network is then diagonal). 1 = off; with
  /// sink_width_floor=1 too, every width is sigma (isotropic, the paper). 0.05, 1 km and
  /// 0.05 km were chosen on the validation seed (docs/autoland_sessions.md, "Altitude resolution near
  /// the ground").
  double height_width_floor = 0.05;
  double height_width_scale = 1.0;   ///< [km]
  double height_width_offset = 0.05; ///< [km]
  /// With epochs=0: neuron i's width along d_x shrinks near the ground with the same profile,
  /// sigma * clamp((h_i + height_width_offset) / height_width_scale, distance_width_floor, 1),
  /// meant to let V tell a touchdown just inside the target region's far d_x edge from one just
  /// beyond it (the d_x width is about 1 km, a third of the region's 3 km). 1 = off, the
  /// default: 0.25 landed fewer on every training seed tried, with harder touchdowns
  /// (docs/autoland_sessions.md, "Projections without the reference controller...").
  double distance_width_floor = 1.0;
  /// With epochs=0: neuron i's width along V_h shrinks near the ground with the same profile,
  /// sigma * clamp((h_i + height_width_offset) / height_width_scale, sink_width_floor, 1),
  /// so V tells a touchdown at -20 km/h from one at -30 km/h (the V_h width is about 28 km/h,
  /// wider than the target region's 25 km/h). 0.3 (session 14; 1 = off, before) was set before
  /// it was measured, and kept on validation seed 98 (docs/autoland_sessions.md, "Sink-rate resolution
  /// near the ground, and zooms").
  double sink_width_floor = 0.3;
  /// Trainer iterations per round; 0 (default) = no training: one neuron per pattern with
  /// w = its label is V, a sum of narrow Gaussian attractors (docs/autoland.md: the fitted
  /// 300-neuron network, epochs=100 neurons=300 sigma=0.08 max_patterns=5000, lands none).
  int epochs = 0;
  /// With epochs=0, each neuron's weight: `label` (w_i = its pattern's label) or `density`
  /// (w_i = label / D_i, D_i = the sum of all unit neurons at pattern i, so V at a pattern is
  /// about its label however many patterns crowd around it; docs/autoland.md).
  std::string value_weights = "label";
  /// With epochs=0 (not applied to a trained network): Gauss-Seidel sweeps of value iteration
  /// over the patterns with P+ and the task's endings (vfa::PatternValueIteration; 0 = none,
  /// the paper's labels as they are). 12 (with value_iteration_clip=2) was chosen on the
  /// validation seed; more sweeps landed fewer there (docs/autoland.md).
  int value_iteration = 12;
  int value_iteration_actions = 40;  ///< Grid candidates of the backups (the greedy's grid-40).
  double value_iteration_cutoff = 3.0;  ///< Neighbours within this many widths enter a backup.
  /// value_average=sum or geometric: a backup is worth at most the best value within this many
  /// widths
  /// (PatternValueIteration::Options::clip_sigmas; 0 = no clip).
  double value_iteration_clip = 2.0;
  /// How V is read off the neurons (vfa::ValueReading): `sum` (V = sum_i w_i g_i, the paper's
  /// network), `normalized` (V = sum_i w_i g_i / max(value_floor, sum_i g_i), an average of
  /// the pattern values where they crowd, the plain sum where they are sparse) or `geometric`
  /// (gamma to the Gaussian-weighted mean of the steps to go, times the density relative to
  /// the patterns' to the power value_density_exponent; session 29, docs/autoland.md).
  std::string value_average = "sum";
  double value_floor = 1.0;       ///< value_average=normalized: density where averaging starts.
  /// value_average=geometric: how much of the density V keeps (1: the sum's exchange of a
  /// step against density; 0: the steps to go alone).
  double value_density_exponent = 1.0;
  double value_log_floor = 1e-6;  ///< value_average=geometric: the least value in the logarithm.
  /// The reading of value_average and its parameters.
  ValueReading value_reading() const;
  int rounds = 3;                 ///< Train / merge / prune / insert rounds.
  double insert_sigma = 0.05;
  int max_neurons = 800;

  // Stage 4: the greedy policy.
  std::string argmax = "grid-40"; ///< MakeActionMaximizer name.
  /// What a candidate action is worth: `value` (eq. 3, V(P+(z, a))), `bellman` (the value
  /// iteration's own backup: the reward if P+(z, a) is an ending of the task, else
  /// gamma V(P+(z, a))) or `veto` (0 if P+(z, a) is a failing ending, else V(P+(z, a)): eq. 3
  /// that knows the task's failures; docs/autoland.md). The last two need value_average=sum.
  std::string greedy_backup = "value";
  /// Each candidate action is projected this many steps ahead, held constant
  /// (vfa::HeldActionDynamics over P+), before V is read; 1 = eq. 3's one step. The decision is
  /// still made every step.
  int greedy_hold = 1;
  int local_neurons = 2000;       ///< Decisions use a local truncated V from this many neurons on.

  std::uint64_t seed = 1;         ///< Seeds projections, backward exploration and the fit.
  AutolandTaskConfig task;

  static LearnProjectionsConfig DefaultProjections() {
    LearnProjectionsConfig c;
    c.save_data = false;
    // 800 epochs, not learn-projections' 2000: the experiment's result is the same with either
    // (docs/autoland.md; its figures were measured at 800) and the default run stays at a few
    // minutes. learn-projections' 2000 lowers one-step errors by a quarter to a third.
    c.epochs = 800;
    return c;
  }

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("method", &method,
             "rbf (the paper's RBF value function) or q-learning (tabular eq. 13 baseline)");
    SerializeNested(a, "qlearning", &qlearning);
    a->Visit("runs", &runs, "evaluation episodes on the true simulator");
    a->Visit("eval_seed", &eval_seed, "seed of the evaluation starts (never used in training)");
    a->Visit("integrator", &integrator, "true simulator for evaluation: euler or cvode");
    a->Visit("threads", &threads, "evaluation threads (0 = all cores)");
    a->Visit("baselines", &baselines, "also fly random, constant and reference policies");
    a->Visit("traces", &traces,
             "evaluation episodes kept for the trajectory plots and results.json's "
             "model_error_along_flights");
    a->Visit("projection", &projection, "P+/P- used by the method: learned or true (ablation)");
    a->Visit("projection_data", &projection_data,
             "forward exploration for the learned projections: episodes (along reference-"
             "controller landings, learn-projections) or box (uniform states, random actions)");
    a->Visit("projection_box", &projection_box,
             "projection_data=box: the states' box, lo:hi per state in paper units (empty: the "
             "start/target hull widened by 10%)");
    a->Visit("projection_dir", &projection_dir,
             "load p_plus.txt and p_minus.txt from this directory instead of training (several "
             "joined by ':': the mean of their pairs)");
    a->Visit("projection_members", &projection_members,
             "P+ / P- pairs trained with projections.seed + k whose mean is the method's P+ and "
             "P- (1: one pair)");
    a->Visit("tube_transitions", &tube_transitions,
             "forward-exploration transitions added at the states of a scouting backward "
             "exploration, then the pair retrained (0 = off: box data only)");
    a->Visit("tube_refit", &tube_refit,
             "tube_transitions > 0: retrain inverse (P-) or both on box + tube data");
    SerializeNested(a, "projections", &projections);
    a->Visit("exploration", &exploration,
             "backward (the paper: P- from the target), forward (label landed random-policy "
             "episodes on P+), combined (backward, then label landed greedy episodes on P+ "
             "and refit: the paper's future work) or bidirectional (backward, plus forward "
             "trajectories from training starts joined to the backward patterns)");
    a->Visit("forward_episodes", &forward_episodes,
             "exploration=forward: random-policy episodes on P+ from training starts");
    a->Visit("forward_trajectories", &forward_trajectories,
             "exploration=bidirectional: forward trajectories on P+ from training starts (with "
             "the backward search's retries, backtracking, persistence and box)");
    a->Visit("join_radius", &join_radius,
             "exploration=bidirectional: a forward state this close (max-norm, in widths of the "
             "backward box) to a backward pattern joins it");
    a->Visit("combined_rounds", &combined_rounds, "exploration=combined: greedy/refit rounds");
    a->Visit("combined_episodes", &combined_episodes,
             "exploration=combined: greedy episodes per round, from training starts");
    a->Visit("combined_epsilon", &combined_epsilon,
             "exploration=combined: probability of a uniform random action per greedy step");
    a->Visit("combined_label", &combined_label,
             "exploration=combined: landed (the landed greedy episodes become patterns) or "
             "visited (every episode; value iteration backs up the failed ones' states)");
    a->Visit("combined_plant", &combined_plant,
             "exploration=combined: the greedy episodes fly on the learned P+ (learned) or on "
             "the true simulator (simulator, from training starts)");
    a->Visit("combined_starts", &combined_starts,
             "exploration=combined: uniform (training starts as drawn) or thin (the starts of "
             "least neuron density among combined_start_pool times as many)");
    a->Visit("combined_start_pool", &combined_start_pool,
             "combined_starts=thin: candidate training starts per greedy episode");
    a->Visit("combined_fill", &combined_fill,
             "exploration=combined: a labelled state becomes a pattern only where the round's "
             "value function has less neuron density than this (0 = every labelled state)");
    a->Visit("combined_zeros_near_fill", &combined_zeros_near_fill,
             "combined_label=visited: a failed episode's state becomes a pattern only where the "
             "round's landed states' neurons are at least this dense (0 = every failed state)");
    a->Visit("combined_draws", &combined_draws,
             "exploration=combined: kept (only the draws the judge keeps are filled) or each "
             "(every training draw is filled before the judge)");
    a->Visit("trajectories", &trajectories, "backward trajectories from target states");
    a->Visit("max_steps_back", &max_steps_back, "K: longest backward trajectory");
    a->Visit("gamma", &gamma, "discount of eq. 2 (V = gamma^k)");
    a->Visit("action_policy", &action_policy, "backward exploration actions: random, persistent or ou (Ornstein-Uhlenbeck)");
    a->Visit("persistence", &persistence, "probability of keeping the previous backward action");
    a->Visit("ou_theta", &ou_theta, "action_policy=ou: mean reversion towards the bounds' centre per step");
    a->Visit("backward_actions", &backward_actions,
             "backward exploration's actions: continuous (uniform) or grid (the greedy's "
             "candidates, value_iteration_actions of them)");
    a->Visit("ou_sigma", &ou_sigma, "action_policy=ou: noise per step, in half-widths of the action bounds");
    a->Visit("backward_box", &backward_box,
             "predecessors must stay in: task (state box, airborne), near (the task box up to "
             "the hull's far d_x), hull (also the start/target regions' bounding box + 10%) or "
             "domain (also P-'s data box)");
    a->Visit("backward_vh_margin", &backward_vh_margin,
             "backward predecessors sink at least this much [km/h] slower than the state box's "
             "V_h limit (0 = the box)");
    a->Visit("backward_climb_margin", &backward_climb_margin,
             "backward predecessors climb at least this much [km/h] slower than the state box's "
             "V_h limit (0 = the box)");
    a->Visit("backward_inverse", &backward_inverse,
             "backward steps: learned (P- alone), refined (P- refined until P+ maps the "
             "predecessor back onto the state, Gauss-Newton) or simulator (its exact inverse, "
             "an ablation)");
    a->Visit("refine_iterations", &refine_iterations,
             "backward_inverse=refined: Gauss-Newton iterations, 0 = only reject predecessors "
             "whose round trip misses");
    a->Visit("refine_tolerance", &refine_tolerance,
             "backward_inverse=refined: accepted round-trip residual, in widths of the task's "
             "state box per dimension");
    a->Visit("backward_noise", &backward_noise,
             "Gaussian noise on every backward predecessor: '' (off) or its standard "
             "deviations d_x,d_h,alpha,V_x,V_h in paper units (km, km, deg, km/h, km/h)");
    a->Visit("keep", &keep, "backward trajectories kept: all or start-region (those entering it)");
    a->Visit("retries", &retries,
             "new random actions tried when a predecessor is missing or inadmissible");
    a->Visit("backtrack_steps", &backtrack_steps,
             "on a dead end, back up this many states (0 = end the trajectory)");
    a->Visit("max_backtracks", &max_backtracks, "backtracks per backward trajectory");
    a->Visit("restart_probability", &restart_probability,
             "backward trajectories started from a labelled state (the closest to the start "
             "region of restart_tournament) instead of a target state");
    a->Visit("restart_tournament", &restart_tournament, "labelled states compared per restart");
    a->Visit("restart_islands", &restart_islands,
             "independent restart populations: trajectory t restarts only from trajectories of "
             "its island t % restart_islands (1 = one population)");
    a->Visit("bias_probability", &bias_probability,
             "backward steps that take the predecessor closest to the start region");
    a->Visit("bias_candidates", &bias_candidates, "actions compared by a biased step");
    a->Visit("bias_horizon", &bias_horizon,
             "biased steps compare candidates by the closest approach to the start region over "
             "this many further steps back holding the action (0 = the predecessor only)");
    a->Visit("bias_aim", &bias_aim,
             "biased steps and restarts head for the start region (region) or a point drawn in "
             "it per trajectory (point), or of aim_candidates such points the one in the least "
             "covered cell of an aim_bins grid over it (sparse)");
    a->Visit("aim_share", &aim_share,
             "with bias_aim point or sparse, the share of trajectories that aim at a point (the "
             "others aim at the region)");
    a->Visit("aim_candidates", &aim_candidates, "bias_aim=sparse: points compared per trajectory");
    a->Visit("aim_bins", &aim_bins,
             "bias_aim=sparse: cells per dimension of the grid over the start region");
    a->Visit("record_every", &record_every, "keep every k-th backward state as a pattern");
    a->Visit("record_high_every", &record_high_every,
             "above record_high_above, keep only the backward states k steps from the target "
             "with k % record_high_every == 0 (1 = all recorded ones)");
    a->Visit("record_high_above", &record_high_above,
             "height [km] above which record_high_every thins the backward patterns");
    a->Visit("draws", &draws,
             "independent training draws (backward exploration and value function, seeds "
             "derived from seed); the one whose greedy lands most training starts is kept "
             "(1 = train once)");
    a->Visit("draw_runs", &draw_runs, "draws > 1: training starts each draw is judged on");
    a->Visit("draw_plant", &draw_plant,
             "draws > 1: the judging flights fly on the learned P+ (learned) or on the true "
             "simulator (simulator: plant contact)");
    a->Visit("draw_inverse", &draw_inverse,
             "same (every draw uses backward_inverse) or both (each draw seed once with the "
             "learned and once with the refined P-, the judge keeps one)");
    a->Visit("draw_noise", &draw_noise,
             "all (every draw uses backward_noise), odd (even draws without noise, odd draws "
             "with backward_noise), both (each draw seed without and with backward_noise) or "
             "doubt (as both, the noisy half only if the best noiseless draw scores below "
             "extra_draws_below); with odd, both and doubt the judge keeps one");
    a->Visit("draw_combine", &draw_combine,
             "draws > 1: best (keep the draw that lands most judging flights) or max (keep all, "
             "V = the maximum of the draws' value functions)");
    a->Visit("draw_score", &draw_score,
             "draws > 1, draw_combine=best: score a draw by its landings (landings) or by its "
             "landings inside the target region shrunk by draw_margin (margin)");
    a->Visit("draw_margin", &draw_margin,
             "draw_score=margin: share of each target extent (d_x, alpha, V_x, V_h) kept off");
    a->Visit("extra_draws", &extra_draws,
             "draws also trained and judged when the best of the draws scores below "
             "extra_draws_below x draw_runs (0 = never)");
    a->Visit("extra_draws_below", &extra_draws_below,
             "extra_draws > 0 or draw_noise=doubt: the judging score, as a share of draw_runs, "
             "below which they train");
    a->Visit("training_target_region", &training_target_region,
             "target region of backward exploration and value iteration's reward, as "
             "task.target_region (\"\" = task.target_region; evaluation always uses the task's)");
    a->Visit("preferred_touchdown_region", &preferred_touchdown_region,
             "graded landing reward: touchdowns in this region (inside the training target "
             "region, same format) are worth 1, falling to edge_landing_reward at the target "
             "region's edge (\"\" = every landing worth 1)");
    a->Visit("edge_landing_reward", &edge_landing_reward,
             "with preferred_touchdown_region: the reward of a landing on the target region's "
             "edge, in [0, 1]");
    a->Visit("edge_neurons", &edge_neurons,
             "epochs=0, value_average=sum: negative neurons on touchdowns mirrored beyond the "
             "target region's far d_x edge, cancelling V there (0 = off)");
    a->Visit("failure_patterns", &failure_patterns,
             "touchdown states outside the target region added with V = 0 (0 = none, the paper)");
    a->Visit("fitter", &fitter, "value function trainer: rprop+, rprop-, irprop+, irprop-, "
                                "ceres-lm[:solver[:layout]], ceres-dogleg[...]");
    a->Visit("max_patterns", &max_patterns, "random subset of the patterns used for the fit");
    a->Visit("shape", &shape, "neuron shape: isotropic (the paper) or diagonal (ellipsoidal)");
    a->Visit("merge", &merge, "structure adaptation: merge neurons with close centres");
    a->Visit("prune", &prune, "structure adaptation: prune ineffective neurons");
    a->Visit("insert", &insert, "structure adaptation: insert neurons where the error stays high");
    a->Visit("neurons", &neurons, "initial RBF neurons, placed on patterns");
    a->Visit("sigma", &sigma, "initial RBF width (feature space, pattern box = [0, 1]^5)");
    a->Visit("height_width_floor", &height_width_floor,
             "epochs=0: smallest fraction of sigma for the width along d_h near the ground "
             "(1 = off; isotropic with sink_width_floor=1)");
    a->Visit("height_width_scale", &height_width_scale,
             "epochs=0: height [km] above which the d_h width is sigma");
    a->Visit("height_width_offset", &height_width_offset,
             "epochs=0: d_h width = sigma * (h + offset) / scale, clamped [km]");
    a->Visit("distance_width_floor", &distance_width_floor,
             "epochs=0: smallest fraction of sigma for the width along d_x near the ground, "
             "same height profile as d_h's (1 = off)");
    a->Visit("sink_width_floor", &sink_width_floor,
             "epochs=0: smallest fraction of sigma for the width along V_h near the ground, "
             "same height profile as d_h's (1 = off)");
    a->Visit("epochs", &epochs,
             "trainer iterations per structure-adaptation round (0 = no training: the neurons "
             "placed on the patterns are V)");
    a->Visit("value_weights", &value_weights,
             "epochs=0: neuron weights = the labels (label) or the labels divided by the local "
             "density of patterns (density)");
    a->Visit("value_iteration", &value_iteration,
             "epochs=0: sweeps of value iteration over the patterns with P+ (0 = none)");
    a->Visit("value_iteration_actions", &value_iteration_actions,
             "value_iteration: grid candidates per backup");
    a->Visit("value_iteration_clip", &value_iteration_clip,
             "value_iteration with value_average=sum or geometric: backups clipped to the best "
             "value within this many widths (0 = no clip)");
    a->Visit("value_iteration_cutoff", &value_iteration_cutoff,
             "value_iteration: neurons within this many widths of the successors enter a backup");
    a->Visit("value_average", &value_average,
             "V from the neurons: sum (the paper), normalized (sum_i w_i g_i / "
             "max(value_floor, sum_i g_i)) or geometric (gamma^(mean steps to go) times the "
             "relative density^value_density_exponent)");
    a->Visit("value_floor", &value_floor,
             "value_average=normalized: the neuron density from which V is an average");
    a->Visit("value_density_exponent", &value_density_exponent,
             "value_average=geometric: the power of the relative density in V (1 = the sum's "
             "exchange of a step against density, 0 = none)");
    a->Visit("value_log_floor", &value_log_floor,
             "value_average=geometric: values below this count as it in the logarithm");
    a->Visit("rounds", &rounds, "train/merge/prune/insert rounds");
    a->Visit("insert_sigma", &insert_sigma, "width of inserted neurons");
    a->Visit("max_neurons", &max_neurons, "never insert beyond this many neurons");
    a->Visit("argmax", &argmax, "action maximiser: grid-N, grid+previous-N, random-N, nlopt:ALG");
    a->Visit("greedy_backup", &greedy_backup,
             "the greedy's q(a): value (V(P+(z, a)), eq. 3), bellman (the reward at an "
             "ending, else gamma V(P+(z, a))) or veto (0 at a failing ending, else V(P+(z, a)))");
    a->Visit("greedy_hold", &greedy_hold,
             "the greedy reads V this many steps ahead along each candidate action held "
             "constant (1 = eq. 3)");
    a->Visit("local_neurons", &local_neurons,
             "value functions with at least this many neurons are evaluated per decision through "
             "LocalRbfNetwork around the successors (same values to ~1e-14; 0 = never)");
    a->Visit("seed", &seed,
             "seed of backward exploration and fit (the projections have projections.seed)");
    SerializeNested(a, "task", &task);
  }
  bool IsValid(std::string* error) const;

  /// projection_dir's directories (split at ':'); empty if it is.
  std::vector<std::string> ProjectionDirs() const;
  /// How many P+ / P- pairs the method averages: projection_dir's directories if it is set,
  /// else projection_members.
  int ProjectionMembers() const;
  /// The threads `threads` asks for: itself if > 0, else the hardware's (at least 1).
  int Threads() const;
};

/// backward_noise in SI state units (empty if it is ""). @throws std::invalid_argument unless it
/// is "" or five finite numbers >= 0 separated by commas.
Eigen::VectorXd BackwardNoise(const AutolandConfig& config);

/// The task with training_target_region, if set, as its target region: what backward
/// exploration starts in and value iteration rewards (evaluation always uses config.task).
dynamics::AutolandTask::Options TrainingTaskOptions(const AutolandConfig& config);

}  // namespace vfa::experiments
