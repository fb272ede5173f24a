#pragma once

#include <CLI/CLI.hpp>

namespace vfa::experiments {

/// `vfa compare-fitters`: Rprop variants vs Ceres LM / dogleg on identical data and start.
void RegisterCompareFittersCommand(CLI::App* app);

}  // namespace vfa::experiments
