#pragma once

#include <CLI/CLI.hpp>

namespace vfa::experiments {

/// `vfa autoland [--config FILE] [--set key=value ...] [--runs N] [--seed S] [--out DIR]
/// [--load DIR] [--dump-config]` (docs/autoland.md).
void RegisterAutolandCommand(CLI::App* app);

}  // namespace vfa::experiments
