#pragma once

#include <string>

namespace vfa {

/// Writes `contents` to `path` atomically: the data go to a temporary file in the same directory,
/// which is flushed to disk and then renamed over `path`, so a reader (or a crash) never sees a
/// half-written file.
/// @throws std::runtime_error naming the path if the directory is missing or the write fails; the
/// previous file at `path`, if any, is then left untouched.
void WriteFileAtomically(const std::string& path, const std::string& contents);

/// Reads the whole file at `path`.
/// @throws std::runtime_error naming the path if it cannot be opened or read.
std::string ReadFile(const std::string& path);

}  // namespace vfa
