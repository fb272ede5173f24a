#include "demo/demo_command.h"

#include <cstdio>
#include <memory>

#include "common/command.h"
#include "demo/demo.h"

namespace vfa::experiments {

void RegisterDemoCommand(CLI::App* app) {
  CLI::App* command = app->add_subcommand(
      "demo", "Fit an RBF value function to a known smooth target (Rprop + structure adaptation)");
  auto flags = std::make_shared<CommonFlags>();
  AddCommonFlags(command, flags.get(), "runs/demo");
  command->callback([flags] {
    DemoConfig config;
    if (!ResolveAndValidate(*flags, &config)) return;
    const nlohmann::json r = RunDemo(config, flags->out_dir);
    std::printf("vfa demo: RBF fit of %s with %s (seed %llu)\n", r["target"].get<std::string>().c_str(),
                r["trainer"].get<std::string>().c_str(),
                static_cast<unsigned long long>(config.seed));
    std::printf("  held-out RMSE   %.5f -> %.5f   (best constant: %.5f)\n",
                r["test_rmse_initial"].get<double>(), r["test_rmse_final"].get<double>(),
                r["test_rmse_of_best_constant"].get<double>());
    std::printf("  training RMSE   %.5f -> %.5f   in %d epochs, %d rounds, %.2f s (%s)\n",
                r["train_rmse_initial"].get<double>(), r["train_rmse_final"].get<double>(),
                r["epochs"].get<int>(), r["rounds"].get<int>(), r["seconds"].get<double>(),
                r["termination"].get<std::string>().c_str());
    std::printf("  neurons         %d -> %d   (merged %d, pruned %d, inserted %d)\n",
                r["neurons_initial"].get<int>(), r["neurons_final"].get<int>(),
                r["merged"].get<int>(), r["pruned"].get<int>(), r["inserted"].get<int>());
    std::printf("  wrote %s/{results.json,config.json,model.rbf,training_curve.csv,"
                "training_curve.svg,fit_slice.svg}\n",
                flags->out_dir.c_str());
  });
}

}  // namespace vfa::experiments
