#include "autoland/autoland.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>
#include <vector>

#include "autoland/autoland_draws.h"
#include "autoland/autoland_evaluation.h"
#include "autoland/autoland_exploration.h"
#include "autoland/autoland_model_error.h"
#include "autoland/autoland_projections.h"
#include "autoland/autoland_qlearning.h"
#include "autoland/autoland_report.h"
#include "autoland/autoland_value_function.h"
#include "common/config_archive.h"
#include "common/output.h"
#include "common/patterns_csv.h"
#include "vfa/assert.h"
#include "vfa/atomic_file.h"
#include "vfa/backward_exploration.h"
#include "vfa/dynamics/aircraft_controllers.h"
#include "vfa/dynamics/aircraft_dynamics.h"
#include "vfa/dynamics/aircraft_model.h"
#include "vfa/random.h"
#include "vfa/refined_inverse.h"
#include "vfa/version.h"

namespace vfa::experiments {
namespace {

using dynamics::AircraftStateFromPaperUnits;
using dynamics::AircraftStateToPaperUnits;
using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

// How many value functions the greedy reads: every draw's under draw_combine=max, else the kept
// draw's alone.
int KeptDraws(const AutolandConfig& config) {
  return config.draws > 1 && config.draw_combine == "max" ? config.draws : 1;
}

// Adds the time since `since` to (*seconds)[stage] (stages that run once per training draw).
void AddSeconds(nlohmann::json* seconds, const char* stage, Clock::time_point since) {
  (*seconds)[stage] = seconds->value(stage, 0.0) + Seconds(since);
}

// The box backward (and bidirectional forward) exploration must stay in (key backward_box).
Box BackwardBox(const AutolandConfig& config, const dynamics::AutolandTask& task, const AutolandProjections& p) {
  Box box = task.options().state_box;
  box.lower(dynamics::kDh) = 0.0;
  if (config.backward_box == "hull") {
    const Box hull = StartTargetHull(task);
    box = Box(box.lower.cwiseMax(hull.lower), box.upper.cwiseMin(hull.upper));
  } else if (config.backward_box == "near") {
    // Only the hull's far d_x bound: states beyond the start region (plus 10%) serve no start.
    box.upper(dynamics::kDx) = std::min(box.upper(dynamics::kDx), StartTargetHull(task).upper(dynamics::kDx));
  } else if (config.backward_box == "domain" && p.learned != nullptr) {  // pair 0's, of an ensemble
    const Box& domain = p.learned->inverse().domain();
    box = Box(box.lower.cwiseMax(domain.lower), box.upper.cwiseMin(domain.upper));
  }
  // Keeps the backward trajectories off the box's sink-rate limit, where a state P- calls
  // admissible can lie beyond the limit on the true simulator.
  box.lower(dynamics::kVh) += config.backward_vh_margin / 3.6;
  // The same at the climb-rate limit: zooms that P- finds admissible leave the box forwards.
  box.upper(dynamics::kVh) -= config.backward_climb_margin / 3.6;
  return box;
}

// The seed of tube_transitions' scouting backward exploration: from projections.seed alone.
std::uint64_t TubeScoutSeed(std::uint64_t projection_seed) {
  Rng rng = TrialRng(projection_seed, 0, 0x70be);
  return rng();
}

// Stage 2. Target states: uniform in table 1's target region at touchdown, d_h in
// [V_h dt, 0] (touchdown is the first step with d_h <= 0). Predecessors must be airborne.
LabelledPatterns ExploreBackwards(const AutolandConfig& config, const dynamics::AutolandTask& task,
                                  const AutolandProjections& p, nlohmann::json* info) {
  BackwardExploration::Options o = SearchOptions(config);
  if (config.backward_actions == "grid") {
    o.action_set = GridActions(p.backward->action_bounds(), config.value_iteration_actions);
  }
  o.record_every = config.record_every;
  o.predecessor_noise = BackwardNoise(config);
  o.restart_probability = config.restart_probability;
  o.restart_tournament = config.restart_tournament;
  o.restart_islands = config.restart_islands;
  o.bias_probability = config.bias_probability;
  o.bias_candidates = config.bias_candidates;
  o.bias_horizon = config.bias_horizon;
  // The guide of restarts and biased steps: table 1's start region (the task's definition).
  o.bias_region = task.options().start_region;
  o.bias_aim = config.bias_aim == "point"    ? BackwardExploration::BiasAim::kSampledPoint
               : config.bias_aim == "sparse" ? BackwardExploration::BiasAim::kSparsestCell
                                             : BackwardExploration::BiasAim::kRegion;
  o.aim_share = config.aim_share;
  o.aim_candidates = config.aim_candidates;
  o.aim_bins = config.aim_bins;
  o.seed = config.seed;
  o.state_box = BackwardBox(config, task, p);
  if (config.keep == "start-region") {
    o.reach_region = task.options().start_region;
    o.stop_at_reach_region = true;
  }
  const Box target = task.options().target_region;
  const double dt = p.backward->time_step();
  auto sample = [target, dt](Rng* rng) {
    Eigen::VectorXd z(5);
    for (int i = 0; i < 5; ++i) z(i) = Uniform(target.lower(i), target.upper(i), rng);
    z(dynamics::kDh) = Uniform(std::min(z(dynamics::kVh) * dt, 0.0), 0.0, rng);
    return z;
  };
  auto airborne = [](CRef z) { return z(dynamics::kDh) > 0.0; };
  std::unique_ptr<Dynamics> inverse_override;
  if (config.backward_inverse == "simulator") {
    // An ablation: the simulator's exact inverse lays the patterns; P+ stays the learned one.
    inverse_override = dynamics::MakeAircraftDynamics(config.integrator);
  } else if (config.backward_inverse == "refined") {
    RefinedInverse::Options r;
    r.max_iterations = config.refine_iterations;
    r.tolerance = config.refine_tolerance;
    const Box& state_box = task.options().state_box;
    r.scale = state_box.upper - state_box.lower;
    inverse_override = std::make_unique<RefinedInverse>(*p.backward, r);
  }
  LabelledPatterns patterns;
  const BackwardExploration::Summary s = BackwardExploration(o).Run(
      inverse_override != nullptr ? *inverse_override : *p.backward, sample, airborne, &patterns);
  std::fprintf(stderr, "[2/5] backward exploration: %s\n", s.message.c_str());
  const int recorded = patterns.size();
  if (config.record_high_every > 1) {
    patterns = ThinHighPatterns(patterns, 1000.0 * config.record_high_above, config.record_high_every);
    std::fprintf(stderr, "[2/5] thinned above %g km to every %d steps: %d of %d patterns kept\n",
                 config.record_high_above, config.record_high_every, patterns.size(), recorded);
  }
  // Coverage diagnostics: patterns in the start region, and those at its distance (d_x in the
  // start region's range) with their median speed and height in paper units.
  int in_start = 0;
  std::vector<double> far_vx, far_dh;
  const Box& start = task.options().start_region;
  for (int j = 0; j < patterns.size(); ++j) {
    const auto z = patterns.states.col(j);
    in_start += start.Contains(z);
    if (z(dynamics::kDx) >= start.lower(dynamics::kDx) && z(dynamics::kDx) <= start.upper(dynamics::kDx)) {
      const Eigen::VectorXd paper = AircraftStateToPaperUnits(z);
      far_vx.push_back(paper(dynamics::kVx));
      far_dh.push_back(paper(dynamics::kDh));
    }
  }
  auto median = [](std::vector<double> v) {
    if (v.empty()) return -1.0;
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  *info = {{"message", s.message},          {"trajectories", s.trajectories},
           {"kept_trajectories", s.kept_trajectories}, {"patterns", patterns.size()},
           {"recorded_patterns", recorded},
           {"steps", s.steps}, {"retries", s.retries}, {"backtracks", s.backtracks},
           {"restarts", s.restarts}, {"biased_steps", s.biased_steps},
           {"ended_no_predecessor", s.ended_no_predecessor},
           {"ended_left_box", s.ended_left_box}, {"ended_max_steps", s.ended_max_steps},
           {"ended_in_start_region", s.ended_in_reach_region},
           {"longest_kept", s.longest_kept}, {"patterns_in_start_region", in_start},
           {"start_region_roots", s.bias_region_roots},
           {"start_region_top_root_share", s.bias_region_top_root_share},
           {"patterns_at_start_distance", far_vx.size()},
           {"median_v_x_kmh_at_start_distance", median(far_vx)},
           {"median_d_h_km_at_start_distance", median(far_dh)}};
  return patterns;
}

// Medians of (alpha, V_x, V_h) in paper units over the patterns with steps in [lo, hi).
Eigen::VectorXd SliceAt(const LabelledPatterns& p, int lo, int hi) {
  Eigen::VectorXd out(3);
  for (int d = 0; d < 3; ++d) {
    std::vector<double> v;
    for (int j = 0; j < p.size(); ++j) {
      if (p.steps(j) >= lo && p.steps(j) < hi && p.steps(j) >= 0) {
        v.push_back(AircraftStateToPaperUnits(p.states.col(j))(2 + d));
      }
    }
    if (v.empty()) {
      out(d) = (d == 0 ? 5.0 : d == 1 ? 400.0 : -50.0);
      continue;
    }
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    out(d) = v[v.size() / 2];
  }
  return out;
}

}  // namespace

nlohmann::json SavedAutolandConfig(const std::string& dir) {
  const nlohmann::json saved = ReadJsonFile(dir + "/config.json");
  if (!saved.contains("config") || !saved["config"].is_object()) {
    throw std::runtime_error(dir + "/config.json has no \"config\" object");
  }
  return saved["config"];
}

nlohmann::json RunAutoland(const AutolandConfig& config, const std::string& out_dir,
                           const std::string& load_dir) {
  // The discretised eq. 13 baseline (section 5) instead of the paper's method.
  if (config.method == "q-learning") return RunAutolandQLearning(config, out_dir, load_dir);
  std::string error;
  if (!config.IsValid(&error)) throw std::invalid_argument("autoland: invalid config: " + error);
  EnsureDirectory(out_dir);
  const Clock::time_point begin = Clock::now();
  nlohmann::json seconds = nlohmann::json::object();
  const dynamics::AutolandTask task(config.task.ToOptions());
  // Backward exploration and value iteration aim at this one; evaluation judges by `task`.
  const dynamics::AutolandTask training_task(TrainingTaskOptions(config));
  AutolandConfig copy = config;
  WriteJson(out_dir + "/config.json", {{"config", ConfigToJson(copy)},
                                       {"load", load_dir},
                                       {"build", BuildInfo()}});

  Clock::time_point t0 = Clock::now();
  AutolandProjections projections = MakeProjections(config, out_dir, load_dir);
  seconds["projections"] = Seconds(t0);
  if (config.tube_transitions > 0 && load_dir.empty()) {
    // The scouting exploration depends on the projection settings only, not on `seed`, so the
    // retrained pair is a property of the projections like the box-trained one.
    t0 = Clock::now();
    AutolandConfig scout = config;
    scout.seed = TubeScoutSeed(config.projections.seed);
    nlohmann::json scout_info;
    std::fprintf(stderr, "[1/5] tube data: scouting backward exploration\n");
    const LabelledPatterns tubes = ExploreBackwards(scout, training_task, projections, &scout_info);
    projections.info["tube_data"] = RetrainOnTubeData(config, tubes.states, out_dir, &projections);
    projections.info["tube_data"]["scout_seed"] = scout.seed;
    projections.info["tube_data"]["scout_patterns"] = tubes.size();
    seconds["tube_data"] = Seconds(t0);
  }

  nlohmann::json backward_info = nlohmann::json::object(), fit_info = nlohmann::json::object();
  nlohmann::json results_combined, draw_info;
  LabelledPatterns patterns;
  // The greedy's value function: the kept draw's, or every draw's under draw_combine=max (draw
  // 0 first, the one the figures show).
  std::vector<std::shared_ptr<const RbfNetwork>> value_functions;
  const int kept_draws = KeptDraws(config);
  if (!load_dir.empty()) {
    std::fprintf(stderr, "[2/5] [3/5] loading %s/value_function.txt\n", load_dir.c_str());
    for (int k = 0; k < kept_draws; ++k) {
      value_functions.push_back(std::make_shared<RbfNetwork>(
          RbfNetwork::Load(load_dir + "/" + DrawValueFunctionFile(k))));
    }
    fit_info = {{"source", load_dir}, {"neurons", value_functions.front()->num_neurons()}};
  } else {
    // One draw's configuration: the keys that choose among draws are resolved into its recipe,
    // and left as they are they would not hold for it (draw_noise=both with this draw's empty
    // backward_noise), which MakeGreedy's check refuses in combined rounds.
    auto draw_config = [&](std::uint64_t seed, const DrawRecipe& recipe) {
      AutolandConfig c = config;
      c.seed = seed;
      c.backward_inverse = recipe.backward_inverse;
      c.backward_noise = recipe.backward_noise;
      c.draw_noise = "all";
      c.draw_inverse = "same";
      return c;
    };
    // Combined exploration's rounds and refits on a trained draw (exploration=combined).
    auto fill = [&](const AutolandConfig& c, TrainingDraw* draw) {
      const Clock::time_point t = Clock::now();
      auto refit = [&](const LabelledPatterns& all, nlohmann::json* info) {
        return FitValueFunction(c, training_task, projections.forward.get(), all, info);
      };
      const std::shared_ptr<const Dynamics> plant = FlightPlant(c.combined_plant, c, projections);
      draw->combined_info = CombineExploration(c, task, projections.forward, *plant, refit,
                                               &draw->patterns, &draw->value_function,
                                               &draw->fit_info);
      AddSeconds(&seconds, "combined_exploration", t);
    };
    // combined_draws=kept under draw_combine=max keeps, and so fills, every draw.
    const bool fill_kept = config.exploration == "combined" && config.combined_draws == "kept" &&
                           config.draw_combine == "best";
    // Stages 2 and 3 with one seed: a training draw (option draws trains several).
    const TrainDraw train = [&](std::uint64_t seed, const DrawRecipe& recipe) {
      const AutolandConfig c = draw_config(seed, recipe);
      TrainingDraw draw;
      Clock::time_point t = Clock::now();
      if (c.exploration == "forward") {
        draw.patterns = ExploreForwards(c, task, *projections.forward, &draw.backward_info);
      } else {
        draw.patterns = ExploreBackwards(c, training_task, projections, &draw.backward_info);
      }
      if (c.exploration == "bidirectional") {
        nlohmann::json info;
        const LabelledPatterns joined =
            ExploreBidirectional(c, task, projections.forward, BackwardBox(c, task, projections),
                                 draw.patterns, &info);
        AppendPatterns(joined, &draw.patterns);
        draw.backward_info["bidirectional"] = info;
      }
      AddFailurePatterns(c, task, &draw.patterns, &draw.backward_info);
      AddSeconds(&seconds, "backward_exploration", t);
      t = Clock::now();
      draw.value_function = std::make_shared<RbfNetwork>(FitValueFunction(
          c, training_task, projections.forward.get(), draw.patterns, &draw.fit_info));
      AddSeconds(&seconds, "value_fit", t);
      if (c.exploration == "combined" && !fill_kept) fill(c, &draw);
      return draw;
    };
    TrainingDraw chosen;
    if (kept_draws > 1) {
      value_functions = TrainAllDraws(config, train, &chosen, &draw_info);
    } else {
      double flight_seconds = 0.0;
      std::vector<std::vector<dynamics::AutolandEpisode>> flights;
      chosen = SelectDraw(config, task, projections.forward,
                          *FlightPlant(config.draw_plant, config, projections), train, &draw_info,
                          &flight_seconds, &flights);
      if (!draw_info.is_null()) seconds["draw_selection"] = flight_seconds;
      for (std::size_t k = 0; k < flights.size(); ++k) {
        WriteEpisodesCsv(out_dir + "/" + DrawFlightsFile(static_cast<int>(k)), flights[k], {}, {});
      }
      // With one candidate the draw is the seed's own training, so this is its fill as well.
      if (fill_kept) fill(draw_config(chosen.seed, chosen.recipe), &chosen);
      value_functions = {chosen.value_function};
    }
    patterns = std::move(chosen.patterns);
    backward_info = std::move(chosen.backward_info);
    fit_info = std::move(chosen.fit_info);
    results_combined = std::move(chosen.combined_info);
    WriteFileAtomically(out_dir + "/patterns.csv", PatternsCsv(patterns));
  }
  for (std::size_t k = 0; k < value_functions.size(); ++k) {
    value_functions[k]->Save(out_dir + "/" + DrawValueFunctionFile(static_cast<int>(k)));
  }

  t0 = Clock::now();
  std::fprintf(stderr, "[4/5] [5/5] greedy policy (argmax %s, %s P+) on the true simulator (%s), "
               "%d runs\n", config.argmax.c_str(), config.projection.c_str(),
               config.integrator.c_str(), config.runs);
  const std::unique_ptr<dynamics::AircraftDynamics> truth =
      dynamics::MakeAircraftDynamics(config.integrator);
  const std::vector<Eigen::VectorXd> starts = EvaluationStarts(task, config.runs, config.eval_seed);
  const std::unique_ptr<GreedyController> greedy =
      MakeGreedy(config, task, projections.forward, value_functions);
  const std::vector<dynamics::AutolandEpisode> episodes =
      FlyEpisodes(*truth, task, *greedy, starts, config.eval_seed, config.threads, config.traces,
                  "greedy");
  seconds["evaluation"] = Seconds(t0);

  nlohmann::json results = EpisodeStatistics(episodes);
  results["crash_limits"] = CrashLimits(episodes, task);
  if (config.projection != "true" && config.traces > 0) {
    const Dynamics* inverse =
        projections.backward && projections.backward->can_step_back() ? projections.backward.get()
                                                                      : nullptr;
    results["model_error_along_flights"] =
        ModelErrorAlongFlights(*projections.forward, inverse, episodes);
  }
  results["paper_claim"] = "in more than 500 runs it always attracted the aircraft and led it "
                           "towards the target (section 4.2)";
  std::vector<std::string> baseline_names;
  std::vector<std::vector<dynamics::AutolandEpisode>> baseline_episodes;
  if (config.baselines) {
    t0 = Clock::now();
    results["baselines"] = FlyBaselines(*truth, task, starts, config.eval_seed, config.threads,
                                        &baseline_names, &baseline_episodes);
    seconds["baselines"] = Seconds(t0);
  }
  results["projections"] = projections.info;
  results["exploration"] = config.exploration;
  results["backward_exploration"] = backward_info;
  if (!results_combined.is_null()) results["combined_exploration"] = results_combined;
  if (!draw_info.is_null()) results["draw_selection"] = draw_info;
  results["value_function"] = fit_info;
  int neurons = 0;
  for (const auto& v : value_functions) neurons += v->num_neurons();
  results["neurons"] = neurons;  // Of every draw the greedy reads (draw_combine=max).
  // The figures show draw 0's value function, not the maximum the greedy reads.
  if (kept_draws > 1) results["figures_value_function"] = "draw 0";
  results["patterns"] = fit_info.value("patterns", 0);
  results["argmax"] = config.argmax;
  results["projection"] = config.projection;
  results["integrator"] = config.integrator;
  results["eval_seed"] = config.eval_seed;
  results["seed"] = config.seed;
  // The ablation table's columns (docs/ablation.md): training = everything before the
  // evaluation except the projections; decision time = evaluation time per greedy step.
  double training = 0.0;
  for (const char* stage :
       {"backward_exploration", "value_fit", "combined_exploration", "draw_selection"}) {
    if (seconds.contains(stage)) training += seconds[stage].get<double>();
  }
  results["training_seconds"] = training;
  long long steps = 0;
  for (const dynamics::AutolandEpisode& e : episodes) steps += e.steps;
  results["decision_seconds"] = steps > 0 ? seconds["evaluation"].get<double>() / steps : 0.0;
  if (fit_info.contains("final_rmse")) results["fit_error"] = fit_info["final_rmse"];

  WriteEpisodeFiles(out_dir, episodes, baseline_names, baseline_episodes, config.traces);
  std::vector<Eigen::VectorXd> slices;
  std::vector<std::string> titles;
  auto slice_title = [](const char* what, const Eigen::VectorXd& s) {
    char text[160];
    std::snprintf(text, sizeof(text), "%s: alpha %.1f deg, V_x %.0f km/h, V_h %.0f km/h", what,
                  s(0), s(1), s(2));
    return std::string(text);
  };
  if (patterns.size() > 0) {
    slices = {SliceAt(patterns, 0, 100), SliceAt(patterns, 150, 1 << 30)};
    titles = {slice_title("near (k < 100)", slices[0]), slice_title("far (k >= 150)", slices[1])};
  } else {
    slices = {(Eigen::VectorXd(3) << 5.0, 300.0, -30.0).finished(),
              (Eigen::VectorXd(3) << 0.0, 600.0, -50.0).finished()};
    titles = {slice_title("slice", slices[0]), slice_title("slice", slices[1])};
  }
  const ValueReading reading = config.value_reading();
  WriteValueSlices(out_dir + "/value_slices.svg", *value_functions.front(), reading, slices, titles);
  WriteTrajectoryPlots(out_dir, episodes, patterns.size() > 0 ? &patterns : nullptr);
  results["figures"] = WritePngFigures(out_dir, *value_functions.front(), reading, slices, titles,
                                       config.traces > 0 && !episodes.empty());
  seconds["total"] = Seconds(begin);
  results["seconds"] = seconds;
  WriteJson(out_dir + "/results.json", results);
  return results;
}

std::vector<std::string> AutolandOutputFiles(const AutolandConfig& config,
                                             const nlohmann::json& results, bool loaded) {
  std::vector<std::string> files = {"config.json", "results.json", "episodes.csv"};
  for (int k = 0; k < std::min(config.traces, config.runs); ++k) {
    files.push_back("episode_" + std::to_string(k) + ".csv");
  }
  const int kept_draws = KeptDraws(config);
  for (int k = 0; k < kept_draws; ++k) files.push_back(DrawValueFunctionFile(k));
  if (!loaded) {
    files.push_back("patterns.csv");
    // SelectDraw flies the judging flights only when there is a choice to make, one file per
    // draw judged (with extra_draws, results.json says how many were).
    const auto judged = results.find("draw_selection");
    if (kept_draws == 1 && judged != results.end() && judged->contains("draws")) {
      for (std::size_t k = 0; k < (*judged)["draws"].size(); ++k) {
        files.push_back(DrawFlightsFile(static_cast<int>(k)));
      }
    }
  }
  if (config.projection == "learned") {
    const int members = config.ProjectionMembers();
    for (int k = 0; k < members; ++k) {
      files.push_back(ProjectionPairFile("p_plus", k));
      files.push_back(ProjectionPairFile("p_minus", k));
    }
  }
  files.push_back("value_slices.svg");
  files.push_back("trajectories.svg");
  if (config.traces > 0 && config.runs > 0) {
    files.push_back("landing_states.svg");
    files.push_back("landing_actions.svg");
  }
  files.push_back("value_function.dat");
  for (const nlohmann::json& png : results.at("figures").at("png")) {
    files.push_back(png.get<std::string>());
    files.push_back(png.get<std::string>() + ".gp");  // the gnuplot script, to render it again
  }
  return files;
}

std::string AutolandSummaryText(const nlohmann::json& r) {
  if (r.value("method", "rbf") == "q-learning") return AutolandQLearningSummaryText(r);
  std::ostringstream out;
  char line[512];
  out << "vfa autoland: greedy policy a = argmax V(P+(z, a)) (" << r["projection"].get<std::string>()
      << " P+, argmax " << r["argmax"].get<std::string>() << ") on the true simulator ("
      << r["integrator"].get<std::string>() << "), eval seed " << r["eval_seed"].get<std::uint64_t>()
      << "\n";
  out << SuccessRateLine("greedy", r);
  out << "  paper:     " << r["paper_claim"].get<std::string>() << "\n";
  if (r.contains("baselines")) {
    out << "baselines on the same starts:\n";
    for (const auto& [name, s] : r["baselines"].items()) out << SuccessRateLine(name.c_str(), s);
  }
  const nlohmann::json& td = r["touchdown"];
  if (td["count"].get<int>() > 0) {
    out << "greedy touchdowns (" << td["count"].get<int>()
        << "), mean [min, max] in km, km, deg, km/h, km/h:";
    for (int k = 0; k < 5; ++k) {
      std::snprintf(line, sizeof(line), " %.3g [%.3g, %.3g]", td["mean"][k].get<double>(),
                    td["min"][k].get<double>(), td["max"][k].get<double>());
      out << line;
    }
    out << "\n";
  }
  if (r.contains("crash_limits")) out << CrashLimitsLine(r["crash_limits"]);
  std::snprintf(line, sizeof(line), "mean steps %.1f, neurons %d, patterns %d\n",
                r["mean_steps"].get<double>(), r["neurons"].get<int>(), r["patterns"].get<int>());
  out << line;
  out << StageTimesLine(r["seconds"]);
  return out.str();
}

}  // namespace vfa::experiments
