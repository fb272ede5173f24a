#pragma once

// `vfa learn-projections aircraft`: forward exploration of the autoland aircraft, training of the
// learned projections P+ and P- (paper section 2), and their evaluation against the true model
// (docs/learned_projections.md).

#include <cstdint>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "vfa/projection_network.h"
#include "vfa/trainer.h"

namespace vfa::experiments {

struct LearnProjectionsConfig {
  int samples = 20000;       ///< Training transitions (forward exploration).
  int test_samples = 5000;   ///< Held-out transitions, from episodes with other start states.
  std::string hidden = "48,48";  ///< Hidden layer sizes of both MLPs.
  std::string activation = "tanh";
  /// Trainer of both networks: "rprop" (the Rprop variant named by `variant`) or any
  /// solvers::MakeTrainer name, e.g. "ceres-lm" or "ceres-lm:cgnr" (docs/learned_projections.md
  /// compares them).
  std::string fitter = "rprop";
  std::string variant = "irprop+";  ///< Rprop variant when fitter is "rprop".
  /// Iterations per network: Rprop epochs or Ceres iterations. 2000 Rprop epochs: the cost
  /// still falls at 800 and every one-step error drops by 24-35% (docs/learned_projections.md).
  int epochs = 2000;
  /// Model knowledge, off by default: alpha_{i+1} = alpha_i + r_i (eq. 18) is applied exactly
  /// outside the networks (ProjectionNetwork::TrainingOptions::known_action_coupling), which
  /// then learn only the rest.
  bool exact_pitch_update = false;
  int actions_per_state = 3;
  int explore_every = 5;        ///< Explore at every 5th visited state (more episodes).
  bool record_policy_steps = false;
  double uniform_action_probability = 0.5;
  double action_noise_fraction = 0.1;
  double state_jitter = 1.0;  ///< Scales the default jitter (0.5 km, 0.2 km, 2 deg, 20, 20 km/h).
  int rollout_episodes = 200; ///< Reference episodes for drift and landing agreement.
  std::string integrator = "euler";
  bool save_data = true;      ///< Write train.csv and test.csv.
  std::uint64_t seed = 1;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("samples", &samples, "training transitions (forward exploration)");
    a->Visit("test_samples", &test_samples, "held-out transitions from other episodes");
    a->Visit("hidden", &hidden, "hidden layer sizes, comma separated");
    a->Visit("activation", &activation, "hidden activation: tanh or logistic");
    a->Visit("fitter", &fitter,
             "trainer: rprop (with variant) or a MakeTrainer name such as ceres-lm, ceres-lm:cgnr");
    a->Visit("variant", &variant, "Rprop variant when fitter=rprop: rprop+, rprop-, irprop+, irprop-");
    a->Visit("epochs", &epochs, "iterations per network (Rprop epochs or Ceres iterations)");
    a->Visit("exact_pitch_update", &exact_pitch_update,
             "apply alpha' = alpha + r (eq. 18) exactly outside the networks (model knowledge)");
    a->Visit("actions_per_state", &actions_per_state, "explored actions per visited state");
    a->Visit("explore_every", &explore_every, "explore at every k-th visited state");
    a->Visit("record_policy_steps", &record_policy_steps,
             "also record the reference controller's own steps");
    a->Visit("uniform_action_probability", &uniform_action_probability,
             "probability an explored action is uniform in the bounds (else near the policy's)");
    a->Visit("action_noise_fraction", &action_noise_fraction,
             "noise around the policy's action, fraction of each bound's width");
    a->Visit("state_jitter", &state_jitter, "scale of the state jitter of explored transitions");
    a->Visit("rollout_episodes", &rollout_episodes, "reference episodes for drift and landings");
    a->Visit("integrator", &integrator, "true model's integrator: euler or cvode");
    a->Visit("save_data", &save_data, "write train.csv and test.csv");
    a->Visit("seed", &seed, "seed of exploration, initial weights and rollout starts");
  }
  bool IsValid(std::string* error) const;
  /// The networks' training options (hidden sizes, activation, seed, exact pitch update).
  /// @pre IsValid().
  ProjectionNetwork::TrainingOptions TrainingOptions() const;
  /// The trainer the config names (`fitter`, `variant`, `epochs`), printing progress.
  std::unique_ptr<Trainer> MakeFitter() const;
};

/// Runs the experiment, writes p_plus.txt, p_minus.txt, results.json, config.json (and the data
/// sets) into out_dir, prints progress to stderr and returns the results.
nlohmann::json RunLearnProjections(const LearnProjectionsConfig& config, const std::string& out_dir);

/// The error table of a results object, as printed by the command.
std::string ProjectionErrorTable(const nlohmann::json& results);

}  // namespace vfa::experiments
