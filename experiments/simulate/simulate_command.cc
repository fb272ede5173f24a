#include "simulate/simulate_command.h"

#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "common/command.h"
#include "common/output.h"
#include "simulate/simulate_config.h"
#include "vfa/atomic_file.h"

namespace vfa::experiments {
namespace {

// Shortcut flags of `simulate aircraft`, applied as --set overrides after the explicit ones.
struct AircraftShortcuts {
  std::optional<std::string> controller;
  std::optional<std::string> integrator;
  std::optional<int> runs;
  std::optional<int> traces;
  std::vector<double> constant_action;  // p [kN], r [deg/step]
};

struct RoomShortcuts {
  std::optional<std::string> policy;
  std::optional<std::string> obstacles;
  std::optional<int> trials;
  std::optional<int> threads;
};

template <typename T>
void AddOverride(const char* key, const std::optional<T>& value, std::vector<std::string>* out) {
  if (!value) return;
  std::ostringstream text;
  text << key << "=" << *value;
  out->push_back(text.str());
}

// Defaults, --config, --set, shortcuts, --seed; then validation. False after --dump-config.
template <typename Config>
bool Resolve(CommonFlags flags, const std::vector<std::string>& shortcut_overrides,
             Config* config) {
  flags.overrides.insert(flags.overrides.end(), shortcut_overrides.begin(),
                         shortcut_overrides.end());
  return ResolveAndValidate(flags, config);
}

nlohmann::json OutcomesJson(const std::map<std::string, int>& outcomes) {
  nlohmann::json json = nlohmann::json::object();
  for (const auto& [name, count] : outcomes) json[name] = count;
  return json;
}

void RunSimulateAircraft(const CommonFlags& flags, const AircraftShortcuts& shortcuts) {
  std::vector<std::string> overrides;
  AddOverride("controller", shortcuts.controller, &overrides);
  AddOverride("aircraft.integrator", shortcuts.integrator, &overrides);
  AddOverride("runs", shortcuts.runs, &overrides);
  AddOverride("traces", shortcuts.traces, &overrides);
  if (!shortcuts.constant_action.empty()) {
    overrides.push_back("constant_p_kn=" + std::to_string(shortcuts.constant_action.at(0)));
    overrides.push_back("constant_r_deg=" + std::to_string(shortcuts.constant_action.at(1)));
  }
  SimulateAircraftConfig config;
  if (!Resolve(flags, overrides, &config)) return;
  const dynamics::AutolandRunOptions options = config.ToRunOptions();
  EnsureDirectory(flags.out_dir);
  const dynamics::AutolandSummary summary = dynamics::RunAutolandEpisodes(options);
  std::printf("vfa simulate aircraft: controller %s, integrator %s, %d runs, seed %llu\n",
              options.controller.c_str(), options.integrator.c_str(), options.runs,
              static_cast<unsigned long long>(options.seed));
  std::printf("%s\n", summary.BriefReport().c_str());
  const nlohmann::json results = {
      {"experiment", "simulate_aircraft"},
      {"controller", options.controller},
      {"integrator", options.integrator},
      {"runs", summary.runs},
      {"successes", summary.successes},
      {"success_rate", summary.success_rate},
      {"ci95_low", summary.wilson_lower},
      {"ci95_high", summary.wilson_upper},
      {"wilson95", {summary.wilson_lower, summary.wilson_upper}},
      {"outcomes", OutcomesJson(summary.outcomes)},
      {"steps", {{"mean", summary.mean_steps}, {"min", summary.min_steps}, {"max", summary.max_steps}}},
      {"success_steps",
       {{"mean", summary.mean_success_steps},
        {"min", summary.min_success_steps},
        {"max", summary.max_success_steps}}},
      {"seed", options.seed}};
  WriteJson(flags.out_dir + "/results.json", results);
  WriteJson(flags.out_dir + "/config.json",
            {{"config", ConfigToJson(config)}, {"build", BuildInfo()}});
  for (std::size_t k = 0; k < summary.traces.size(); ++k) {
    WriteFileAtomically(flags.out_dir + "/episode_" + std::to_string(k) + ".csv",
                        dynamics::AutolandEpisodeCsv(summary.traces[k]));
  }
  std::printf("wrote %s/results.json, config.json and %zu episode CSV files\n",
              flags.out_dir.c_str(), summary.traces.size());
}

nlohmann::json RoomModeJson(const dynamics::RoomSummary& summary) {
  return {{"policy", summary.policy},
          {"trials", summary.trials},
          {"successes", summary.successes},
          {"success_rate", summary.success_rate},
          {"ci95_low", summary.wilson_lower},
          {"ci95_high", summary.wilson_upper},
          {"outcomes", OutcomesJson(summary.outcomes)},
          {"mean_steps", summary.mean_steps},
          {"mean_success_steps", summary.mean_success_steps}};
}

void RunSimulateRoom(const CommonFlags& flags, const RoomShortcuts& shortcuts) {
  std::vector<std::string> overrides;
  AddOverride("policy", shortcuts.policy, &overrides);
  AddOverride("obstacles", shortcuts.obstacles, &overrides);
  AddOverride("trials", shortcuts.trials, &overrides);
  AddOverride("threads", shortcuts.threads, &overrides);
  SimulateRoomConfig config;
  if (!Resolve(flags, overrides, &config)) return;
  const std::unique_ptr<dynamics::RoomPolicy> policy = config.MakePolicy();
  EnsureDirectory(flags.out_dir);
  std::vector<std::string> modes;
  ObstacleModes(config.obstacles, &modes, nullptr);  // validated with the config
  nlohmann::json results = {{"experiment", "simulate_room"},
                            {"policy", policy->name()},
                            {"seed", config.seed}};
  std::vector<std::vector<double>> trial_rows;
  std::printf("vfa simulate room: policy %s, %d trials per mode, seed %llu\n",
              policy->name().c_str(), config.trials,
              static_cast<unsigned long long>(config.seed));
  for (const std::string& mode : modes) {
    dynamics::RoomRunOptions options;
    options.room = config.room.ToOptions(mode == "dynamic");
    options.trials = config.trials;
    options.seed = config.seed;
    options.num_threads = config.threads;
    options.num_traces = config.traces;
    const dynamics::RoomSummary summary = dynamics::RunRoomEpisodes(options, *policy);
    std::printf("%s obstacles: %s", mode.c_str(), summary.BriefReport().c_str());
    results[mode] = RoomModeJson(summary);
    for (int k = 0; k < summary.trials; ++k) {
      trial_rows.push_back({mode == "dynamic" ? 1.0 : 0.0, static_cast<double>(k),
                            static_cast<double>(summary.trial_outcomes[k]),
                            static_cast<double>(summary.trial_steps[k])});
    }
    for (std::size_t k = 0; k < summary.traces.size(); ++k) {
      std::vector<std::vector<double>> rows;
      const dynamics::RoomEpisode& episode = summary.traces[k];
      for (Eigen::Index t = 0; t < episode.path.cols(); ++t) {
        rows.push_back({static_cast<double>(t), episode.path(0, t), episode.path(1, t)});
      }
      WriteCsv(flags.out_dir + "/path_" + mode + "_" + std::to_string(k) + ".csv",
               {"t", "x_m", "y_m"}, rows);
    }
  }
  // Outcome codes in trials.csv: 1 reached-goal, 2 collision, 3 left-room, 4 step-limit.
  WriteCsv(flags.out_dir + "/trials.csv", {"dynamic", "trial", "outcome", "steps"}, trial_rows);
  WriteJson(flags.out_dir + "/results.json", results);
  WriteJson(flags.out_dir + "/config.json",
            {{"config", ConfigToJson(config)}, {"build", BuildInfo()}});
  std::printf("wrote %s/results.json, config.json, trials.csv and path CSV files\n",
              flags.out_dir.c_str());
}

}  // namespace

void RegisterSimulateCommand(CLI::App* app) {
  CLI::App* simulate =
      app->add_subcommand("simulate", "Run the true simulators with a named controller or policy");
  simulate->require_subcommand(1);

  CLI::App* aircraft = simulate->add_subcommand(
      "aircraft", "Autoland episodes from seeded table-1 starts (paper section 4.2)");
  auto aircraft_flags = std::make_shared<CommonFlags>();
  auto aircraft_shortcuts = std::make_shared<AircraftShortcuts>();
  AddCommonFlags(aircraft, aircraft_flags.get(), "runs/simulate");
  aircraft->add_option("--controller", aircraft_shortcuts->controller,
                       "reference, random or constant (= --set controller=...)");
  aircraft->add_option("--integrator", aircraft_shortcuts->integrator,
                       "euler or cvode (= --set aircraft.integrator=...)");
  aircraft->add_option("--runs", aircraft_shortcuts->runs, "episodes (= --set runs=...)");
  aircraft->add_option("--traces", aircraft_shortcuts->traces,
                       "episodes written as episode_K.csv (= --set traces=...)");
  aircraft->add_option("--constant-action", aircraft_shortcuts->constant_action,
                       "the constant controller's action: p_kN r_deg")
      ->expected(2);
  aircraft->callback([aircraft_flags, aircraft_shortcuts] {
    RunSimulateAircraft(*aircraft_flags, *aircraft_shortcuts);
  });

  CLI::App* room = simulate->add_subcommand(
      "room", "Path-planning trials with a baseline policy among 250 obstacles (section 4.1)");
  auto room_flags = std::make_shared<CommonFlags>();
  auto room_shortcuts = std::make_shared<RoomShortcuts>();
  AddCommonFlags(room, room_flags.get(), "runs/simulate_room");
  room->add_option("--policy", room_shortcuts->policy,
                   "exploration, straight or potential-field (= --set policy=...)");
  room->add_option("--obstacles", room_shortcuts->obstacles, "static, dynamic or both");
  room->add_option("--trials", room_shortcuts->trials, "trials per obstacle mode");
  room->add_option("--threads", room_shortcuts->threads, "worker threads");
  room->callback([room_flags, room_shortcuts] { RunSimulateRoom(*room_flags, *room_shortcuts); });
}

}  // namespace vfa::experiments
