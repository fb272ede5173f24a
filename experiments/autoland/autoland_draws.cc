#include "autoland/autoland_draws.h"

#include <chrono>
#include <cstdio>
#include <string>
#include <utility>

#include "autoland/autoland_evaluation.h"
#include "autoland/autoland_projections.h"
#include "vfa/assert.h"
#include "vfa/random.h"

namespace vfa::experiments {
namespace {
constexpr std::uint32_t kDrawStream = 0xd4a5u;

// Draw k of `seed`: trained with DrawSeed(seed, k) and `recipe`, and records the seed; `method`
// names the caller in the error for a draw without a value function.
TrainingDraw TrainDrawK(const TrainDraw& train, std::uint64_t seed, int k,
                        const DrawRecipe& recipe, const char* method) {
  TrainingDraw draw = train(DrawSeed(seed, k), recipe);
  draw.seed = DrawSeed(seed, k);
  draw.recipe = recipe;
  VFA_THROW_UNLESS(draw.value_function != nullptr,
                   method << ": draw " << k << " has no value function");
  return draw;
}
}  // namespace

std::uint64_t DrawSeed(std::uint64_t seed, int k) {
  VFA_THROW_UNLESS(k >= 0, "DrawSeed(): draw index is " + std::to_string(k) + ", expected >= 0");
  if (k == 0) return seed;
  Rng rng = TrialRng(seed, static_cast<std::uint64_t>(k), kDrawStream);
  return rng();
}

int DoubtedCandidates(const AutolandConfig& config) {
  return config.draw_noise == "doubt" ? config.draws : config.extra_draws;
}

int DrawCandidates(const AutolandConfig& config) {
  const bool twice = config.draw_inverse == "both" || config.draw_noise == "both";
  return twice ? 2 * config.draws : config.draws;
}

DrawRecipe CandidateRecipe(const AutolandConfig& config, int k) {
  VFA_THROW_UNLESS(k >= 0, "CandidateRecipe(): draw index is " << k << ", expected >= 0");
  DrawRecipe recipe{config.backward_inverse, config.backward_noise};
  if (config.draw_inverse == "both") {
    recipe.backward_inverse = k < config.draws ? "learned" : "refined";
  }
  if (config.draw_noise == "odd" && k % 2 == 0) recipe.backward_noise.clear();
  const bool noiseless_first = config.draw_noise == "both" || config.draw_noise == "doubt";
  if (noiseless_first && k < config.draws) recipe.backward_noise.clear();
  return recipe;
}

std::vector<Eigen::VectorXd> DrawSelectionStarts(const dynamics::AutolandTask& task, int runs,
                                                 std::uint64_t seed) {
  return SeededStarts(task, runs, seed, kDrawStream);
}

int LandingsWithMargin(const dynamics::AutolandTask& task,
                       const std::vector<dynamics::AutolandEpisode>& episodes, double fraction) {
  VFA_THROW_UNLESS(fraction >= 0.0 && fraction < 0.5,
                   "LandingsWithMargin(): fraction is " << fraction << ", expected in [0, 0.5)");
  dynamics::AutolandTask::Options options = task.options();
  Box& target = options.target_region;
  const Eigen::VectorXd inset = fraction * (target.upper - target.lower);
  target.lower += inset;
  target.upper -= inset;
  const dynamics::AutolandTask inner(options);
  int landed = 0;
  for (const dynamics::AutolandEpisode& e : episodes) {
    const bool landed_here = e.outcome == dynamics::AutolandOutcome::kLanded;
    if (landed_here && inner.IsSuccessfulTouchdown(e.final_state)) ++landed;
  }
  return landed;
}

TrainingDraw SelectDraw(const AutolandConfig& config, const dynamics::AutolandTask& task,
                        const std::shared_ptr<const Dynamics>& forward, const Dynamics& plant,
                        const TrainDraw& train, nlohmann::json* info, double* flight_seconds,
                        std::vector<std::vector<dynamics::AutolandEpisode>>* flights) {
  VFA_THROW_UNLESS(forward != nullptr && train && info != nullptr && flight_seconds != nullptr,
                   "SelectDraw(): null argument");
  VFA_THROW_UNLESS(config.draws >= 1 && config.draw_runs >= 1,
                   "SelectDraw(): draws is " << config.draws << " and draw_runs "
                                             << config.draw_runs << ", expected >= 1");
  const int regular = DrawCandidates(config);
  const int doubted = DoubtedCandidates(config);
  const int most = regular + doubted;
  int candidates = regular;
  const std::vector<Eigen::VectorXd> starts =
      most > 1 ? DrawSelectionStarts(task, config.draw_runs, config.seed)
               : std::vector<Eigen::VectorXd>();
  nlohmann::json draws = nlohmann::json::array();
  TrainingDraw best;
  int best_index = -1, best_score = -1;
  const bool margin = config.draw_score == "margin";
  *flight_seconds = 0.0;
  if (flights != nullptr) flights->clear();
  for (int k = 0; k < candidates; ++k) {
    const DrawRecipe recipe = CandidateRecipe(config, k);
    const std::string& inverse = recipe.backward_inverse;
    // Extra draws (draw_inverse=same only) continue the draw seeds past config.draws;
    // draw_noise=doubt's noisy candidates reuse them.
    const bool reused = k < regular || config.draw_noise == "doubt";
    const int seed_index = reused ? k % config.draws : k;
    TrainingDraw draw = TrainDrawK(train, config.seed, seed_index, recipe, "SelectDraw()");
    if (most == 1) {  // Nothing to choose between: no flights, no report.
      *info = nlohmann::json();
      return draw;
    }
    const auto t0 = std::chrono::steady_clock::now();
    const std::unique_ptr<GreedyController> greedy =
        MakeGreedy(config, task, forward, draw.value_function);
    std::vector<dynamics::AutolandEpisode> episodes =
        FlyEpisodes(plant, task, *greedy, starts, config.seed, config.threads, 0,
                    "draw " + std::to_string(k + 1) + " of " + std::to_string(candidates));
    const nlohmann::json stats = EpisodeStatistics(episodes);
    const int landed = stats["successes"].get<int>();
    const int score =
        margin ? LandingsWithMargin(task, episodes, config.draw_margin) : landed;
    if (flights != nullptr) flights->push_back(std::move(episodes));
    *flight_seconds +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::fprintf(stderr, "[3/5] draw %d of %d (seed %llu, %s P-%s): %d of %d training starts "
                 "landed on the %s", k + 1, candidates, static_cast<unsigned long long>(draw.seed),
                 config.projection == "true" && inverse == "learned" ? "true" : inverse.c_str(),
                 recipe.backward_noise.empty() ? "" : ", backward noise", landed,
                 config.draw_runs, FlightPlantName(config.draw_plant, config).c_str());
    if (margin) std::fprintf(stderr, ", %d with margin %g", score, config.draw_margin);
    std::fprintf(stderr, "\n");
    draws.push_back({{"seed", draw.seed}, {"backward_inverse", inverse},
                     {"backward_noise", recipe.backward_noise},
                     {"patterns", draw.patterns.size()},
                     {"neurons", draw.value_function->num_neurons()}, {"landed", landed},
                     {"score", score}, {"outcomes", stats["outcomes"]}});
    if (score > best_score) {
      best_score = score;
      best_index = k;
      best = std::move(draw);
    }
    // After the last regular draw: the doubted ones, all of them, if the judge doubts the best.
    if (k + 1 == regular && doubted > 0 &&
        best_score < config.extra_draws_below * config.draw_runs) {
      candidates = most;
    }
  }
  *info = {{"draws", draws},
           {"chosen", best_index},
           {"score", margin ? "margin" : "landings"},
           {"runs", config.draw_runs},
           {"plant", config.draw_plant}};
  if (doubted > 0) (*info)["extra_draws"] = candidates - regular;
  return best;
}

std::vector<std::shared_ptr<const RbfNetwork>> TrainAllDraws(const AutolandConfig& config,
                                                             const TrainDraw& train,
                                                             TrainingDraw* first,
                                                             nlohmann::json* info) {
  VFA_THROW_UNLESS(train && first != nullptr && info != nullptr, "TrainAllDraws(): null argument");
  VFA_THROW_UNLESS(config.draws >= 2,
                   "TrainAllDraws(): draws is " << config.draws << ", expected >= 2");
  std::vector<std::shared_ptr<const RbfNetwork>> value_functions;
  nlohmann::json draws = nlohmann::json::array();
  for (int k = 0; k < config.draws; ++k) {
    TrainingDraw draw = TrainDrawK(train, config.seed, k, CandidateRecipe(config, k),
                                   "TrainAllDraws()");
    std::fprintf(stderr, "[3/5] draw %d of %d (seed %llu): %d patterns, %d neurons\n", k + 1,
                 config.draws, static_cast<unsigned long long>(draw.seed), draw.patterns.size(),
                 draw.value_function->num_neurons());
    draws.push_back({{"seed", draw.seed}, {"patterns", draw.patterns.size()},
                     {"neurons", draw.value_function->num_neurons()}});
    value_functions.push_back(draw.value_function);
    if (k == 0) *first = std::move(draw);
  }
  *info = {{"draws", draws}, {"combine", "max"}};
  return value_functions;
}

std::string DrawFlightsFile(int k) {
  VFA_THROW_UNLESS(k >= 0, "DrawFlightsFile(): draw index is " << k << ", expected >= 0");
  return "draw_flights" + std::to_string(k) + ".csv";
}

std::string DrawValueFunctionFile(int k) {
  VFA_THROW_UNLESS(k >= 0, "DrawValueFunctionFile(): draw index is " << k << ", expected >= 0");
  return k == 0 ? "value_function.txt" : "value_function_draw" + std::to_string(k) + ".txt";
}

}  // namespace vfa::experiments
