#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "vfa/action_maximizer.h"
#include "vfa/types.h"

namespace vfa::solvers {

/// The paper's decision rule (eq. 3 with "40 heuristically generated actions", section 4.1):
/// generate a fixed set of candidate actions inside q.action_bounds(), evaluate them all as ONE
/// batch (ActionValue::Values) and return the best. Ties go to the first candidate in generation
/// order, so a decision is deterministic. The generators are documented in
/// docs/action_selection.md.
class CandidateSetMaximizer final : public ActionMaximizer {
 public:
  /// How the candidates are generated (the paper does not say; a named choice).
  enum class Generator {
    /// An even grid over the bounds, endpoints included (bang-bang actions are candidates).
    /// The `count` budget is split into per-dimension counts as equal as possible (differing by
    /// at most one, earlier dimensions getting the larger counts) with the largest product
    /// <= count; dimensions whose bounds are a single value get one point. count = 40 gives
    /// 40 points in 1-D (the paper's 40 headings), 6 x 6 = 36 in 2-D, 4 x 3 x 3 = 36 in 3-D.
    /// A dimension with one point takes the midpoint of its bounds.
    kGrid,
    /// The grid of count - 1 points, plus the previous decision's action when one is given
    /// (so a smooth controller can keep its action between grid nodes). Without a previous
    /// action it is the grid of count - 1 points.
    kGridPlusPrevious,
    /// `count` points uniform in the bounds from Rng(seed): the same set at every decision (a
    /// fixed random design without the grid's axis alignment; deterministic and thread-safe).
    kRandom,
  };

  struct Options {
    Generator generator = Generator::kGrid;
    /// Candidates per decision: 40, the paper's number (section 4.1).
    int count = 40;
    /// Seed of the kRandom design (unused by the grids).
    std::uint64_t seed = 1;

    /// False (with the reason in *error, if non-null) if count < 1, or count < 2 with
    /// kGridPlusPrevious (it needs one grid point besides the previous action).
    bool IsValid(std::string* error) const;
  };

  /// @throws std::invalid_argument if the options are invalid (the message names the method).
  CandidateSetMaximizer();  ///< Default options.
  explicit CandidateSetMaximizer(Options options);

  const Options& options() const { return options_; }
  /// E.g. "grid-40", "grid+previous-40", "random-40" (the factory's spelling, make_action_maximizer.h).
  std::string_view name() const override { return name_; }

  /// The candidates of one decision (bounds.dim() x k, one action per column, k <= count), in
  /// evaluation order. @throws std::invalid_argument if the bounds are invalid or
  /// previous_action (may be null) has the wrong size or lies outside them.
  Eigen::MatrixXd Candidates(const Box& bounds, const Eigen::VectorXd* previous_action) const;

  /// Per-dimension grid counts for `count` points over `bounds` (see Generator::kGrid).
  static std::vector<int> GridCounts(const Box& bounds, int count);

 private:
  ActionChoice DoMaximize(const ActionValue& q,
                          const Eigen::VectorXd* previous_action) const override;

  Options options_;
  std::string name_;
};

/// "grid", "grid+previous", "random".
const char* ToString(CandidateSetMaximizer::Generator generator);
/// Parses ToString's names. @throws std::invalid_argument otherwise, listing the valid names.
CandidateSetMaximizer::Generator CandidateGeneratorFromString(const std::string& name);

/// The index of the largest finite entry of `values` (the first on ties), or -1 if none is finite.
Eigen::Index ArgMaxFinite(const Eigen::VectorXd& values);

}  // namespace vfa::solvers
