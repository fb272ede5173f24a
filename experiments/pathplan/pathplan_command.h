#pragma once

#include <CLI/CLI.hpp>

namespace vfa::experiments {

/// `vfa pathplan [--obstacles static|dynamic|both] [--trials N] [--seed S] [--threads T]
/// [--config FILE] [--set key=value ...] [--out DIR] [--load DIR] [--dump-config]`
/// (docs/pathplan.md).
void RegisterPathplanCommand(CLI::App* app);

}  // namespace vfa::experiments
