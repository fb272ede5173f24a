#pragma once

// Head-to-head comparison of the fitting backends (the solvers issue): Rprop variants and Ceres
// LM / dogleg on identical data and identical initial networks (docs/fitter_comparison.md).

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "vfa/rbf_network.h"

namespace vfa::experiments {

struct CompareFittersConfig {
  std::string problem = "smooth_5d";  ///< a target of common/targets.h, or "patterns"
  std::string patterns_file;          ///< problem=patterns: an autoland DIR/patterns.csv
  std::string placement = "auto";     ///< auto: first (synthetic), evenly-spaced (patterns)
  int train_points = 5000;
  int test_points = 5000;
  int neurons = 200;
  double sigma = 0.1;
  std::string shape = "isotropic";
  std::string fitters =
      "rprop+,rprop-,irprop+,irprop-,lm,ceres-lm:dense-normal-cholesky,ceres-lm:cgnr,"
      "ceres-dogleg:dense-normal-cholesky,ceres-lm:cgnr:sparse,rprop-lm";
  int rprop_epochs = 500;
  int ceres_iterations = 100;
  double max_seconds = 20;
  std::string rmse_levels = "0.05,0.02,0.01";
  int threads = 1;
  double ceres_initial_radius = 1e4;
  int ceres_max_cg_iterations = 50;
  int ceres_structure_update = 10;
  double support_cutoff = 1e-3;
  std::uint64_t seed = 1;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("problem", &problem,
             "smooth_5d (the issue's target), bump_sine_2d, or patterns (value-function patterns "
             "of an autoland run, read from patterns_file)");
    a->Visit("patterns_file", &patterns_file,
             "problem=patterns: the CSV `vfa autoland --out DIR` writes (DIR/patterns.csv)");
    a->Visit("placement", &placement,
             "patterns that get the initial neurons: first, evenly-spaced, random, or auto "
             "(first for synthetic targets as the issue says, evenly-spaced for patterns as "
             "autoland does)");
    a->Visit("train_points", &train_points,
             "training patterns: uniform in [0,1]^d, or a seeded random subset of the file");
    a->Visit("test_points", &test_points,
             "held-out points: uniform in [0,1]^d, or further patterns of the file (disjoint)");
    a->Visit("neurons", &neurons, "initial neurons on training points (mu = z, w = f(z), theta = 0)");
    a->Visit("sigma", &sigma,
             "initial width of every neuron (feature space: [0,1]^d, or the patterns' scaled box)");
    a->Visit("shape", &shape, "isotropic or diagonal");
    a->Visit("fitters", &fitters, "comma-separated trainer names (solvers/make_trainer.h)");
    a->Visit("rprop_epochs", &rprop_epochs, "epoch budget of each Rprop variant");
    a->Visit("ceres_iterations", &ceres_iterations, "iteration budget of each LM / Ceres trainer");
    a->Visit("max_seconds", &max_seconds, "wall-time budget of each fitter");
    a->Visit("rmse_levels", &rmse_levels, "training-RMSE levels whose first-reach time is reported");
    a->Visit("threads", &threads, "Ceres threads (Rprop is single-threaded)");
    a->Visit("ceres_initial_radius", &ceres_initial_radius, "Ceres' initial trust-region radius");
    a->Visit("ceres_max_cg_iterations", &ceres_max_cg_iterations,
             "CGNR iterations per Ceres step (max_linear_solver_iterations)");
    a->Visit("ceres_structure_update", &ceres_structure_update,
             "sparse layout: Ceres iterations between rebuilds of the supports");
    a->Visit("support_cutoff", &support_cutoff,
             "Gaussian factor below which lm's normal equations drop a neuron (RbfFitObjective)");
    a->Visit("seed", &seed, "seed of the training and held-out points (or of the split)");
  }
  bool IsValid(std::string* error) const;
  std::vector<std::string> FitterList() const;
  std::vector<double> RmseLevels() const;
};

/// The data and the start network of a comparison: train / held-out points (dim x p, raw
/// coordinates), their targets, and the initial network (neurons placed, input scaling set).
struct FitterProblem {
  std::string description;
  Eigen::MatrixXd train, test;
  Eigen::VectorXd train_values, test_values;
  RbfNetwork start{1};
};

/// Builds the problem the config names. Synthetic targets: uniform points in [0, 1]^d from
/// Rng(seed), identity scaling. problem=patterns: the file's patterns shuffled by Rng(seed), the
/// first train_points for training and the next test_points held out; the input scaling maps
/// the training patterns' PatternScalingBox to [0, 1]^5, as autoland's value fit does.
/// @throws std::invalid_argument on an invalid config or a file with fewer than
/// train_points + test_points patterns; std::runtime_error on a missing or malformed file.
FitterProblem MakeFitterProblem(const CompareFittersConfig& config);

/// Runs every fitter from the same start, writes DIR/{config.json, results.json, comparison.csv,
/// curves.csv, rmse_vs_time.svg} and returns the results. Progress on stderr.
/// @throws std::invalid_argument on an invalid config, std::runtime_error on I/O failure.
nlohmann::json RunCompareFitters(const CompareFittersConfig& config, const std::string& out_dir);

}  // namespace vfa::experiments
