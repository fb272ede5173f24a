#include "common/split.h"

#include <sstream>

namespace vfa::experiments {

std::vector<std::string> SplitList(const std::string& text, char separator, bool keep_empty) {
  std::vector<std::string> parts;
  std::stringstream stream(text);
  std::string part;
  while (std::getline(stream, part, separator)) {
    if (keep_empty || !part.empty()) parts.push_back(part);
  }
  return parts;
}

}  // namespace vfa::experiments
