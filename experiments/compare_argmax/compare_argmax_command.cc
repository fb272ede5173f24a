#include "compare_argmax/compare_argmax_command.h"

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "common/command.h"
#include "compare_argmax/compare_argmax.h"

namespace vfa::experiments {

void RegisterCompareArgmaxCommand(CLI::App* app) {
  CLI::App* command = app->add_subcommand(
      "compare-argmax",
      "Action maximisers (candidate sets, NLopt) on the aircraft with the value function and "
      "P+ of an autoland output DIR: value reached, evaluations, time per decision");
  auto flags = std::make_shared<CommonFlags>();
  auto load = std::make_shared<std::string>();
  AddCommonFlags(command, flags.get(), "runs/compare-argmax");
  command->add_option("--load", *load,
                      "an autoland output DIR (value_function.txt, config.json, p_plus.txt, "
                      "patterns.csv, episode_*.csv)");
  command->callback([flags, load] {
    CompareArgmaxConfig config;
    if (!ResolveAndValidate(*flags, &config)) return;
    if (load->empty()) throw std::invalid_argument("compare-argmax: --load DIR is required");
    const nlohmann::json r = RunCompareArgmax(config, *load, flags->out_dir);
    std::printf("vfa compare-argmax: %d decision states from %s (", r["states"].get<int>(),
                load->c_str());
    bool first = true;
    for (const auto& [source, count] : r["states_by_source"].items()) {
      std::printf("%s%s %d", first ? "" : ", ", source.c_str(), count.get<int>());
      first = false;
    }
    std::printf("), %s; reference: best of %s and every maximiser\n",
                r["model"].get<std::string>().c_str(), r["reference"].get<std::string>().c_str());
    std::printf("  %-34s %10s %10s %10s %8s %8s %10s %6s\n", "maximizer", "mean V", "shortfall",
                "max short", "within", "evals", "us/dec", "failed");
    auto number = [](const nlohmann::json& row, const char* key) {
      return row.contains(key) && row[key].is_number() ? row[key].get<double>() : NAN;
    };
    for (const auto& row : r["maximizers"]) {
      const std::string name = row["maximizer"].get<std::string>();
      if (row.contains("skipped")) {
        std::printf("  %-34s skipped: %s\n", name.c_str(), row["skipped"].get<std::string>().c_str());
        continue;
      }
      std::printf("  %-34s %10.6f %10.3g %10.3g %8.3f %8.1f %10.1f %6d\n", name.c_str(),
                  number(row, "mean_value"), number(row, "mean_shortfall"),
                  number(row, "max_shortfall"), number(row, "share_within_tolerance"),
                  number(row, "mean_evaluations"), number(row, "mean_microseconds"),
                  row["failed_decisions"].get<int>() + row["out_of_bounds"].get<int>());
    }
    std::printf("  within: share of decisions within %g of the reference; us/dec: mean wall "
                "time per decision, one thread (noisy on a shared machine)\n",
                r["tolerance"].get<double>());
    std::printf("  wrote %s/{config.json,results.json,comparison.csv,decisions.csv}\n",
                flags->out_dir.c_str());
  });
}

}  // namespace vfa::experiments
