#include "autoland/autoland_command.h"

#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "autoland/autoland.h"
#include "common/command.h"

namespace vfa::experiments {

void RegisterAutolandCommand(CLI::App* app) {
  CLI::App* command = app->add_subcommand(
      "autoland", "The method end to end on the aircraft (section 4.2): learned P+/P-, backward "
                  "exploration, RBF value function, greedy policy, evaluation");
  auto flags = std::make_shared<CommonFlags>();
  auto runs = std::make_shared<std::optional<int>>();
  auto load = std::make_shared<std::string>();
  AddCommonFlags(command, flags.get(), "runs/autoland");
  command->add_option("--runs", *runs, "evaluation episodes (same as --set runs=N)");
  command->add_option("--load", *load,
                      "evaluate the value function and projections saved in DIR by an earlier "
                      "run (its config.json is the base config) without retraining");
  command->callback([flags, runs, load] {
    AutolandConfig config;
    if (!load->empty()) {
      const nlohmann::json saved = SavedAutolandConfig(*load);  // JsonReader keeps a reference.
      JsonReader reader(saved, *load + "/config.json");
      config.Serialize(&reader);
      reader.CheckNoUnknownKeys();
    }
    CommonFlags resolved = *flags;
    if (*runs) resolved.overrides.push_back("runs=" + std::to_string(**runs));
    if (!ResolveAndValidate(resolved, &config)) return;
    const nlohmann::json results = RunAutoland(config, flags->out_dir, *load);
    std::printf("%s", AutolandSummaryText(results).c_str());
    if (config.method == "q-learning") {
      std::printf("wrote %s/{config.json,results.json,episodes.csv,learning.csv,trajectories.svg}\n",
                  flags->out_dir.c_str());
      return;
    }
    std::string files;
    for (const std::string& file : AutolandOutputFiles(config, results, !load->empty())) {
      files += (files.empty() ? "" : ",") + file;
    }
    std::printf("wrote %s/{%s}\n", flags->out_dir.c_str(), files.c_str());
  });
}

}  // namespace vfa::experiments
