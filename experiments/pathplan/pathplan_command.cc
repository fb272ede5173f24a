#include "pathplan/pathplan_command.h"

#include <memory>
#include <optional>
#include <string>

#include "common/command.h"
#include "pathplan/pathplan.h"

namespace vfa::experiments {
namespace {

struct PathplanShortcuts {
  std::optional<std::string> obstacles;
  std::optional<int> trials;
  std::optional<int> threads;
  std::string load_dir;
};

}  // namespace

void RegisterPathplanCommand(CLI::App* app) {
  CLI::App* command = app->add_subcommand(
      "pathplan",
      "Path planning among 250 obstacles (section 4.1): learn V1(d, alpha), plan with "
      "V = min over obstacles, evaluate with baselines");
  auto flags = std::make_shared<CommonFlags>();
  auto shortcuts = std::make_shared<PathplanShortcuts>();
  AddCommonFlags(command, flags.get(), "runs/pathplan");
  command->add_option("--obstacles", shortcuts->obstacles, "static, dynamic or both");
  command->add_option("--trials", shortcuts->trials, "evaluation trials per obstacle mode");
  command->add_option("--threads", shortcuts->threads, "worker threads (results do not depend on it)");
  command->add_option("--load", shortcuts->load_dir,
                      "take V1 from DIR/v1.txt (a previous --out) instead of training")
      ->check(CLI::ExistingDirectory);
  command->callback([flags, shortcuts] {
    CommonFlags resolved = *flags;
    if (shortcuts->obstacles) resolved.overrides.push_back("obstacles=" + *shortcuts->obstacles);
    if (shortcuts->trials) resolved.overrides.push_back("trials=" + std::to_string(*shortcuts->trials));
    if (shortcuts->threads) {
      resolved.overrides.push_back("threads=" + std::to_string(*shortcuts->threads));
    }
    pathplan::PathplanConfig config;
    if (!ResolveAndValidate(resolved, &config)) return;
    pathplan::RunPathplan(config, resolved.out_dir, shortcuts->load_dir);
  });
}

}  // namespace vfa::experiments
