#include "pathplan/pathplan.h"

#include <chrono>
#include <cstdio>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "common/config_archive.h"
#include "common/output.h"
#include "common/split.h"
#include "common/svg_plot.h"
#include "pathplan/pathplan_figures.h"
#include "pathplan/pathplan_trials.h"
#include "vfa/assert.h"
#include "vfa/atomic_file.h"
#include "vfa/dynamics/room_policies.h"

namespace vfa::experiments::pathplan {
namespace {

using dynamics::kPi;
using dynamics::RoomOutcome;

// The paper's figures (section 4.1), for the summary.
constexpr double kPaperStatic = 0.988;
constexpr double kPaperDynamic = 0.886;

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

nlohmann::json SummaryJson(const PathplanSummary& s) {
  nlohmann::json outcomes = nlohmann::json::object();
  for (const auto& [name, count] : s.outcomes) outcomes[name] = count;
  return {{"policy", s.policy},
          {"trials", s.trials},
          {"successes", s.successes},
          {"success_rate", s.success_rate},
          {"ci95_low", s.ci95_low},
          {"ci95_high", s.ci95_high},
          {"outcomes", outcomes},
          {"collisions", s.collisions},
          {"unavoidable_collisions", s.unavoidable_collisions},
          {"unavoidable_share", s.unavoidable_share()},
          {"doomed_starts", s.doomed_starts},
          {"mean_steps", s.mean_steps}};
}

void PrintRow(const PathplanSummary& s) {
  std::printf("  %-16s %6.2f%% [%6.2f, %6.2f]  %5d %5d %5d %5d   %4d/%-4d    %5d\n",
              s.policy.c_str(), 100.0 * s.success_rate, 100.0 * s.ci95_low, 100.0 * s.ci95_high,
              s.outcomes.at("reached-goal"), s.outcomes.at("collision"), s.outcomes.at("left-room"),
              s.outcomes.at("step-limit"), s.unavoidable_collisions, s.collisions,
              s.doomed_starts);
}

}  // namespace

PathplanConfig::PathplanConfig() = default;

bool PathplanConfig::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  if (!RoomTrialKeysAreValid(obstacles, trials, threads, traces, error)) return false;
  if (avoidance_candidates < 1) return fail("avoidance_candidates must be >= 1");
  if (gif_frames < 1) return fail("gif_frames must be >= 1");
  std::string detail;
  if (!data.IsValid(&detail)) return fail("v1: " + detail);
  if (!fit.IsValid(&detail)) return fail("v1: " + detail);
  if (!planner.IsValid(&detail)) return fail("planner: " + detail);
  if (!room.IsValid(error)) return false;
  if (baselines != "none") {
    for (const std::string& name : SplitList(baselines)) {
      try {
        dynamics::MakeRoomPolicy(name);
      } catch (const std::exception& e) {
        return fail(std::string("baselines: ") + e.what());
      }
    }
  }
  return true;
}

void RunPathplan(const PathplanConfig& config, const std::string& out_dir,
                 const std::string& load_dir) {
  std::string error;
  if (!config.IsValid(&error)) throw std::invalid_argument("pathplan config: " + error);
  EnsureDirectory(out_dir);
  const auto start = std::chrono::steady_clock::now();
  const dynamics::Room::Options static_room = config.room.ToOptions(false);

  // V1: learned from static single-obstacle exploration, or loaded.
  auto v1 = std::make_shared<RbfNetwork>(2);
  nlohmann::json training = nlohmann::json::object();
  if (!load_dir.empty()) {
    *v1 = RbfNetwork::Load(load_dir + "/v1.txt");
    VFA_THROW_UNLESS(v1->dim() == 2, "RunPathplan(): " << load_dir << "/v1.txt is a "
                                                       << v1->dim() << "-D network, expected 2-D");
    training = {{"loaded_from", load_dir + "/v1.txt"}};
    std::fprintf(stderr, "pathplan: V1 loaded from %s/v1.txt (%d neurons)\n", load_dir.c_str(),
                 v1->num_neurons());
  } else {
    std::fprintf(stderr, "pathplan: exploring %d single-obstacle start states x %d rollouts\n",
                 config.data.start_states, config.data.rollouts);
    V1Data data;
    std::vector<V1RelabelRound> rounds;
    V1Model model = TrainV1(static_room, config.data, config.fit, &data, &rounds);
    std::fprintf(stderr, "pathplan: %ld patterns (%d of %d exploration rollouts reached the target)\n",
                 static_cast<long>(data.points.cols()), data.rollouts_reaching_target,
                 data.rollouts);
    nlohmann::json round_json = nlohmann::json::array();
    for (size_t r = 0; r < rounds.size(); ++r) {
      const V1RelabelRound& g = rounds[r];
      std::fprintf(stderr,
                   "pathplan: round %zu: %d start states improved, %d reached, label mean %.3f; "
                   "%d room patterns (room episodes reaching the goal %.1f%%); RMSE %.4f, %d "
                   "neurons, %.1f s\n",
                   r + 1, g.improved, g.reached, g.label_mean, g.room_patterns,
                   100.0 * g.room_success, g.rmse, g.neurons, g.seconds);
      round_json.push_back({{"improved", g.improved},
                            {"reached", g.reached},
                            {"start_label_mean", g.label_mean},
                            {"patterns", g.patterns},
                            {"room_patterns", g.room_patterns},
                            {"room_success_rate", g.room_success},
                            {"rmse", g.rmse},
                            {"neurons", g.neurons},
                            {"seconds", g.seconds}});
    }
    *v1 = model.network;
    std::fprintf(stderr, "pathplan: V1 %s\n", model.fit.BriefReport().c_str());
    training = {{"patterns", data.points.cols()},
                {"rollouts", data.rollouts},
                {"rollouts_reaching_target", data.rollouts_reaching_target},
                {"label_mean", model.label_mean},
                {"greedy_rounds", round_json},
                {"rmse_initial", model.fit.initial_rmse},
                {"rmse_final", model.fit.final_rmse},
                {"neurons_initial", model.fit.initial_neurons},
                {"neurons_final", model.fit.final_neurons},
                {"epochs", model.fit.epochs},
                {"termination", ToString(model.fit.termination)}};
  }
  v1->Save(out_dir + "/v1.txt");
  const double training_seconds = Seconds(start);
  training["seconds"] = training_seconds;
  training["v1_head_on_1_5m"] = EvaluateV1(*v1, 1.5, 0.0);
  training["v1_behind_1_5m"] = EvaluateV1(*v1, 1.5, kPi);

  const ValueFunctionPolicy planner(v1, config.planner);
  std::vector<std::unique_ptr<dynamics::RoomPolicy>> baselines;
  if (config.baselines != "none") {
    for (const std::string& name : SplitList(config.baselines)) {
      baselines.push_back(dynamics::MakeRoomPolicy(name));
    }
  }
  std::vector<std::string> modes;
  ObstacleModes(config.obstacles, &modes, nullptr);  // validated with the config

  nlohmann::json results = {{"experiment", "pathplan"},
                            {"seed", config.seed},
                            {"training", training},
                            {"paper", {{"static", kPaperStatic}, {"dynamic", kPaperDynamic}}}};
  nlohmann::json codes = nlohmann::json::array({planner.name()});
  for (const auto& b : baselines) codes.push_back(b->name());
  results["policy_codes"] = codes;
  std::vector<std::vector<double>> rows;
  const auto evaluation_start = std::chrono::steady_clock::now();
  for (const std::string& mode : modes) {
    const bool dynamic = mode == "dynamic";
    PathplanRunOptions options;
    options.run.room = config.room.ToOptions(dynamic);
    options.run.trials = config.trials;
    options.run.seed = config.seed;
    options.run.num_threads = config.threads;
    options.run.num_traces = config.traces;
    options.avoidance_candidates = config.avoidance_candidates;
    std::fprintf(stderr, "pathplan: %s obstacles, %d trials, seed %llu: value-function ...\n",
                 mode.c_str(), config.trials, static_cast<unsigned long long>(config.seed));
    std::vector<PathplanSummary> summaries;
    summaries.push_back(RunPathplanTrials(options, planner));
    for (const auto& b : baselines) {
      std::fprintf(stderr, "pathplan: %s obstacles: %s ...\n", mode.c_str(), b->name().c_str());
      PathplanRunOptions baseline_options = options;
      baseline_options.run.num_traces = 0;
      baseline_options.frame_traces = 0;
      summaries.push_back(RunPathplanTrials(baseline_options, *b));
    }
    const PathplanSummary& main = summaries.front();
    const double paper = dynamic ? kPaperDynamic : kPaperStatic;
    std::printf("%s obstacles (%d trials, seed %llu): paper %.1f%%\n", mode.c_str(), config.trials,
                static_cast<unsigned long long>(config.seed), 100.0 * paper);
    std::printf("  %-16s %7s %18s  %5s %5s %5s %5s   %s  %s\n", "policy", "success",
                "95% Wilson", "goal", "coll", "left", "limit", "unavoidable/collisions",
                "doomed starts");
    for (const PathplanSummary& s : summaries) PrintRow(s);
    nlohmann::json mode_json = SummaryJson(main);
    mode_json["paper_success_rate"] = paper;
    nlohmann::json baseline_json = nlohmann::json::object();
    for (size_t i = 1; i < summaries.size(); ++i) {
      baseline_json[summaries[i].policy] = SummaryJson(summaries[i]);
    }
    mode_json["baselines"] = baseline_json;
    results[mode] = mode_json;
    for (size_t p = 0; p < summaries.size(); ++p) {
      const PathplanSummary& s = summaries[p];
      for (int k = 0; k < s.trials; ++k) {
        rows.push_back({dynamic ? 1.0 : 0.0, static_cast<double>(p), static_cast<double>(k),
                        static_cast<double>(s.trial_outcomes[static_cast<size_t>(k)]),
                        static_cast<double>(s.trial_steps[static_cast<size_t>(k)]),
                        static_cast<double>(s.trial_unavoidable[static_cast<size_t>(k)]),
                        static_cast<double>(s.trial_doomed_start[static_cast<size_t>(k)])});
      }
    }
    // Pictures: the first traced trial's path, and the dynamic animation.
    for (const TrialTrace& trace : main.traces) {
      std::vector<Eigen::Vector2d> obstacles;
      if (trace.obstacles.empty()) {
        // Static room: the obstacles never move, so the world generator's first draws give them.
        dynamics::Room room(options.run.room);
        std::mt19937_64 rng = TrialGenerator(config.seed, trace.trial, 0);
        room.Reset(&rng);
        obstacles = room.obstacles();
      }
      const std::string name = out_dir + "/path_" + mode + "_" + std::to_string(trace.trial);
      WriteFileAtomically(name + ".png", EncodePng(RenderPath(trace, obstacles, options.run.room, 12.0)));
      std::vector<std::vector<double>> path_rows;
      for (size_t t = 0; t < trace.robot.size(); ++t) {
        path_rows.push_back({static_cast<double>(t), trace.robot[t].x(), trace.robot[t].y()});
      }
      WriteCsv(name + ".csv", {"t", "x_m", "y_m"}, path_rows);
    }
    if (dynamic) {
      // The animation: the first trial that reached the goal (else trial 0), replayed with the
      // obstacles recorded (same generators, so the same episode).
      int shown = 0;
      for (int k = 0; k < main.trials; ++k) {
        if (main.trial_outcomes[static_cast<size_t>(k)] == RoomOutcome::kReachedGoal) {
          shown = k;
          break;
        }
      }
      PathplanRunOptions replay = options;
      replay.first_trial = shown;
      replay.run.trials = 1;
      replay.run.num_traces = 1;
      replay.run.num_threads = 1;
      replay.frame_traces = 1;
      const PathplanSummary one = RunPathplanTrials(replay, planner);
      VFA_THROW_LOGIC_UNLESS(one.trial_outcomes[0] == main.trial_outcomes[static_cast<size_t>(shown)],
                             "RunPathplan(): the replay of trial " << shown << " differs");
      WriteFileAtomically(out_dir + "/pathplan_dynamic.gif",
                          RenderAnimation(one.traces[0], options.run.room, 8.0, config.gif_frames, 15));
      results["animation_trial"] = shown;
    }
  }
  const double evaluation_seconds = Seconds(evaluation_start);
  results["timing"] = {{"training_seconds", training_seconds},
                       {"evaluation_seconds", evaluation_seconds},
                       {"threads", config.threads}};

  // V1 pictures (figure 5): robot frame and (d, alpha).
  WriteFileAtomically(out_dir + "/v1_robot_frame.png",
                      EncodePng(RenderV1RobotFrame(*v1, static_room, 5.0, 400)));
  WriteFileAtomically(out_dir + "/v1_d_alpha.png",
                      EncodePng(RenderV1DistanceAngle(*v1, static_room, 300, 360)));
  {
    const int nd = 60;
    const int na = 72;
    Eigen::MatrixXd grid(na, nd);
    const double d1 = std::max(static_room.near_range, static_room.view_range) + 0.5;
    for (int i = 0; i < na; ++i) {
      for (int j = 0; j < nd; ++j) {
        grid(i, j) = EvaluateV1(*v1, -0.5 + (d1 + 0.5) * (j + 0.5) / nd,
                                -kPi + 2.0 * kPi * (i + 0.5) / na);
      }
    }
    WriteFileAtomically(out_dir + "/v1_d_alpha.svg",
                        RenderHeatmaps("V1(d, alpha) (eq. 9-10)", {{"V1", grid}}, -0.5, d1, -180.0,
                                       180.0, "d [m] (gap)", "alpha [deg]"));
  }
  // trials.csv: mode 0 static / 1 dynamic; policy = index into results.json policy_codes;
  // outcome 1 reached-goal, 2 collision, 3 left-room, 4 step-limit; unavoidable 0/1;
  // doomed_start 0/1.
  WriteCsv(out_dir + "/trials.csv",
           {"dynamic", "policy", "trial", "outcome", "steps", "unavoidable", "doomed_start"}, rows);
  WriteJson(out_dir + "/results.json", results);
  WriteJson(out_dir + "/config.json",
            {{"config", ConfigToJson(config)}, {"load", load_dir}, {"build", BuildInfo()}});
  std::printf("training %.1f s, evaluation %.1f s (%d threads)\n", training_seconds,
              evaluation_seconds, config.threads);
  std::printf("wrote %s/results.json, config.json, trials.csv, v1.txt, PNG/GIF pictures\n",
              out_dir.c_str());
}

}  // namespace vfa::experiments::pathplan
