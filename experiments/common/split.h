#pragma once

// Splitting list-valued config strings ("irprop+,ceres-lm", "planner.depth=1|3").

#include <string>
#include <vector>

namespace vfa::experiments {

/// The parts of `text` between `separator`s. Empty parts are dropped unless keep_empty (for
/// callers that report them as errors).
std::vector<std::string> SplitList(const std::string& text, char separator = ',',
                                   bool keep_empty = false);

}  // namespace vfa::experiments
