#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "vfa/trainer.h"

namespace vfa::solvers {

/// Runs trainers one after another on the same theta, each starting where the previous one
/// stopped: e.g. a few hundred Rprop epochs, whose cheap steps get far from the start quickly,
/// then a few Levenberg-Marquardt steps, whose curvature information finishes the fit (the
/// "2 s target" of docs/fitter_comparison.md: "rprop-lm" in MakeTrainer).
///
/// A stage that ends by convergence or its iteration budget hands over to the next; a stage
/// that fails, is aborted or is stopped by a callback ends the sequence with that termination
/// (theta then holds what that stage returned). The summary concatenates the stages' records
/// (iterations numbered on through the stages, elapsed time since the sequence began, the
/// starting record of each later stage left out: it repeats the previous stage's last point),
/// sums the iterations, and has the first stage's initial and the last run stage's final cost.
/// Each stage keeps its own options (budgets, callbacks): a callback given to a stage sees that
/// stage's own records.
class SequenceTrainer final : public Trainer {
 public:
  struct Options {
    /// Run in order; at least one, none null.
    std::vector<std::shared_ptr<const Trainer>> stages;
    /// name(); empty (default): the stages' names joined by '>' (e.g. "irprop+>lm").
    std::string name;
    bool IsValid(std::string* error) const;
  };

  /// @throws std::invalid_argument if the options are invalid.
  explicit SequenceTrainer(Options options);
  const Options& options() const { return options_; }
  /// Options::name, or the stages' names joined by '>'.
  std::string_view name() const override { return name_; }

 private:
  TrainerSummary DoTrain(const LeastSquaresObjective& objective,
                         Eigen::VectorXd* theta) const override;
  Options options_;
  std::string name_;
};

}  // namespace vfa::solvers
