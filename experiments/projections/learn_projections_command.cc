#include "projections/learn_projections_command.h"

#include <cstdio>
#include <memory>
#include <optional>

#include "common/command.h"
#include "projections/learn_projections.h"

namespace vfa::experiments {

void RegisterLearnProjectionsCommand(CLI::App* app) {
  CLI::App* command = app->add_subcommand(
      "learn-projections", "Learn the forward and inverse state projections P+ and P- (section 2)");
  command->require_subcommand(1);
  CLI::App* aircraft = command->add_subcommand(
      "aircraft", "Forward exploration of the autoland aircraft, MLP P+ and P-, their errors");
  auto flags = std::make_shared<CommonFlags>();
  auto samples = std::make_shared<std::optional<int>>();
  AddCommonFlags(aircraft, flags.get(), "runs/learn_projections");
  aircraft->add_option("--samples", *samples, "training transitions (same as --set samples=N)");
  aircraft->callback([flags, samples] {
    LearnProjectionsConfig config;
    CommonFlags resolved = *flags;
    if (*samples) resolved.overrides.push_back("samples=" + std::to_string(**samples));
    if (!ResolveAndValidate(resolved, &config)) return;
    const nlohmann::json results = RunLearnProjections(config, flags->out_dir);
    std::printf("vfa learn-projections aircraft: %d training transitions, hidden %s, fitter %s, "
                "%s%d iterations, seed %llu (%.1f s)\n",
                config.samples, config.hidden.c_str(),
                results["training"]["fitter"].get<std::string>().c_str(),
                config.exact_pitch_update ? "exact pitch update, " : "", config.epochs,
                static_cast<unsigned long long>(config.seed), results["seconds"].get<double>());
    std::printf("%s", ProjectionErrorTable(results).c_str());
    std::printf("wrote %s/{p_plus.txt,p_minus.txt,results.json,config.json%s}\n",
                flags->out_dir.c_str(), config.save_data ? ",train.csv,test.csv" : "");
  });
}

}  // namespace vfa::experiments
