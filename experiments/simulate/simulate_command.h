#pragma once

#include <CLI/CLI.hpp>

namespace vfa::experiments {

/// Adds `vfa simulate aircraft` (the true simulator under a named controller) to the CLI.
void RegisterSimulateCommand(CLI::App* app);

}  // namespace vfa::experiments
