#pragma once

// The one-field-list config machinery (Drake's Serialize idiom): a config struct lists its fields
// once, in `template <class Archive> void Serialize(Archive* a)`, calling
// `a->Visit("name", &field, "help")`; these archives turn that list into JSON output
// (--dump-config, config.json), JSON input (--config FILE) and `--set key=value` overrides.
// Supported field types: bool, int, std::uint64_t, double, std::string.

#include <cstdint>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace vfa::experiments {

/// Writes every field into a JSON object (with the help strings into a second object).
class JsonWriter {
 public:
  template <typename T>
  void Visit(const char* name, T* value, const char* help) {
    json_[name] = *value;
    help_[name] = help;
  }
  const nlohmann::json& json() const { return json_; }
  const nlohmann::json& help() const { return help_; }

 private:
  nlohmann::json json_ = nlohmann::json::object();
  nlohmann::json help_ = nlohmann::json::object();
};

/// Reads fields present in a JSON object; a key of the object that no field claims, or a value
/// of the wrong type, is an error naming the key (std::invalid_argument).
class JsonReader {
 public:
  JsonReader(const nlohmann::json& json, std::string source);
  template <typename T>
  void Visit(const char* name, T* value, const char* /*help*/) {
    known_.insert(name);
    if (!json_.contains(name)) return;
    try {
      *value = json_.at(name).get<T>();
    } catch (const nlohmann::json::exception&) {
      throw std::invalid_argument(source_ + ": key '" + name + "' has the wrong type (" +
                                  json_.at(name).dump() + ")");
    }
  }
  /// Throws if the JSON had keys no field visited.
  void CheckNoUnknownKeys() const;

 private:
  const nlohmann::json& json_;
  std::string source_;
  std::set<std::string> known_;
};

/// Applies one "key=value" override, parsing value as the field's type.
class KeyValueSetter {
 public:
  /// @throws std::invalid_argument if the text has no '='.
  explicit KeyValueSetter(const std::string& assignment);
  void Visit(const char* name, bool* value, const char* help);
  void Visit(const char* name, int* value, const char* help);
  void Visit(const char* name, std::uint64_t* value, const char* help);
  void Visit(const char* name, double* value, const char* help);
  void Visit(const char* name, std::string* value, const char* help);
  /// Throws (naming the key and listing the valid ones) if no field had that name.
  void CheckFound() const;

 private:
  bool Matches(const char* name);
  std::string key_;
  std::string value_;
  bool found_ = false;
  std::vector<std::string> names_;
};

/// Resolves a config: defaults, then the JSON file (if any), then each --set in order.
/// @throws std::invalid_argument or std::runtime_error with a message naming the problem.
template <typename Config>
void ResolveConfig(const std::string& config_path, const std::vector<std::string>& overrides,
                   Config* config);

nlohmann::json ReadJsonFile(const std::string& path);

template <typename Config>
nlohmann::json ConfigToJson(Config config) {
  JsonWriter writer;
  config.Serialize(&writer);
  return writer.json();
}

template <typename Config>
void ResolveConfig(const std::string& config_path, const std::vector<std::string>& overrides,
                   Config* config) {
  if (!config_path.empty()) {
    const nlohmann::json json = ReadJsonFile(config_path);
    JsonReader reader(json, config_path);
    config->Serialize(&reader);
    reader.CheckNoUnknownKeys();
  }
  for (const std::string& assignment : overrides) {
    KeyValueSetter setter(assignment);
    config->Serialize(&setter);
    setter.CheckFound();
  }
}

}  // namespace vfa::experiments
