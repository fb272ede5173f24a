#include "common/patterns_csv.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "vfa/assert.h"
#include "vfa/atomic_file.h"

namespace vfa::experiments {
namespace {

constexpr int kStateSize = 5;
constexpr int kFields = kStateSize + 3;  // state, value, steps, trajectory

[[noreturn]] void Fail(const std::string& source, int line, const std::string& problem) {
  throw std::runtime_error("PatternsFromCsv(): " + source + ": line " + std::to_string(line) +
                           ": " + problem);
}

// strtod on the whole token; false if anything is left over or nothing was parsed.
bool ParseNumber(const std::string& token, double* value) {
  if (token.empty()) return false;
  errno = 0;
  char* end = nullptr;
  *value = std::strtod(token.c_str(), &end);
  return end == token.c_str() + token.size() && errno != ERANGE;
}

}  // namespace

const char* PatternsCsvHeader() {
  return "d_x_m,d_h_m,alpha_rad,v_x_mps,v_h_mps,value,steps,trajectory";
}

std::string PatternsCsv(const LabelledPatterns& p) {
  // No patterns at all (e.g. forward exploration that never landed) is a header-only file.
  VFA_THROW_UNLESS((p.states.rows() == kStateSize || p.size() == 0) && p.states.cols() == p.size() &&
                       p.steps.size() == p.size() && p.trajectory.size() == p.size(),
                   "PatternsCsv(): states are " << p.states.rows() << " x " << p.states.cols()
                                                << ", values " << p.size() << ", steps "
                                                << p.steps.size() << ", trajectory "
                                                << p.trajectory.size()
                                                << "; expected 5 x n and n each");
  std::ostringstream out;
  out.precision(17);
  out << PatternsCsvHeader() << '\n';
  for (int j = 0; j < p.size(); ++j) {
    for (int i = 0; i < kStateSize; ++i) out << p.states(i, j) << ',';
    out << p.values(j) << ',' << p.steps(j) << ',' << p.trajectory(j) << '\n';
  }
  return out.str();
}

LabelledPatterns PatternsFromCsv(const std::string& text, const std::string& source) {
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line)) Fail(source, 1, "the file is empty");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (line != PatternsCsvHeader()) {
    Fail(source, 1, "the header is '" + line.substr(0, 80) + "', expected '" +
                        PatternsCsvHeader() + "'");
  }
  std::vector<double> rows;  // kFields per pattern
  int line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) Fail(source, line_number, "empty line");
    std::vector<std::string> fields;
    std::stringstream row(line);
    std::string field;
    while (std::getline(row, field, ',')) fields.push_back(field);
    if (line.back() == ',') fields.emplace_back();
    if (static_cast<int>(fields.size()) != kFields) {
      Fail(source, line_number, std::to_string(fields.size()) + " fields, expected " +
                                    std::to_string(kFields));
    }
    for (int k = 0; k < kFields; ++k) {
      double value = 0;
      if (!ParseNumber(fields[k], &value)) {
        Fail(source, line_number, "field " + std::to_string(k + 1) + " ('" +
                                      fields[k].substr(0, 30) + "') is not a number");
      }
      if (!std::isfinite(value)) {
        Fail(source, line_number, "field " + std::to_string(k + 1) + " is " + fields[k] +
                                      ", expected a finite number");
      }
      if (k >= kStateSize + 1 && (value != std::floor(value) || std::abs(value) > 2e9)) {
        Fail(source, line_number, "field " + std::to_string(k + 1) + " ('" + fields[k] +
                                      "') is not an integer");
      }
      rows.push_back(value);
    }
  }
  const int n = static_cast<int>(rows.size() / kFields);
  LabelledPatterns p;
  p.Resize(kStateSize, n);
  for (int j = 0; j < n; ++j) {
    const double* r = rows.data() + static_cast<std::size_t>(j) * kFields;
    for (int i = 0; i < kStateSize; ++i) p.states(i, j) = r[i];
    p.values(j) = r[kStateSize];
    p.steps(j) = static_cast<int>(r[kStateSize + 1]);
    p.trajectory(j) = static_cast<int>(r[kStateSize + 2]);
  }
  return p;
}

LabelledPatterns ReadPatternsCsv(const std::string& path) {
  std::string text;
  try {
    text = ReadFile(path);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("ReadPatternsCsv(): ") + e.what());
  }
  return PatternsFromCsv(text, path);
}

Box PatternScalingBox(const Eigen::MatrixXd& points) {
  VFA_THROW_UNLESS(points.cols() > 0, "PatternScalingBox(): no points");
  const Eigen::VectorXd low = points.rowwise().minCoeff(), high = points.rowwise().maxCoeff();
  const Eigen::VectorXd pad = (0.01 * (high - low)).cwiseMax(1e-6);
  return Box(low - pad, high + pad);
}

}  // namespace vfa::experiments
