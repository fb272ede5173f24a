#pragma once

// `vfa autoland`: the paper's method end to end on the aircraft (section 4.2, docs/autoland.md):
// (1) forward exploration and learned P+ / P-, (2) backward exploration from table 1 target
// states with P-, (3) the RBF value function fitted to V = gamma^k, (4) the greedy policy
// a = argmax V(P+(z, a)), (5) evaluation on the true simulator from seeded table 1 starts.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "autoland/autoland_config.h"

namespace vfa::experiments {

/// Runs the pipeline (or, with a non-empty `load_dir`, only stage 5 with the value function and
/// projections saved there), writes every output into `out_dir` and returns results.json's
/// content. Progress goes to stderr. @throws std::invalid_argument on an invalid config,
/// std::runtime_error on file problems.
nlohmann::json RunAutoland(const AutolandConfig& config, const std::string& out_dir,
                           const std::string& load_dir);

/// The summary the command prints.
std::string AutolandSummaryText(const nlohmann::json& results);

/// The files a run with `config` wrote into its output directory, by name, in the order the
/// command prints them: `results` is what RunAutoland returned (its PNG figures are the ones
/// gnuplot rendered), and `loaded` says it ran with --load (no patterns, no judging flights).
std::vector<std::string> AutolandOutputFiles(const AutolandConfig& config,
                                             const nlohmann::json& results, bool loaded);

/// The config saved in `dir`/config.json by an earlier run (for --load).
/// @throws std::runtime_error if it is missing or has no "config" object.
nlohmann::json SavedAutolandConfig(const std::string& dir);

}  // namespace vfa::experiments
