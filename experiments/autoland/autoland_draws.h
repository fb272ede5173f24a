#pragma once

// Option `draws` of `vfa autoland`: train backward exploration and the value function several
// times with independent seeds and keep the draw whose greedy policy lands most training starts
// (docs/autoland_sessions.md, "Choosing among training draws"). Why: a single draw's greedy either has a
// failure mode (bulk overshoots) or it does not, and which it is depends on the seed, not on
// anything the patterns alone reveal.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "autoland/autoland_config.h"
#include "vfa/backward_exploration.h"
#include "vfa/dynamics.h"
#include "vfa/dynamics/autoland.h"
#include "vfa/dynamics/autoland_episodes.h"
#include "vfa/rbf_network.h"

namespace vfa::experiments {

/// What may differ between the draws besides the seed: the backward inverse (draw_inverse) and
/// the noise on the backward steps (draw_noise).
struct DrawRecipe {
  std::string backward_inverse;  ///< In place of config.backward_inverse.
  std::string backward_noise;    ///< In place of config.backward_noise.
};

/// What one training draw produces (stages 2 and 3 with one seed).
struct TrainingDraw {
  std::uint64_t seed = 0;
  DrawRecipe recipe;
  LabelledPatterns patterns;
  std::shared_ptr<RbfNetwork> value_function;
  nlohmann::json backward_info = nlohmann::json::object();
  nlohmann::json fit_info = nlohmann::json::object();
  nlohmann::json combined_info;  ///< Null unless exploration=combined.
};

/// Trains one draw: the whole of stages 2 and 3 as `config` describes them, with `seed` in place
/// of config.seed and `recipe` in place of the config's keys it names.
using TrainDraw = std::function<TrainingDraw(std::uint64_t seed, const DrawRecipe& recipe)>;

/// The draws SelectDraw judges: config.draws, or with draw_inverse=both or draw_noise=both twice
/// as many (each draw seed once with the learned P- and once refined, or once without noise and
/// once with it).
int DrawCandidates(const AutolandConfig& config);

/// The candidates SelectDraw adds when the best of DrawCandidates(config) scores below
/// config.extra_draws_below x draw_runs: config.extra_draws new draw seeds, or with
/// draw_noise=doubt the config.draws seeds again with config.backward_noise.
int DoubtedCandidates(const AutolandConfig& config);

/// The recipe of candidate k of SelectDraw: with draw_inverse=both the learned P- for k <
/// config.draws and the refined one after, else config.backward_inverse; with draw_noise=odd no
/// noise for even k and config.backward_noise for odd k, with draw_noise=both no noise for k <
/// config.draws and config.backward_noise after (so also draw_noise=doubt), else
/// config.backward_noise.
/// @throws std::invalid_argument if k < 0.
DrawRecipe CandidateRecipe(const AutolandConfig& config, int k);

/// The training seed of draw k: `seed` itself for k = 0 (so draws = 1 is the single training of
/// before), else the first 64-bit draw of TrialRng(seed, k, 0xd4a5). `vfa autoland --set
/// seed=DrawSeed(s, k)` trains draw k of seed s alone.
/// @throws std::invalid_argument if k < 0.
std::uint64_t DrawSeed(std::uint64_t seed, int k);

/// The training starts the draws are judged on: SeededStarts(task, runs, seed, 0xd4a5), a stream
/// of their own (neither the evaluation's nor forward or combined exploration's).
std::vector<Eigen::VectorXd> DrawSelectionStarts(const dynamics::AutolandTask& task, int runs,
                                                 std::uint64_t seed);

/// How many `episodes` landed with their touchdown inside task's target region shrunk by
/// `fraction` of its extent on each side (draw_score=margin); fraction 0 counts the landings.
/// @throws std::invalid_argument unless fraction is in [0, 0.5).
int LandingsWithMargin(const dynamics::AutolandTask& task,
                       const std::vector<dynamics::AutolandEpisode>& episodes, double fraction);

/// Trains DrawCandidates(config) draws and returns the one whose greedy policy (MakeGreedy over
/// `forward`, P+) lands most of the config.draw_runs DrawSelectionStarts(config.seed) flown on
/// `plant` (the learned P+ or the simulator: draw_plant), or with draw_score=margin most of
/// them LandingsWithMargin(draw_margin); ties go to the earlier draw. Draw k has the seed
/// DrawSeed(config.seed, k % config.draws) and the CandidateRecipe(config, k). With
/// DoubtedCandidates(config) > 0, if the best of those scores below config.extra_draws_below x
/// draw_runs, candidates DrawCandidates(config) .. + DoubtedCandidates(config) - 1 are trained
/// and judged too (*info "extra_draws" says how many): with extra_draws the seeds
/// DrawSeed(config.seed, k), with draw_noise=doubt the regular seeds again, with noise. With one
/// candidate and nothing doubted it trains draw 0 and flies nothing. Only the best draw so far
/// is kept in memory.
/// *info gets, per draw, its seed, backward inverse and noise, patterns, neurons, landings, score
/// and outcomes, the score's name and the chosen index (null with one candidate); *flight_seconds the
/// judging flights' wall time, kept out of *info so that it stays the same for the same seed.
/// If `flights` is not null it gets every draw's judging flights, draw k's at index k (empty
/// with draws = 1), so that other ways of scoring them can be studied (draw_flights<k>.csv).
/// @throws std::invalid_argument on a null model, callback or output, draws or draw_runs < 1, or
/// a draw without a value function.
TrainingDraw SelectDraw(const AutolandConfig& config, const dynamics::AutolandTask& task,
                        const std::shared_ptr<const Dynamics>& forward, const Dynamics& plant,
                        const TrainDraw& train, nlohmann::json* info, double* flight_seconds,
                        std::vector<std::vector<dynamics::AutolandEpisode>>* flights = nullptr);

/// draw_combine=max: trains config.draws draws, draw k with DrawSeed(config.seed, k), and flies
/// nothing. Returns every draw's value function, draw 0's first; draw 0 itself (patterns, infos)
/// goes to *first, and the others' patterns are dropped once counted. *info gets, per draw, its
/// seed, patterns and neurons, and "combine": "max".
/// @throws std::invalid_argument on a null callback or output, draws < 2, or a draw without a
/// value function.
std::vector<std::shared_ptr<const RbfNetwork>> TrainAllDraws(const AutolandConfig& config,
                                                             const TrainDraw& train,
                                                             TrainingDraw* first,
                                                             nlohmann::json* info);

/// The file draw k's judging flights are written to (draws > 1, draw_combine=best):
/// draw_flights<k>.csv, in episodes.csv's columns without baselines.
std::string DrawFlightsFile(int k);

/// The file draw k's value function is saved in under draw_combine=max: value_function.txt for
/// draw 0 (as with one draw), value_function_draw<k>.txt for the others.
std::string DrawValueFunctionFile(int k);

}  // namespace vfa::experiments
