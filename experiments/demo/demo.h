#pragma once

// The foundation demo: fit an RBF value function to a known smooth target with iRprop+ and the
// paper's structure adaptation, and report what was measured (docs/demo.md).

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "vfa/rbf_fitter.h"

namespace vfa::experiments {

struct DemoConfig {
  std::string target = "bump_sine_2d";  ///< bump_sine_2d | smooth_5d
  int train_points = 2000;
  int test_points = 2000;
  std::string shape = "isotropic";      ///< isotropic | diagonal
  int neurons = 100;                    ///< neurons placed on patterns (section 3)
  double sigma = 0.1;                   ///< initial width, feature space
  std::string variant = "irprop+";
  int epochs_per_round = 200;
  int rounds = 5;
  bool adapt = true;                    ///< merge / prune / insert between rounds
  double merge_distance = 0.01;
  double prune_min_weight = 1e-4;
  double insert_rmse = 0.005;
  int insert_patience = 50;
  int max_insertions_per_round = 20;
  double insert_sigma = 0.05;
  std::uint64_t seed = 1;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("target", &target, "target function: bump_sine_2d or smooth_5d");
    a->Visit("train_points", &train_points, "training patterns, uniform in [0,1]^d");
    a->Visit("test_points", &test_points, "held-out points, uniform in [0,1]^d");
    a->Visit("shape", &shape, "neuron shape: isotropic (paper) or diagonal (ellipsoidal)");
    a->Visit("neurons", &neurons, "neurons placed on evenly spaced patterns (mu = z, w = V)");
    a->Visit("sigma", &sigma, "initial neuron width (feature space [0,1]^d)");
    a->Visit("variant", &variant, "Rprop variant: rprop+, rprop-, irprop+, irprop-");
    a->Visit("epochs_per_round", &epochs_per_round, "Rprop epochs between structure adaptations");
    a->Visit("rounds", &rounds, "train/adapt rounds");
    a->Visit("adapt", &adapt, "merge, prune and insert neurons between rounds");
    a->Visit("merge_distance", &merge_distance, "merge neurons closer than this");
    a->Visit("prune_min_weight", &prune_min_weight, "prune neurons with |w| below this");
    a->Visit("insert_rmse", &insert_rmse, "insert where the error stays above this RMSE");
    a->Visit("insert_patience", &insert_patience, "epochs the RMSE must stay above insert_rmse");
    a->Visit("max_insertions_per_round", &max_insertions_per_round, "new neurons per round");
    a->Visit("insert_sigma", &insert_sigma, "width of inserted neurons");
    a->Visit("seed", &seed, "seed of the training and held-out points");
  }
  bool IsValid(std::string* error) const;
  /// The structure-adaptation options these fields describe.
  RbfFitter::Options FitterOptions() const;
};

/// Runs the demo, writes its outputs into out_dir (created if missing) and returns the results
/// (also written as results.json). Progress goes to stderr.
/// @throws std::invalid_argument on an invalid config, std::runtime_error on I/O failures.
nlohmann::json RunDemo(const DemoConfig& config, const std::string& out_dir);

}  // namespace vfa::experiments
