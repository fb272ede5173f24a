#include "vfa/transition_dataset.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "text_format.h"
#include "vfa/assert.h"
#include "vfa/atomic_file.h"

namespace vfa {
namespace {

constexpr char kMagic[] = "vfa-transitions";
constexpr int kVersion = 1;
constexpr long long kMaxSize = 1 << 16;  // Bounds a corrupt metadata line's allocation.

std::string HeaderRow(int state_size, int action_size) {
  std::ostringstream out;
  for (int k = 0; k < state_size; ++k) out << (k ? "," : "") << 'z' << k;
  for (int k = 0; k < action_size; ++k) out << ",a" << k;
  for (int k = 0; k < state_size; ++k) out << ",next_z" << k;
  return out.str();
}

[[noreturn]] void Fail(const std::string& source, int line, const std::string& problem) {
  throw std::runtime_error(source + ": line " + std::to_string(line) + ": " + problem);
}

}  // namespace

TransitionDataset::TransitionDataset(int state_size, int action_size, double time_step,
                                     Box action_bounds)
    : state_size_(state_size),
      action_size_(action_size),
      time_step_(time_step),
      action_bounds_(std::move(action_bounds)) {
  VFA_THROW_UNLESS(state_size >= 1 && action_size >= 1,
                   "TransitionDataset::TransitionDataset(): sizes must be >= 1");
  VFA_THROW_UNLESS(std::isfinite(time_step) && time_step > 0,
                   "TransitionDataset::TransitionDataset(): time_step must be finite and > 0");
  std::string error;
  VFA_THROW_UNLESS(action_bounds_.IsValid(&error) && action_bounds_.dim() == action_size,
                   "TransitionDataset::TransitionDataset(): action bounds must be a valid box of "
                   "dimension " << action_size << (error.empty() ? "" : ": ") << error);
  states_.resize(state_size_, 0);
  actions_.resize(action_size_, 0);
  next_states_.resize(state_size_, 0);
}

void TransitionDataset::Reserve(int count) {
  if (count <= states_.cols()) return;
  states_.conservativeResize(Eigen::NoChange, count);
  actions_.conservativeResize(Eigen::NoChange, count);
  next_states_.conservativeResize(Eigen::NoChange, count);
}

void TransitionDataset::Add(CRef state, CRef action, CRef next_state) {
  VFA_THROW_UNLESS(state.size() == state_size_ && next_state.size() == state_size_ &&
                       action.size() == action_size_,
                   "TransitionDataset::Add(): sizes " << state.size() << ", " << action.size()
                                                      << ", " << next_state.size()
                                                      << ", expected " << state_size_ << ", "
                                                      << action_size_ << ", " << state_size_);
  VFA_THROW_UNLESS(state.allFinite() && action.allFinite() && next_state.allFinite(),
                   "TransitionDataset::Add(): the transition is not finite");
  if (size_ == states_.cols()) Reserve(std::max(16, 2 * size_));
  states_.col(size_) = state;
  actions_.col(size_) = action;
  next_states_.col(size_) = next_state;
  ++size_;
}

TransitionDataset TransitionDataset::Subset(const std::vector<int>& indices) const {
  TransitionDataset subset(state_size_, action_size_, time_step_, action_bounds_);
  subset.Reserve(static_cast<int>(indices.size()));
  for (int i : indices) {
    VFA_THROW_UNLESS(i >= 0 && i < size_, "TransitionDataset::Subset(): index "
                                              << i << " is out of range [0, " << size_ << ")");
    subset.Add(states_.col(i), actions_.col(i), next_states_.col(i));
  }
  return subset;
}

std::string TransitionDataset::ToCsv() const {
  std::ostringstream out;
  out << "# " << kMagic << ' ' << kVersion << " state_size " << state_size_ << " action_size "
      << action_size_ << " time_step " << internal::FormatDouble(time_step_) << " action_lower";
  for (int k = 0; k < action_size_; ++k) out << ' ' << internal::FormatDouble(action_bounds_.lower(k));
  out << " action_upper";
  for (int k = 0; k < action_size_; ++k) out << ' ' << internal::FormatDouble(action_bounds_.upper(k));
  out << '\n' << HeaderRow(state_size_, action_size_) << '\n';
  for (int i = 0; i < size_; ++i) {
    for (int k = 0; k < state_size_; ++k) out << (k ? "," : "") << internal::FormatDouble(states_(k, i));
    for (int k = 0; k < action_size_; ++k) out << ',' << internal::FormatDouble(actions_(k, i));
    for (int k = 0; k < state_size_; ++k) out << ',' << internal::FormatDouble(next_states_(k, i));
    out << '\n';
  }
  return out.str();
}

TransitionDataset TransitionDataset::FromCsv(const std::string& text, const std::string& source) {
  std::istringstream in(text);
  std::string line;
  int line_number = 1;
  if (!std::getline(in, line)) Fail(source, 1, "the file is empty");
  const std::vector<std::string_view> meta = internal::SplitWords(line);
  // "#", magic, version, "state_size", S, "action_size", A, "time_step", H, "action_lower", ...
  if (meta.size() < 3 || meta[0] != "#" || meta[1] != kMagic) {
    Fail(source, 1, "not a vfa transition file (expected '# vfa-transitions 1 ...')");
  }
  long long version = 0, state_size = 0, action_size = 0;
  if (!internal::ParseInt(meta[2], &version) || version != kVersion) {
    Fail(source, 1, "format version '" + std::string(meta[2]) +
                        "' is not supported (this build reads version 1)");
  }
  if (meta.size() < 9 || meta[3] != "state_size" || !internal::ParseInt(meta[4], &state_size) ||
      meta[5] != "action_size" || !internal::ParseInt(meta[6], &action_size) ||
      meta[7] != "time_step" || state_size < 1 || state_size > kMaxSize || action_size < 1 ||
      action_size > kMaxSize) {
    Fail(source, 1, "malformed metadata (state_size, action_size, time_step)");
  }
  const std::size_t a = static_cast<std::size_t>(action_size);
  double time_step = 0;
  if (meta.size() != 11 + 2 * a || !internal::ParseDouble(meta[8], &time_step) ||
      meta[9] != "action_lower" || meta[10 + a] != "action_upper") {
    Fail(source, 1, "malformed metadata (time_step, action_lower, action_upper)");
  }
  Box bounds{Eigen::VectorXd(action_size), Eigen::VectorXd(action_size)};
  for (std::size_t k = 0; k < a; ++k) {
    if (!internal::ParseDouble(meta[10 + k], &bounds.lower(k)) ||
        !internal::ParseDouble(meta[11 + a + k], &bounds.upper(k))) {
      Fail(source, 1, "malformed action bounds");
    }
  }
  std::optional<TransitionDataset> data;
  try {
    data.emplace(static_cast<int>(state_size), static_cast<int>(action_size), time_step, bounds);
  } catch (const std::invalid_argument& e) {
    Fail(source, 1, e.what());
  }
  ++line_number;
  if (!std::getline(in, line)) Fail(source, line_number, "the header row is missing");
  if (line != HeaderRow(data->state_size(), data->action_size())) {
    Fail(source, line_number, "the header row does not match the metadata (expected '" +
                                  HeaderRow(data->state_size(), data->action_size()) + "')");
  }
  const int fields = 2 * data->state_size() + data->action_size();
  Eigen::VectorXd row(fields);
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty()) Fail(source, line_number, "empty line");
    int field = 0;
    std::size_t begin = 0;
    while (true) {
      const std::size_t end = std::min(line.find(',', begin), line.size());
      if (field >= fields) Fail(source, line_number, "more than " + std::to_string(fields) + " fields");
      const std::string_view token(line.data() + begin, end - begin);
      if (!internal::ParseDouble(token, &row(field))) {
        Fail(source, line_number, "field " + std::to_string(field + 1) + " ('" +
                                      std::string(token.substr(0, 30)) + "') is not a number");
      }
      ++field;
      if (end == line.size()) break;
      begin = end + 1;
    }
    if (field != fields) {
      Fail(source, line_number, std::to_string(field) + " fields, expected " + std::to_string(fields));
    }
    const int s = data->state_size();
    try {
      data->Add(row.head(s), row.segment(s, data->action_size()), row.tail(s));
    } catch (const std::invalid_argument& e) {
      Fail(source, line_number, e.what());
    }
  }
  return std::move(*data);
}

void TransitionDataset::Save(const std::string& path) const {
  try {
    WriteFileAtomically(path, ToCsv());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("TransitionDataset::Save(): ") + e.what());
  }
}

TransitionDataset TransitionDataset::Load(const std::string& path) {
  try {
    return FromCsv(ReadFile(path), path);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("TransitionDataset::Load(): ") + e.what());
  }
}

}  // namespace vfa
