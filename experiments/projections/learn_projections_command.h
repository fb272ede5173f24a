#pragma once

#include <CLI/CLI.hpp>

namespace vfa::experiments {

/// Adds `vfa learn-projections aircraft` (forward exploration, learned P+ and P-, their errors).
void RegisterLearnProjectionsCommand(CLI::App* app);

}  // namespace vfa::experiments
