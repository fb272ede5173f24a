#pragma once

#include <CLI/CLI.hpp>

namespace vfa::experiments {

/// Adds `vfa demo` to the CLI.
void RegisterDemoCommand(CLI::App* app);

}  // namespace vfa::experiments
