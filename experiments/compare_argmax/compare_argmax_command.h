#pragma once

#include <CLI/CLI.hpp>

namespace vfa::experiments {

/// `vfa compare-argmax --load DIR`: the action maximisers on the aircraft with DIR's value
/// function (docs/action_selection.md).
void RegisterCompareArgmaxCommand(CLI::App* app);

}  // namespace vfa::experiments
