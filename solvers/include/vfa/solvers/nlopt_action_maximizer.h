#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "vfa/action_maximizer.h"
#include "vfa/solvers/candidate_set_maximizer.h"

namespace vfa::solvers {

/// The continuous argmax of eq. 3 with NLopt (the only NLopt user; no NLopt header here).
///
/// A decision: (1) evaluate a candidate set (CandidateSetMaximizer, one batch); (2) for a local
/// algorithm (LN_*, LD_*), run it from each of the `num_starts` best distinct finite candidates;
/// for a global one (GN_*), run it once over the whole box, started from the best candidate,
/// then polish its best action with a local run (Options::polish); (3) return the best action evaluated in any phase, so the result is never worse than the
/// candidate set's. NLopt works in normalised coordinates u in [0, 1]^m over the m action
/// dimensions whose bounds have positive width (fixed dimensions are held at their value), so
/// the tolerances mean the same for every action scale.
///
/// Undefined actions (q = kUndefined) are shown to NLopt as a finite penalty: the lowest finite
/// value seen in this decision minus max(1, spread of the values seen), so model-based methods
/// stay finite and move away. Exceptions thrown by q inside the callback are caught there,
/// stop NLopt (nlopt_force_stop) and come back as ActionChoice::message with ok = false.
///
/// Thread safety: Maximize is const and may run concurrently; each call creates its own NLopt
/// objects. NLopt's random number generator is process-wide (Debian's build has no thread-local
/// storage), so the runs of stochastic algorithms (GN_CRS2_LM, GN_ISRES, GN_ESCH,
/// GN_DIRECT_L_RAND, LN_PRAXIS) reseed it with `seed` and run under one process-wide lock:
/// deterministic per decision, but serialised across threads.
class NloptActionMaximizer final : public ActionMaximizer {
 public:
  /// What to do when a gradient-based algorithm (LD_*) meets a q with has_gradient() false.
  enum class GradientFallback {
    kFail,     ///< Maximize throws std::invalid_argument naming the algorithm.
    kInexact,  ///< Use q's ValueAndGradient anyway (e.g. finite differences through P+).
  };

  struct Options {
    /// NLopt algorithm name without the NLOPT_ prefix (SupportedAlgorithms()). BOBYQA: bounded,
    /// derivative-free, quadratic models; cheap in 1-3 dimensions.
    std::string algorithm = "LN_BOBYQA";
    /// The candidate set of phase (1): the paper's 40-action grid by default.
    CandidateSetMaximizer::Options candidates;
    /// Local runs per decision, from the best distinct finite candidates (ignored by GN_*).
    /// 3 guards against a near-tie between modes at a modest cost (docs/action_selection.md).
    int num_starts = 3;
    /// NLopt xtol_rel on u in [0, 1]^m.
    double xtol_rel = 1e-4;
    /// NLopt xtol_abs on each u_k: 1e-6 of the action range. Needed because xtol_rel alone never
    /// stops at u = 0 (an action on its lower bound).
    double xtol_abs = 1e-6;
    /// NLopt ftol_rel on q (0: off).
    double ftol_rel = 1e-10;
    /// NLopt maxeval per run (a gradient evaluation counts 1); GN_* get it for their one run.
    int max_evaluations = 200;
    /// Global algorithms only: a local run (this algorithm, or "none") from the global run's
    /// best action. DIRECT samples cell centres and never a bound itself, so without a polish a
    /// maximum on a bound is missed by about a third of the finest cell.
    std::string polish = "LN_BOBYQA";
    GradientFallback gradient_fallback = GradientFallback::kFail;
    /// For stochastic algorithms (GN_CRS2_LM, GN_ISRES, GN_DIRECT_L_RAND, GN_ESCH, LN_PRAXIS).
    std::uint64_t seed = 1;

    /// False (reason in *error) on an unknown algorithm name, num_starts < 1, a negative or
    /// non-finite tolerance, all stopping criteria off, max_evaluations < 1, or invalid
    /// candidate options, or a polish that is not none or a local algorithm.
    bool IsValid(std::string* error) const;
  };

  /// @throws std::invalid_argument if the options are invalid (the message names the method
  /// and, for an unknown algorithm, lists the supported names).
  NloptActionMaximizer();  ///< Default options.
  explicit NloptActionMaximizer(Options options);
  ~NloptActionMaximizer() override;
  NloptActionMaximizer(const NloptActionMaximizer&) = delete;
  NloptActionMaximizer& operator=(const NloptActionMaximizer&) = delete;

  const Options& options() const { return options_; }
  /// "nlopt:<algorithm>", the factory's spelling.
  std::string_view name() const override { return name_; }
  /// True if the algorithm uses gradients (LD_*).
  bool needs_gradient() const;

  /// The algorithm names accepted in Options::algorithm.
  static std::vector<std::string> SupportedAlgorithms();

 private:
  ActionChoice DoMaximize(const ActionValue& q,
                          const Eigen::VectorXd* previous_action) const override;

  Options options_;
  std::string name_;
  CandidateSetMaximizer candidates_;
  struct Impl;  // The parsed nlopt_algorithm, so no NLopt type appears here.
  std::unique_ptr<Impl> impl_;
};

const char* ToString(NloptActionMaximizer::GradientFallback fallback);  ///< "fail" | "inexact"
/// @throws std::invalid_argument on another name.
NloptActionMaximizer::GradientFallback GradientFallbackFromString(const std::string& name);

}  // namespace vfa::solvers
