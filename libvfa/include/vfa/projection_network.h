#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "vfa/mlp.h"
#include "vfa/trainer.h"
#include "vfa/transition_dataset.h"
#include "vfa/types.h"

namespace vfa {

/// One learned state projection (paper section 2), an MLP on (from-state, action):
/// - kForward, P+ (eq. 4): from = z_i, to = z_{i+1};
/// - kInverse, P- (eq. 1): from = z_{i+1}, to = z_i (the predecessor under action a_i).
/// The network predicts the state change, to = from + f([from; a]), not the raw state: one step
/// moves the state little compared with its range, so the change is the well-scaled quantity
/// and an untrained or weak network degrades to "stay where you are" rather than to noise.
/// The MLP's normalisation (mlp.h) is fitted to the training data. Immutable and thread-safe.
/// LearnedProjection (learned_projection.h) wraps a P+ and a P- as one vfa::Dynamics.
class ProjectionNetwork {
 public:
  enum class Direction { kForward, kInverse };

  /// The network and its training (the paper gives no architecture; docs/learned_projections.md).
  struct TrainingOptions {
    std::vector<int> hidden_layers = {48, 48};  ///< Hidden layer sizes (>= 1 layer, each >= 1).
    Activation hidden_activation = Activation::kTanh;
    std::uint64_t seed = 1;  ///< Initial weights (Glorot uniform, Mlp::Initialize).
    /// Known linear action structure K (state_size x action_size) of the true model, in the
    /// forward sense z_{i+1} = z_i + K a_i + g(z_i, a_i): the network learns only g. For the
    /// inverse direction Train uses -K (z_i = z_{i+1} - K a_i + g'). Empty (the default) means
    /// K = 0, nothing known: a plain black-box fit as the paper describes. Model knowledge, so
    /// never implied: e.g. the aircraft's alpha_{i+1} = alpha_i + r_i (eq. 18) is K(2, 1) = 1
    /// (learn-projections' exact_pitch_update, docs/learned_projections.md).
    Eigen::MatrixXd known_action_coupling;

    bool IsValid(std::string* error) const;
  };

  /// @throws std::invalid_argument if mlp's sizes are not (state_size + action_size) ->
  /// state_size, or the time step, bounds or domain are invalid.
  ProjectionNetwork(Direction direction, double time_step, Box action_bounds, Box domain, Mlp mlp);
  /// The same with a known action coupling C in this network's own direction:
  /// to = from + C a + f([from; a]) (C = K for kForward, -K for kInverse, see TrainingOptions).
  /// An empty C means zero. @throws std::invalid_argument also if C is not state_size x
  /// action_size or not finite.
  ProjectionNetwork(Direction direction, double time_step, Box action_bounds, Box domain, Mlp mlp,
                    Eigen::MatrixXd action_coupling);

  /// Trains a projection of `direction` on `data` with `trainer` from Glorot-initialised
  /// weights, and writes the trainer's summary to *summary if non-null. The domain is the
  /// bounding box of the training from-states. @throws std::invalid_argument on invalid
  /// options or an empty data set.
  static ProjectionNetwork Train(const TransitionDataset& data, Direction direction,
                                 const TrainingOptions& options, const Trainer& trainer,
                                 TrainerSummary* summary);
  /// The MLP inputs [from; a] and targets (to - from) of `data` for `direction` (what Train fits
  /// when nothing is known; with a known coupling it subtracts C a from the targets).
  static void MakeTrainingPairs(const TransitionDataset& data, Direction direction,
                                Eigen::MatrixXd* inputs, Eigen::MatrixXd* targets);

  Direction direction() const { return direction_; }
  int state_size() const { return state_size_; }
  int action_size() const { return action_size_; }
  double time_step() const { return time_step_; }  ///< [s], of the model the data came from.
  const Box& action_bounds() const { return action_bounds_; }
  /// Bounding box of the from-states the network was trained on (information only: the
  /// network is evaluated anywhere, but it is trustworthy only near its data).
  const Box& domain() const { return domain_; }
  const Mlp& mlp() const { return mlp_; }
  /// C of to = from + C a + f([from; a]), state_size x action_size (zero unless trained with a
  /// known_action_coupling or constructed with one).
  const Eigen::MatrixXd& action_coupling() const { return action_coupling_; }

  /// `to` for one (from, action). @throws std::invalid_argument on a size mismatch.
  Eigen::VectorXd Predict(CRef from, CRef action) const;
  /// Column j of *to for (from.col(j), actions.col(j)). @throws on size mismatches.
  void PredictBatch(const Eigen::MatrixXd& from, const Eigen::MatrixXd& actions,
                    Eigen::MatrixXd* to) const;
  /// One from-state, many actions (the greedy policy's candidates), one batched pass.
  void PredictMany(CRef from, const Eigen::MatrixXd& actions, Eigen::MatrixXd* to) const;
  /// `to` and d to / d action (state_size x action_size), analytic through the MLP.
  void PredictWithActionJacobian(CRef from, CRef action, Eigen::VectorXd* to,
                                 Eigen::MatrixXd* jacobian) const;

  /// Versioned, checksummed text (docs/learned_projections.md), written atomically.
  /// @throws std::runtime_error naming the path on an I/O failure.
  void Save(const std::string& path) const;
  /// @throws std::runtime_error "ProjectionNetwork::Load(): <path>: line N: <problem>" on a
  /// missing, corrupt or unsupported file.
  static ProjectionNetwork Load(const std::string& path);
  std::string ToText() const;
  static ProjectionNetwork FromText(const std::string& text, const std::string& source);

 private:
  Direction direction_;
  int state_size_;
  int action_size_;
  double time_step_;
  Box action_bounds_;
  Box domain_;
  Mlp mlp_;
  Eigen::MatrixXd action_coupling_;
};

std::string ToString(ProjectionNetwork::Direction direction);  ///< "forward" | "inverse"
/// @throws std::invalid_argument on another name.
ProjectionNetwork::Direction ProjectionDirectionFromString(std::string_view name);

}  // namespace vfa
