#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "vfa/rbf_network.h"
#include "vfa/trainer.h"

namespace vfa {

/// Fits an RbfNetwork to patterns with any Trainer, wrapped in the paper's structure adaptation:
/// rounds of (train with the trainer's own iteration budget; merge; prune; insert), until a round
/// changes no structure and the trainer converged, or `max_rounds` is reached.
class RbfFitter {
 public:
  struct Options {
    int max_rounds = 10;  ///< Train/adapt rounds (1 = plain training, no adaptation after it).

    bool merge = true;             ///< Merge neurons whose centres are closer than merge_distance.
    double merge_distance = 0.01;  ///< Feature space (1% of a [0, 1] box edge).

    bool prune = true;              ///< Remove ineffective neurons.
    double prune_min_weight = 1e-4; ///< |w| below this is ineffective (V is O(1) in the paper).
    double prune_max_distance_outside = 1.0;  ///< Centre farther than this outside the data box.

    bool insert = true;  ///< Insert neurons where the error stays high.
    /// Insertion starts once the training RMSE has stayed above this for insert_patience epochs;
    /// neurons go to patterns whose |residual| exceeds it.
    double insert_rmse = 0.01;
    int insert_patience = 50;          ///< Epochs (iterations of the trainer).
    int max_insertions_per_round = 10;
    double insert_sigma = 0.05;        ///< Width of inserted neurons (feature space).
    int max_neurons = 5000;            ///< Never insert beyond this.

    bool IsValid(std::string* error) const;
  };

  struct Summary {
    TerminationType termination = TerminationType::kFailure;
    std::string message = "Fit() was not called.";
    double initial_rmse = -1.0;
    double final_rmse = -1.0;
    int rounds = 0;
    int epochs = 0;  ///< Trainer iterations over all rounds.
    int initial_neurons = 0;
    int final_neurons = 0;
    int merged = 0;    ///< Merge operations (each removes one neuron).
    int pruned = 0;
    int inserted = 0;
    double total_seconds = 0.0;
    /// Training RMSE after every epoch, across rounds (entry 0: the start).
    std::vector<double> rmse_history;
    std::vector<TrainerSummary> round_summaries;
    bool IsUsable() const;
    std::string BriefReport() const;
  };

  /// @throws std::invalid_argument if the options are invalid.
  RbfFitter();  ///< Default options.
  explicit RbfFitter(Options options);
  const Options& options() const { return options_; }

  /// Fits `network` (already initialised, e.g. by PlaceNeuronsOnPatterns) to (points, targets),
  /// points dim x p raw. @throws std::invalid_argument on a null network, no neurons, size
  /// mismatches or non-finite data.
  Summary Fit(const Trainer& trainer, const Eigen::MatrixXd& points, const Eigen::VectorXd& targets,
              RbfNetwork* network) const;

 private:
  Options options_;
};

}  // namespace vfa
