#pragma once

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "vfa/least_squares_objective.h"

namespace vfa {

/// Why a training run ended (Ceres' TerminationType).
enum class TerminationType {
  kConvergence,    ///< A tolerance was met.
  kMaxIterations,  ///< The iteration budget ran out.
  kUserStop,       ///< A callback returned kStop; theta is the last iterate.
  kUserAbort,      ///< A callback returned kAbort.
  kFailure,        ///< The objective failed to evaluate (non-finite cost, objective error).
};
const char* ToString(TerminationType type);

/// One iteration (epoch, for full-batch trainers) as seen by callbacks and kept in the summary.
struct IterationRecord {
  int iteration = 0;               ///< 1-based; record 0 is the initial point.
  double cost = -1.0;              ///< C(theta) after this iteration.
  double gradient_max_norm = -1.0; ///< max_j |dC/dtheta_j| at the evaluated point.
  double elapsed_seconds = 0.0;    ///< Since Train() began.
};

enum class CallbackResult { kContinue, kStop, kAbort };
using IterationCallback = std::function<CallbackResult(const IterationRecord&)>;

/// What a training run did (Ceres' Solver::Summary). Defaults are sentinels.
struct TrainerSummary {
  TerminationType termination = TerminationType::kFailure;
  std::string message = "Train() was not called.";
  std::string trainer;         ///< name() of the trainer that ran.
  double initial_cost = -1.0;  ///< C at the starting theta.
  double final_cost = -1.0;    ///< C at the returned theta.
  int iterations = 0;
  double total_seconds = 0.0;
  std::vector<IterationRecord> records;  ///< records[0] is the start.

  /// A usable theta came back (anything but kFailure and kUserAbort).
  bool IsUsable() const;
  /// One line: trainer, termination, cost from -> to, iterations, time.
  std::string BriefReport() const;
};

/// Minimises a LeastSquaresObjective (NVI: Train validates, DoTrain computes).
class Trainer {
 public:
  virtual ~Trainer() = default;
  /// Minimises from *theta, updating it in place (to the best point found, for trainers that
  /// keep it; see each trainer). @throws std::invalid_argument if theta is null, has the wrong
  /// size or is not finite.
  TrainerSummary Train(const LeastSquaresObjective& objective, Eigen::VectorXd* theta) const;
  virtual std::string_view name() const = 0;

 private:
  virtual TrainerSummary DoTrain(const LeastSquaresObjective& objective,
                                 Eigen::VectorXd* theta) const = 0;
};

/// Calls every callback (all of them, in order) and combines their verdicts: kAbort wins over
/// kStop, which wins over kContinue. For trainer implementations.
CallbackResult RunCallbacks(const std::vector<IterationCallback>& callbacks,
                            const IterationRecord& record);

/// Records a kStop or kAbort verdict in the summary (termination kUserStop / kUserAbort and its
/// message); returns true if training must end.
bool ApplyCallbackVerdict(CallbackResult verdict, TrainerSummary* summary);

/// Built-in callbacks (ensmallen style).
/// Prints "iteration cost |g|max seconds" every `every` iterations to stderr.
IterationCallback PrintProgress(int every = 10);
/// Stops once `seconds` of wall time have passed.
IterationCallback StopAfterSeconds(double seconds);
/// Stops once the cost falls to `cost` or below.
IterationCallback StopAtCost(double cost);

}  // namespace vfa
