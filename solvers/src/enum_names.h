#pragma once

#include <initializer_list>
#include <sstream>
#include <string>

#include "vfa/assert.h"

namespace vfa::solvers::internal {

// The FromString half of an enum's ToString/FromString pair: finds `name` among ToString(v) of
// `values`, or throws naming the function and listing the accepted names.
template <typename Enum>
Enum EnumFromString(const char* function, const std::string& name,
                    std::initializer_list<Enum> values) {
  std::ostringstream accepted;
  for (Enum v : values) {
    if (name == ToString(v)) return v;
    accepted << (accepted.tellp() > 0 ? ", " : "") << ToString(v);
  }
  VFA_THROW_UNLESS(false, function << "(): unknown name '" << name << "', expected one of "
                                   << accepted.str());
  return *values.begin();  // unreachable
}

}  // namespace vfa::solvers::internal
