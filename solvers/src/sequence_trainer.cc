#include "vfa/solvers/sequence_trainer.h"

#include <chrono>

#include "vfa/assert.h"

namespace vfa::solvers {

bool SequenceTrainer::Options::IsValid(std::string* error) const {
  if (stages.empty()) {
    *error = "SequenceTrainer::Options: stages is empty";
    return false;
  }
  for (size_t k = 0; k < stages.size(); ++k) {
    if (!stages[k]) {
      *error = "SequenceTrainer::Options: stage " + std::to_string(k) + " is null";
      return false;
    }
  }
  return true;
}

SequenceTrainer::SequenceTrainer(Options options) : options_(std::move(options)) {
  std::string error;
  VFA_THROW_UNLESS(options_.IsValid(&error), "SequenceTrainer::SequenceTrainer(): " << error);
  name_ = options_.name;
  if (name_.empty()) {
    for (const auto& stage : options_.stages) {
      name_ += (name_.empty() ? "" : ">") + std::string(stage->name());
    }
  }
}

TrainerSummary SequenceTrainer::DoTrain(const LeastSquaresObjective& objective,
                                        Eigen::VectorXd* theta) const {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  TrainerSummary summary;
  std::string messages;
  for (size_t k = 0; k < options_.stages.size(); ++k) {
    const double offset = std::chrono::duration<double>(Clock::now() - start).count();
    const TrainerSummary stage = options_.stages[k]->Train(objective, theta);
    if (k == 0) summary.initial_cost = stage.initial_cost;
    for (size_t r = 0; r < stage.records.size(); ++r) {
      if (k > 0 && r == 0) continue;  // the previous stage's last point
      IterationRecord record = stage.records[r];
      record.iteration += summary.iterations;
      record.elapsed_seconds += offset;
      summary.records.push_back(record);
    }
    summary.iterations += stage.iterations;
    summary.termination = stage.termination;
    summary.final_cost = stage.final_cost;
    messages += (messages.empty() ? "" : "; ") + std::string(options_.stages[k]->name()) + ": " +
                stage.message;
    const bool hand_over = stage.termination == TerminationType::kConvergence ||
                           stage.termination == TerminationType::kMaxIterations;
    if (!hand_over) break;
  }
  summary.message = messages;
  summary.total_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return summary;
}

}  // namespace vfa::solvers
