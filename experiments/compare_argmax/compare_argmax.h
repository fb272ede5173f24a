#pragma once

// `vfa compare-argmax`: the action maximisers of eq. 3 head to head on the aircraft with a
// trained value function (the solvers issue's last comparison, docs/action_selection.md). Every
// maximiser decides on the same seeded sample of states; each decision is compared with a
// reference (the best of a fine grid and of every maximiser on that state).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "vfa/dynamics.h"
#include "vfa/rbf_network.h"

namespace vfa::experiments {

struct CompareArgmaxConfig {
  /// MakeActionMaximizer names. A part with '=' but no ':' continues the previous name, so
  /// "nlopt:LN_BOBYQA,starts=1" stays one entry.
  std::string maximizers =
      "grid-40,grid+previous-40,random-40,grid-100,nlopt:LN_BOBYQA,nlopt:LN_BOBYQA,starts=1,"
      "nlopt:LN_COBYLA,nlopt:LN_SBPLX,nlopt:GN_DIRECT_L,nlopt:GN_DIRECT_L,polish=none,"
      "nlopt:LD_SLSQP,nlopt:LD_MMA";
  std::string reference = "grid-10000";  ///< 100 x 100 over <thrust, pitch rate>.
  std::string projection = "auto";       ///< auto (the DIR's), learned or true.
  int pattern_states = 200;
  int episode_states = 200;
  int start_states = 50;
  double tolerance = 1e-4;
  int repeats = 1;
  std::uint64_t seed = 1;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("maximizers", &maximizers,
             "comma-separated MakeActionMaximizer names (a ',key=value' part stays with its name)");
    a->Visit("reference", &reference,
             "the fine maximiser of the reference value (the reference is the best of it and of "
             "every maximiser on each state)");
    a->Visit("projection", &projection,
             "P+ of q(a) = V(P+(z, a)): auto (the DIR's config: p_plus.txt, or the true model "
             "if it says projection=true), learned (DIR/p_plus.txt) or true (the simulator)");
    a->Visit("pattern_states", &pattern_states,
             "decision states drawn from DIR/patterns.csv (airborne backward-exploration "
             "patterns, failure patterns excluded)");
    a->Visit("episode_states", &episode_states,
             "decision states drawn from the greedy episodes DIR/episode_*.csv (with the "
             "episode's previous action for grid+previous)");
    a->Visit("start_states", &start_states,
             "table 1 start states (the task's start region), seeded by `seed`");
    a->Visit("tolerance", &tolerance,
             "a decision counts as reaching the reference if its value is within this of it");
    a->Visit("repeats", &repeats, "timed repetitions of each decision (the time is their mean)");
    a->Visit("seed", &seed, "seed of the state sample");
  }
  bool IsValid(std::string* error) const;
  std::vector<std::string> MaximizerList() const;
};

/// One state to decide in, with the action of the decision before it when known.
struct DecisionState {
  Eigen::VectorXd state;                          ///< SI, as vfa::dynamics' aircraft state.
  std::optional<Eigen::VectorXd> previous_action; ///< SI; for grid+previous.
  std::string source;                             ///< patterns, episodes or starts.
};

/// The seeded sample the config asks for from an autoland output DIR: up to pattern_states
/// airborne patterns (steps >= 0, d_h > 0) of DIR/patterns.csv, up to episode_states
/// airborne non-final states of DIR/episode_K.csv (K = 0, 1, ... while the file exists;
/// paper units converted to SI), and start_states starts from the saved config's task
/// (EvaluationStarts with `seed`). A source with fewer states gives all of them; a missing
/// patterns.csv or episode file gives none (the results record the counts).
/// @throws std::runtime_error on a malformed file or a missing DIR/config.json.
std::vector<DecisionState> SampleDecisionStates(const CompareArgmaxConfig& config,
                                                const std::string& load_dir);

/// Runs the reference and every maximiser on every state with q(a) = V(P+(z, a)) for `model`
/// and `value_function` (one thread, decisions interleaved so that load drifts hit every
/// maximiser alike) and returns results.json's "maximizers" table plus per-decision rows.
/// A maximiser whose options q cannot meet (an LD_ algorithm without an exact gradient) is
/// reported as skipped with the reason. @throws std::invalid_argument on an invalid config,
/// an empty state list or mismatched sizes.
nlohmann::json CompareMaximizers(const CompareArgmaxConfig& config, const Dynamics& model,
                                 const RbfNetwork& value_function,
                                 const std::vector<DecisionState>& states);

/// Loads DIR's value function and P+, samples the states, compares, and writes
/// OUT/{config.json, results.json, comparison.csv, decisions.csv} atomically.
/// @throws std::invalid_argument on an invalid config, std::runtime_error on file problems.
nlohmann::json RunCompareArgmax(const CompareArgmaxConfig& config, const std::string& load_dir,
                                const std::string& out_dir);

}  // namespace vfa::experiments
