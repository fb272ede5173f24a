#include "compare_fitters/compare_fitters_command.h"

#include <cstdio>
#include <memory>

#include "common/command.h"
#include "compare_fitters/compare_fitters.h"

namespace vfa::experiments {

void RegisterCompareFittersCommand(CLI::App* app) {
  CLI::App* command = app->add_subcommand(
      "compare-fitters",
      "Rprop variants vs Ceres LM and dogleg on identical data and initial networks");
  auto flags = std::make_shared<CommonFlags>();
  AddCommonFlags(command, flags.get(), "runs/compare-fitters");
  command->callback([flags] {
    CompareFittersConfig config;
    if (!ResolveAndValidate(*flags, &config)) return;
    const nlohmann::json r = RunCompareFitters(config, flags->out_dir);
    std::printf("vfa compare-fitters: %s, %d parameters, initial held-out RMSE %.4f, held-out "
                "target std %.4f (seed %llu)\n  %s\n",
                r["problem"].get<std::string>().c_str(), r["parameters"].get<int>(),
                r["initial_test_rmse"].get<double>(), r["test_target_std"].get<double>(),
                static_cast<unsigned long long>(config.seed),
                r["description"].get<std::string>().c_str());
    std::printf("  %-36s %10s %10s %6s %8s %8s", "fitter", "test RMSE", "train RMSE", "iter",
                "seconds", "s/iter");
    for (double level : r["rmse_levels"]) std::printf("  t(%.3g)", level);
    std::printf("\n");
    for (const auto& row : r["fitters"]) {
      auto number = [](const nlohmann::json& v) { return v.is_number() ? v.get<double>() : NAN; };
      std::printf("  %-36s %10.5f %10.5f %6d %8.2f %8.4f", row["fitter"].get<std::string>().c_str(),
                  number(row["test_rmse"]), number(row["train_rmse"]), row["iterations"].get<int>(),
                  row["seconds"].get<double>(), number(row["seconds_per_iteration"]));
      for (const auto& entry : row["seconds_to_train_rmse"]) {
        const nlohmann::json& seconds = entry["seconds"];
        if (seconds.is_null()) {
          std::printf("  %7s", "-");
        } else {
          std::printf("  %7.2f", seconds.get<double>());
        }
      }
      std::printf("\n");
    }
    std::printf("  t(x): seconds until the training RMSE first reached x ('-': never)\n");
    std::printf("  wrote %s/{results.json,config.json,comparison.csv,curves.csv,rmse_vs_time.svg}\n",
                flags->out_dir.c_str());
  });
}

}  // namespace vfa::experiments
