#pragma once

// Nested configs for the one-field-list archives (config_archive.h): a sub-config's fields are
// visited under "prefix.name", so `--set aircraft.mass=300000` and {"aircraft.mass": 300000} reach
// the nested field, and --dump-config lists it under that key.

#include <string>

namespace vfa::experiments {

template <class Archive>
class PrefixedArchive {
 public:
  PrefixedArchive(Archive* archive, std::string prefix)
      : archive_(archive), prefix_(std::move(prefix)) {}
  template <typename T>
  void Visit(const char* name, T* value, const char* help) {
    const std::string full = prefix_ + name;
    archive_->Visit(full.c_str(), value, help);
  }

 private:
  Archive* archive_;
  std::string prefix_;
};

/// Visits config->Serialize under "prefix." (the dot is added here).
template <class Archive, class Config>
void SerializeNested(Archive* archive, const std::string& prefix, Config* config) {
  PrefixedArchive<Archive> prefixed(archive, prefix + ".");
  config->Serialize(&prefixed);
}

}  // namespace vfa::experiments
