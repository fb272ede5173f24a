#include "vfa/solvers/make_action_maximizer.h"

#include <cctype>
#include <cstdint>
#include <exception>
#include <string>
#include <utility>
#include <vector>

#include "vfa/assert.h"
#include "vfa/solvers/candidate_set_maximizer.h"
#include "vfa/solvers/nlopt_action_maximizer.h"

namespace vfa::solvers {

namespace {

constexpr const char* kMethod = "MakeActionMaximizer()";

std::vector<std::string> Split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  size_t begin = 0;
  while (true) {
    const size_t end = text.find(separator, begin);
    parts.push_back(text.substr(begin, end == std::string::npos ? std::string::npos : end - begin));
    if (end == std::string::npos) return parts;
    begin = end + 1;
  }
}

// Whole-string numeric parsing: "40x" or "" is an error, not 40 or 0.
long long ParseInteger(const std::string& text, const std::string& what) {
  size_t used = 0;
  long long value = 0;
  bool ok = !text.empty() && (std::isdigit(static_cast<unsigned char>(text[0])) || text[0] == '-');
  if (ok) {
    try {
      value = std::stoll(text, &used);
    } catch (const std::exception&) {
      ok = false;
    }
  }
  VFA_THROW_UNLESS(ok && used == text.size(),
                   kMethod << ": " << what << " '" << text << "' is not an integer");
  return value;
}

int ParseInt(const std::string& text, const std::string& what) {
  const long long value = ParseInteger(text, what);
  VFA_THROW_UNLESS(value >= -2147483647LL && value <= 2147483647LL,
                   kMethod << ": " << what << " '" << text << "' is out of range");
  return static_cast<int>(value);
}

double ParseDouble(const std::string& text, const std::string& what) {
  size_t used = 0;
  double value = 0.0;
  bool ok = !text.empty();
  if (ok) {
    try {
      value = std::stod(text, &used);
    } catch (const std::exception&) {
      ok = false;
    }
  }
  VFA_THROW_UNLESS(ok && used == text.size(),
                   kMethod << ": " << what << " '" << text << "' is not a number");
  return value;
}

std::uint64_t ParseSeed(const std::string& text) {
  const long long value = ParseInteger(text, "seed");
  VFA_THROW_UNLESS(value >= 0, kMethod << ": seed '" << text << "' is negative");
  return static_cast<std::uint64_t>(value);
}

// "grid-40", "grid+previous", "candidates-16", "random-64" (no settings).
CandidateSetMaximizer::Options ParseCandidates(const std::string& spec) {
  CandidateSetMaximizer::Options options;
  std::string base = spec;
  const size_t dash = spec.rfind('-');
  if (dash != std::string::npos) {
    base = spec.substr(0, dash);
    options.count = ParseInt(spec.substr(dash + 1), "candidate count in '" + spec + "'");
  }
  if (base == "candidates") base = "grid";
  try {
    options.generator = CandidateGeneratorFromString(base);
  } catch (const std::invalid_argument&) {
    VFA_THROW_UNLESS(false, kMethod << ": unknown action maximiser '" << spec
                                    << "'; expected grid-N, grid+previous-N, random-N, "
                                       "candidates-N or nlopt:<ALGORITHM> (see "
                                       "docs/action_selection.md)");
  }
  return options;
}

std::pair<std::string, std::string> KeyValue(const std::string& setting, const std::string& name) {
  const size_t eq = setting.find('=');
  VFA_THROW_UNLESS(eq != std::string::npos && eq > 0,
                   kMethod << ": setting '" << setting << "' in '" << name
                           << "' is not of the form key=value");
  return {setting.substr(0, eq), setting.substr(eq + 1)};
}

// Options constructors report invalid values with their own method name; say which name it was.
template <class Maximizer, class Options>
std::unique_ptr<ActionMaximizer> Build(Options options, const std::string& name) {
  std::string error;
  VFA_THROW_UNLESS(options.IsValid(&error), kMethod << ": '" << name << "': " << error);
  return std::make_unique<Maximizer>(std::move(options));
}

}  // namespace

std::unique_ptr<ActionMaximizer> MakeActionMaximizer(const std::string& name) {
  const std::vector<std::string> parts = Split(name, ',');
  const std::string& head = parts[0];
  VFA_THROW_UNLESS(!head.empty(), kMethod << ": empty action maximiser name");
  const std::string nlopt_prefix = "nlopt:";
  if (head.compare(0, nlopt_prefix.size(), nlopt_prefix) == 0) {
    NloptActionMaximizer::Options options;
    options.algorithm = head.substr(nlopt_prefix.size());
    for (size_t i = 1; i < parts.size(); ++i) {
      const auto [key, value] = KeyValue(parts[i], name);
      if (key == "starts") {
        options.num_starts = ParseInt(value, "starts");
      } else if (key == "candidates") {
        options.candidates = ParseCandidates(value);
      } else if (key == "xtol_rel") {
        options.xtol_rel = ParseDouble(value, "xtol_rel");
      } else if (key == "xtol_abs") {
        options.xtol_abs = ParseDouble(value, "xtol_abs");
      } else if (key == "ftol_rel") {
        options.ftol_rel = ParseDouble(value, "ftol_rel");
      } else if (key == "max_evaluations") {
        options.max_evaluations = ParseInt(value, "max_evaluations");
      } else if (key == "gradient") {
        VFA_THROW_UNLESS(value == "fail" || value == "inexact",
                         kMethod << ": gradient '" << value << "' in '" << name
                                 << "' is not fail or inexact");
        options.gradient_fallback = GradientFallbackFromString(value);
      } else if (key == "polish") {
        options.polish = value;
      } else if (key == "seed") {
        options.seed = ParseSeed(value);
        options.candidates.seed = options.seed;
      } else {
        VFA_THROW_UNLESS(false, kMethod << ": unknown setting '" << key << "' in '" << name
                                        << "'; expected starts, candidates, xtol_rel, xtol_abs, "
                                           "ftol_rel, max_evaluations, polish, gradient or seed");
      }
    }
    return Build<NloptActionMaximizer>(std::move(options), name);
  }
  CandidateSetMaximizer::Options options = ParseCandidates(head);
  for (size_t i = 1; i < parts.size(); ++i) {
    const auto [key, value] = KeyValue(parts[i], name);
    VFA_THROW_UNLESS(key == "seed", kMethod << ": unknown setting '" << key << "' in '" << name
                                            << "'; a candidate set takes only seed");
    options.seed = ParseSeed(value);
  }
  return Build<CandidateSetMaximizer>(std::move(options), name);
}

}  // namespace vfa::solvers
