#pragma once

#include <cstdint>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "vfa/dynamics/aircraft_controllers.h"
#include "vfa/dynamics/aircraft_dynamics.h"
#include "vfa/dynamics/autoland.h"
#include "vfa/dynamics.h"

namespace vfa::dynamics {

/// One autoland episode.
struct AutolandEpisode {
  AutolandOutcome outcome = AutolandOutcome::kInFlight;
  int steps = 0;                 ///< Steps taken.
  Eigen::VectorXd start_state;   ///< SI units.
  Eigen::VectorXd final_state;   ///< SI units (NaN entries after kNonFinite / kStepFailed).
  std::string message;           ///< The integrator's message on kStepFailed.
  /// Only when traced: states 5 x (steps + 1) and actions 2 x steps, one per column, SI units;
  /// column t of actions is the action applied at state column t.
  Eigen::MatrixXd states;
  Eigen::MatrixXd actions;
};

/// Flies one episode from `start` with `controller` (Reset first) until Classify ends it.
/// @throws std::invalid_argument on null pointers or a start of the wrong size.
AutolandEpisode RunAutolandEpisode(const Dynamics& dynamics, const AutolandTask& task,
                                   AircraftController* controller, CRef start,
                                   std::mt19937_64* rng, bool record_trace);

/// What `vfa simulate aircraft` runs.
struct AutolandRunOptions {
  std::string controller = "reference";  ///< "reference" | "random" | "constant".
  std::string integrator = "euler";      ///< "euler" | "cvode" (overrides dynamics.integrator).
  int runs = 1000;                       ///< Episodes.
  std::uint64_t seed = 1;                ///< Episode k uses std::seed_seq{seed, k}: reproducible.
  int num_traces = 3;                    ///< Episodes 0..num_traces-1 keep per-step traces.
  /// The constant controller's action in PAPER units: p [kN], r [degrees per step].
  Eigen::VectorXd constant_action_paper = Eigen::VectorXd::Zero(2);
  ReferenceController::Options reference;  ///< The reference controller's tuning.
  AircraftDynamics::Options dynamics;    ///< Model and integrator options.
  AutolandTask::Options task;            ///< Regions, state box, step limit.

  bool IsValid(std::string* error) const;
};

/// The result of RunAutolandEpisodes.
struct AutolandSummary {
  int runs = 0;
  int successes = 0;
  double success_rate = -1.0;    ///< successes / runs.
  double wilson_lower = -1.0;    ///< 95% Wilson score interval of the success rate.
  double wilson_upper = -1.0;
  /// Episodes per ending, keyed by ToString(AutolandOutcome); every ending is present.
  std::map<std::string, int> outcomes;
  double mean_steps = -1.0;      ///< Over all episodes.
  int min_steps = -1;
  int max_steps = -1;
  double mean_success_steps = -1.0;  ///< Over landed episodes (-1 if none).
  int min_success_steps = -1;
  int max_success_steps = -1;
  std::vector<AutolandEpisode> traces;  ///< The first num_traces episodes, traced.

  /// Multi-line human-readable report (rate with interval, outcomes, steps).
  std::string BriefReport() const;
};

/// Runs options.runs episodes from table-1 starts with the named controller and integrator:
/// the single call behind `vfa simulate aircraft`. Deterministic given the options.
/// @throws std::invalid_argument unless options.IsValid().
AutolandSummary RunAutolandEpisodes(const AutolandRunOptions& options);

/// One episode's trace as CSV with a header row: t, then the state in paper units
/// (d_x_km, d_h_km, alpha_deg, v_x_kmh, v_h_kmh), then the action applied at that step
/// (p_kn, r_deg); the last row (the final state) has empty action fields.
/// @throws std::invalid_argument if the episode was not traced.
std::string AutolandEpisodeCsv(const AutolandEpisode& episode);

}  // namespace vfa::dynamics
