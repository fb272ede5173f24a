#pragma once

// The flags every experiment command shares (--config, --set, --seed, --out, --dump-config) and
// the resolve / validate / dump steps around them.

#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "common/config_archive.h"

namespace vfa::experiments {

struct CommonFlags {
  std::string config_path;
  std::vector<std::string> overrides;
  std::optional<std::uint64_t> seed;
  std::string out_dir;
  bool dump_config = false;
};

/// Adds the shared flags to a subcommand; `default_out` is the --out default.
inline void AddCommonFlags(CLI::App* command, CommonFlags* flags, const std::string& default_out) {
  flags->out_dir = default_out;
  command->add_option("--config", flags->config_path, "JSON config file (keys as --dump-config)")
      ->check(CLI::ExistingFile);
  command->add_option("--set", flags->overrides, "override one config key: key=value (repeatable)");
  command->add_option("--seed", flags->seed, "seed (same as --set seed=S)");
  command->add_option("--out", flags->out_dir, "output directory (created if missing)");
  command->add_flag("--dump-config", flags->dump_config, "print the resolved config and exit");
}

/// Resolves the config from the flags and validates it. Returns false (after printing the
/// config) when --dump-config was given; throws std::invalid_argument on a bad config.
template <typename Config>
bool ResolveAndValidate(const CommonFlags& flags, Config* config) {
  ResolveConfig(flags.config_path, flags.overrides, config);
  if (flags.seed) config->seed = *flags.seed;
  std::string error;
  if (!config->IsValid(&error)) throw std::invalid_argument("invalid config: " + error);
  if (flags.dump_config) {
    std::cout << ConfigToJson(*config).dump(2) << std::endl;
    return false;
  }
  return true;
}

}  // namespace vfa::experiments
