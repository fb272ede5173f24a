#pragma once

// Config validity checks that reuse the code that builds the thing: IsValid runs the builder and
// reports its exception, so the checks and the messages cannot drift from what the build
// enforces.

#include <exception>
#include <string>

namespace vfa::experiments {

/// Runs `make` and turns its exception into an IsValid answer: false with the exception's
/// message in *error (if non-null), true if it returns.
template <typename F>
bool Validates(F make, std::string* error) {
  try {
    make();
    return true;
  } catch (const std::exception& e) {
    if (error != nullptr) *error = e.what();
    return false;
  }
}

}  // namespace vfa::experiments
