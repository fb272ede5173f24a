#include "common/config_archive.h"

#include <climits>
#include <cmath>
#include <cstdint>

#include "vfa/atomic_file.h"

namespace vfa::experiments {

nlohmann::json ReadJsonFile(const std::string& path) {
  const std::string text = ReadFile(path);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::invalid_argument(path + ": not valid JSON: " + e.what());
  }
}

JsonReader::JsonReader(const nlohmann::json& json, std::string source)
    : json_(json), source_(std::move(source)) {
  if (!json_.is_object()) throw std::invalid_argument(source_ + ": expected a JSON object");
}

void JsonReader::CheckNoUnknownKeys() const {
  for (const auto& item : json_.items()) {
    if (known_.count(item.key()) == 0) {
      throw std::invalid_argument(source_ + ": unknown key '" + item.key() + "'");
    }
  }
}

KeyValueSetter::KeyValueSetter(const std::string& assignment) {
  const std::size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw std::invalid_argument("--set '" + assignment + "': expected key=value");
  }
  key_ = assignment.substr(0, eq);
  value_ = assignment.substr(eq + 1);
}

bool KeyValueSetter::Matches(const char* name) {
  names_.emplace_back(name);
  if (key_ != name) return false;
  found_ = true;
  return true;
}

namespace {
[[noreturn]] void BadValue(const std::string& key, const std::string& value, const char* type) {
  throw std::invalid_argument("--set " + key + "=" + value + ": expected " + type);
}
}  // namespace

void KeyValueSetter::Visit(const char* name, bool* value, const char*) {
  if (!Matches(name)) return;
  if (value_ == "true" || value_ == "1") {
    *value = true;
  } else if (value_ == "false" || value_ == "0") {
    *value = false;
  } else {
    BadValue(key_, value_, "true or false");
  }
}

void KeyValueSetter::Visit(const char* name, int* value, const char*) {
  if (!Matches(name)) return;
  std::size_t used = 0;
  try {
    const long parsed = std::stol(value_, &used);
    if (used != value_.size() || parsed < INT32_MIN || parsed > INT32_MAX) throw std::out_of_range("");
    *value = static_cast<int>(parsed);
  } catch (const std::exception&) {
    BadValue(key_, value_, "an integer");
  }
}

void KeyValueSetter::Visit(const char* name, std::uint64_t* value, const char*) {
  if (!Matches(name)) return;
  std::size_t used = 0;
  try {
    if (!value_.empty() && value_[0] == '-') throw std::out_of_range("");
    const std::uint64_t parsed = std::stoull(value_, &used);
    if (used != value_.size()) throw std::out_of_range("");
    *value = parsed;
  } catch (const std::exception&) {
    BadValue(key_, value_, "a non-negative integer");
  }
}

void KeyValueSetter::Visit(const char* name, double* value, const char*) {
  if (!Matches(name)) return;
  std::size_t used = 0;
  try {
    const double parsed = std::stod(value_, &used);
    if (used != value_.size() || !std::isfinite(parsed)) throw std::out_of_range("");
    *value = parsed;
  } catch (const std::exception&) {
    BadValue(key_, value_, "a finite number");
  }
}

void KeyValueSetter::Visit(const char* name, std::string* value, const char*) {
  if (Matches(name)) *value = value_;
}

void KeyValueSetter::CheckFound() const {
  if (found_) return;
  std::string list;
  for (const std::string& name : names_) list += (list.empty() ? "" : ", ") + name;
  throw std::invalid_argument("--set: unknown key '" + key_ + "' (keys: " + list + ")");
}

}  // namespace vfa::experiments
