#pragma once

// Output of experiment runs: directories, atomically written JSON and CSV, summary statistics.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace vfa::experiments {

/// Creates `dir` (and its parents). @throws std::runtime_error naming the directory if it cannot
/// be created or is not a directory.
void EnsureDirectory(const std::string& dir);

/// Writes pretty-printed JSON atomically (temporary file, then rename).
void WriteJson(const std::string& path, const nlohmann::json& json);

/// Writes a CSV file atomically: a header row, then one row per entry of `rows`.
void WriteCsv(const std::string& path, const std::vector<std::string>& header,
              const std::vector<std::vector<double>>& rows);

/// Versions of vfa and its dependencies, for config.json.
nlohmann::json BuildInfo();

}  // namespace vfa::experiments
