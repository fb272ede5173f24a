#include "vfa/solvers/candidate_set_maximizer.h"

#include <cmath>
#include <exception>
#include <utility>

#include "vfa/assert.h"
#include "vfa/random.h"

namespace vfa::solvers {

const char* ToString(CandidateSetMaximizer::Generator generator) {
  switch (generator) {
    case CandidateSetMaximizer::Generator::kGrid: return "grid";
    case CandidateSetMaximizer::Generator::kGridPlusPrevious: return "grid+previous";
    case CandidateSetMaximizer::Generator::kRandom: return "random";
  }
  return "unknown";
}

CandidateSetMaximizer::Generator CandidateGeneratorFromString(const std::string& name) {
  for (auto g : {CandidateSetMaximizer::Generator::kGrid,
                 CandidateSetMaximizer::Generator::kGridPlusPrevious,
                 CandidateSetMaximizer::Generator::kRandom}) {
    if (name == ToString(g)) return g;
  }
  VFA_THROW_UNLESS(false, "CandidateGeneratorFromString(): unknown candidate generator '"
                              << name << "', expected grid, grid+previous or random");
  return CandidateSetMaximizer::Generator::kGrid;  // unreachable
}

Eigen::Index ArgMaxFinite(const Eigen::VectorXd& values) {
  Eigen::Index best = -1;
  for (Eigen::Index j = 0; j < values.size(); ++j) {
    if (std::isfinite(values(j)) && (best < 0 || values(j) > values(best))) best = j;
  }
  return best;
}

bool CandidateSetMaximizer::Options::IsValid(std::string* error) const {
  auto fail = [error](const std::string& why) {
    if (error != nullptr) *error = "CandidateSetMaximizer::Options: " + why;
    return false;
  };
  if (count < 1) return fail("count is " + std::to_string(count) + ", expected >= 1");
  if (generator == Generator::kGridPlusPrevious && count < 2) {
    return fail("count must be >= 2 with grid+previous (one grid point plus the previous action)");
  }
  return true;
}

CandidateSetMaximizer::CandidateSetMaximizer() : CandidateSetMaximizer(Options{}) {}

CandidateSetMaximizer::CandidateSetMaximizer(Options options) : options_(std::move(options)) {
  std::string error;
  VFA_THROW_UNLESS(options_.IsValid(&error),
                   "CandidateSetMaximizer::CandidateSetMaximizer(): " << error);
  name_ = std::string(ToString(options_.generator)) + "-" + std::to_string(options_.count);
}

std::vector<int> CandidateSetMaximizer::GridCounts(const Box& bounds, int count) {
  std::string error;
  VFA_THROW_UNLESS(bounds.IsValid(&error),
                   "CandidateSetMaximizer::GridCounts(): invalid bounds: " << error);
  VFA_THROW_UNLESS(count >= 1,
                   "CandidateSetMaximizer::GridCounts(): count is " << count << ", expected >= 1");
  const int d = bounds.dim();
  std::vector<int> free_dims;
  for (int k = 0; k < d; ++k) {
    if (bounds.upper(k) > bounds.lower(k)) free_dims.push_back(k);
  }
  std::vector<int> counts(d, 1);
  const int m = static_cast<int>(free_dims.size());
  if (m == 0) return counts;
  // Products are formed in double: count^(1/m) fits an int, but its powers may not.
  auto power = [m](double b) { return std::pow(b, m); };
  int base = 1;
  while (power(base + 1) <= count) ++base;
  double product = power(base);
  for (int k : free_dims) counts[k] = base;
  for (int k : free_dims) {
    const double grown = product / base * (base + 1);
    if (grown > count) break;
    counts[k] = base + 1;
    product = grown;
  }
  return counts;
}

Eigen::MatrixXd CandidateSetMaximizer::Candidates(const Box& bounds,
                                                  const Eigen::VectorXd* previous_action) const {
  std::string error;
  VFA_THROW_UNLESS(bounds.IsValid(&error),
                   "CandidateSetMaximizer::Candidates(): invalid bounds: " << error);
  if (previous_action != nullptr) {
    VFA_THROW_UNLESS(bounds.Contains(*previous_action),
                     "CandidateSetMaximizer::Candidates(): previous action has the wrong size or "
                     "lies outside the bounds");
  }
  const int d = bounds.dim();
  if (options_.generator == Generator::kRandom) {
    Rng rng(options_.seed);
    return UniformPoints(bounds, options_.count, &rng);
  }
  const bool with_previous = options_.generator == Generator::kGridPlusPrevious;
  const std::vector<int> counts = GridCounts(bounds, with_previous ? options_.count - 1 : options_.count);
  Eigen::Index grid_size = 1;
  for (int c : counts) grid_size *= c;
  const Eigen::Index total = grid_size + (with_previous && previous_action != nullptr ? 1 : 0);
  Eigen::MatrixXd candidates(d, total);
  // Dimension 0 varies fastest. Node i of n spans [lower, upper] with both ends included.
  std::vector<int> index(d, 0);
  for (Eigen::Index j = 0; j < grid_size; ++j) {
    for (int k = 0; k < d; ++k) {
      const double lo = bounds.lower(k), hi = bounds.upper(k);
      candidates(k, j) =
          counts[k] == 1 ? 0.5 * (lo + hi)
                         : (index[k] == counts[k] - 1 ? hi
                                                      : lo + (hi - lo) * index[k] / (counts[k] - 1));
    }
    for (int k = 0; k < d; ++k) {
      if (++index[k] < counts[k]) break;
      index[k] = 0;
    }
  }
  if (total > grid_size) candidates.col(grid_size) = *previous_action;
  return candidates;
}

ActionChoice CandidateSetMaximizer::DoMaximize(const ActionValue& q,
                                               const Eigen::VectorXd* previous_action) const {
  ActionChoice choice;
  const Eigen::MatrixXd candidates = Candidates(q.action_bounds(), previous_action);
  Eigen::VectorXd values;
  choice.evaluations = static_cast<int>(candidates.cols());
  try {
    q.Values(candidates, &values);
  } catch (const std::exception& e) {
    choice.message = name_ + ": the action value threw: " + e.what();
    return choice;
  } catch (...) {
    choice.message = name_ + ": the action value threw a non-standard exception";
    return choice;
  }
  const Eigen::Index best = ArgMaxFinite(values);
  if (best < 0) {
    choice.message = name_ + ": no candidate has a finite value (" +
                     std::to_string(candidates.cols()) + " evaluated)";
    return choice;
  }
  choice.ok = true;
  choice.action = candidates.col(best);
  choice.value = values(best);
  choice.message = name_ + ": best of " + std::to_string(candidates.cols()) + " candidates";
  return choice;
}

}  // namespace vfa::solvers
