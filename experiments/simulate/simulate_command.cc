#include "simulate/simulate_command.h"

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "common/output.h"
#include "vfa/atomic_file.h"
#include "vfa/dynamics/autoland_episodes.h"

namespace vfa::experiments {
namespace {

struct SimulateFlags {
  dynamics::AutolandRunOptions options;
  std::vector<double> constant_action;  // p [kN], r [deg/step]
  std::string out_dir = "runs/simulate";
};

void RunSimulate(const SimulateFlags& flags) {
  dynamics::AutolandRunOptions options = flags.options;
  if (!flags.constant_action.empty()) {
    if (flags.constant_action.size() != 2) {
      throw std::invalid_argument("--constant-action takes two numbers: p_kN r_deg");
    }
    options.constant_action_paper = Eigen::Vector2d(flags.constant_action[0], flags.constant_action[1]);
  }
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("simulate aircraft: " + error);
  EnsureDirectory(flags.out_dir);
  const dynamics::AutolandSummary summary = dynamics::RunAutolandEpisodes(options);
  std::printf("vfa simulate aircraft: controller %s, integrator %s, %d runs, seed %llu\n",
              options.controller.c_str(), options.integrator.c_str(), options.runs,
              static_cast<unsigned long long>(options.seed));
  std::printf("%s\n", summary.BriefReport().c_str());
  nlohmann::json outcomes = nlohmann::json::object();
  for (const auto& [name, count] : summary.outcomes) outcomes[name] = count;
  const nlohmann::json results = {
      {"experiment", "simulate_aircraft"},
      {"controller", options.controller},
      {"integrator", options.integrator},
      {"runs", summary.runs},
      {"successes", summary.successes},
      {"success_rate", summary.success_rate},
      {"wilson95", {summary.wilson_lower, summary.wilson_upper}},
      {"outcomes", outcomes},
      {"steps", {{"mean", summary.mean_steps}, {"min", summary.min_steps}, {"max", summary.max_steps}}},
      {"success_steps",
       {{"mean", summary.mean_success_steps},
        {"min", summary.min_success_steps},
        {"max", summary.max_success_steps}}},
      {"seed", options.seed}};
  WriteJson(flags.out_dir + "/results.json", results);
  WriteJson(flags.out_dir + "/config.json",
            {{"config",
              {{"controller", options.controller},
               {"integrator", options.integrator},
               {"runs", options.runs},
               {"seed", options.seed},
               {"traces", options.num_traces},
               {"constant_action_kN_deg",
                {options.constant_action_paper(0), options.constant_action_paper(1)}}}},
             {"build", BuildInfo()}});
  for (std::size_t k = 0; k < summary.traces.size(); ++k) {
    WriteFileAtomically(flags.out_dir + "/episode_" + std::to_string(k) + ".csv",
                        dynamics::AutolandEpisodeCsv(summary.traces[k]));
  }
  std::printf("wrote %s/results.json, config.json and %zu episode CSV files\n",
              flags.out_dir.c_str(), summary.traces.size());
}

}  // namespace

void RegisterSimulateCommand(CLI::App* app) {
  CLI::App* simulate = app->add_subcommand("simulate", "Fly the true simulator with a named controller");
  simulate->require_subcommand(1);
  CLI::App* aircraft = simulate->add_subcommand(
      "aircraft", "Autoland episodes from seeded table-1 starts (paper section 4.2)");
  auto flags = std::make_shared<SimulateFlags>();
  aircraft->add_option("--controller", flags->options.controller, "reference, random or constant")
      ->capture_default_str();
  aircraft->add_option("--integrator", flags->options.integrator, "euler or cvode")
      ->capture_default_str();
  aircraft->add_option("--runs", flags->options.runs, "episodes")->capture_default_str();
  aircraft->add_option("--seed", flags->options.seed, "seed of the start states and controllers")
      ->capture_default_str();
  aircraft->add_option("--traces", flags->options.num_traces, "episodes written as episode_K.csv")
      ->capture_default_str();
  aircraft->add_option("--constant-action", flags->constant_action,
                       "the constant controller's action: p_kN r_deg")
      ->expected(2);
  aircraft->add_option("--out", flags->out_dir, "output directory")->capture_default_str();
  aircraft->callback([flags] { RunSimulate(*flags); });
}

}  // namespace vfa::experiments
