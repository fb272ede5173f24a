#include "common/output.h"

#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include <Eigen/Core>

#include "vfa/atomic_file.h"
#include "vfa/version.h"

namespace vfa::experiments {

void EnsureDirectory(const std::string& dir) {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) {
    throw std::runtime_error("cannot create output directory '" + dir + "': " + error.message());
  }
  if (!std::filesystem::is_directory(dir)) {
    throw std::runtime_error("output path '" + dir + "' exists and is not a directory");
  }
}

void WriteJson(const std::string& path, const nlohmann::json& json) {
  WriteFileAtomically(path, json.dump(2) + "\n");
}

void WriteCsv(const std::string& path, const std::vector<std::string>& header,
              const std::vector<std::vector<double>>& rows) {
  std::ostringstream out;
  out.precision(10);
  for (std::size_t k = 0; k < header.size(); ++k) out << (k ? "," : "") << header[k];
  out << '\n';
  for (const auto& row : rows) {
    for (std::size_t k = 0; k < row.size(); ++k) out << (k ? "," : "") << row[k];
    out << '\n';
  }
  WriteFileAtomically(path, out.str());
}

nlohmann::json BuildInfo() {
  return {{"vfa", VFA_VERSION_STRING},
          {"eigen", std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) +
                        "." + std::to_string(EIGEN_MINOR_VERSION)},
          {"compiler", __VERSION__}};
}

}  // namespace vfa::experiments
