#pragma once

#include <CLI/CLI.hpp>

namespace vfa::experiments {

/// `vfa ablate EXPERIMENT --grid key=v1,v2 ...`: sweeps, resumes, shards and merges.
void RegisterAblateCommand(CLI::App* app);

}  // namespace vfa::experiments
