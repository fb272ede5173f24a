#include "vfa/trainer.h"

#include <chrono>
#include <cstdio>
#include <memory>
#include <sstream>

#include "vfa/assert.h"

namespace vfa {

const char* ToString(TerminationType type) {
  switch (type) {
    case TerminationType::kConvergence: return "convergence";
    case TerminationType::kMaxIterations: return "max_iterations";
    case TerminationType::kUserStop: return "user_stop";
    case TerminationType::kUserAbort: return "user_abort";
    case TerminationType::kFailure: return "failure";
  }
  return "unknown";
}

bool TrainerSummary::IsUsable() const {
  return termination != TerminationType::kFailure && termination != TerminationType::kUserAbort;
}

std::string TrainerSummary::BriefReport() const {
  std::ostringstream out;
  out << trainer << ": " << ToString(termination) << ", cost " << initial_cost << " -> "
      << final_cost << " in " << iterations << " iterations, " << total_seconds << " s";
  if (!message.empty()) out << " (" << message << ")";
  return out.str();
}

TrainerSummary Trainer::Train(const LeastSquaresObjective& objective,
                              Eigen::VectorXd* theta) const {
  VFA_THROW_UNLESS(theta != nullptr, "Trainer::Train(): theta is null");
  VFA_THROW_UNLESS(theta->size() == objective.num_parameters(),
                   "Trainer::Train(): theta has size " << theta->size() << ", the objective has "
                                                       << objective.num_parameters()
                                                       << " parameters");
  VFA_THROW_UNLESS(theta->allFinite(), "Trainer::Train(): theta is not finite");
  VFA_THROW_UNLESS(objective.num_samples() > 0, "Trainer::Train(): the objective has no samples");
  TrainerSummary summary = DoTrain(objective, theta);
  summary.trainer = std::string(name());
  return summary;
}

CallbackResult RunCallbacks(const std::vector<IterationCallback>& callbacks,
                            const IterationRecord& record) {
  CallbackResult verdict = CallbackResult::kContinue;
  for (const auto& callback : callbacks) {
    const CallbackResult r = callback(record);
    if (r == CallbackResult::kAbort || (r == CallbackResult::kStop && verdict == CallbackResult::kContinue)) {
      verdict = r;
    }
  }
  return verdict;
}

bool ApplyCallbackVerdict(CallbackResult verdict, TrainerSummary* summary) {
  if (verdict == CallbackResult::kAbort) {
    summary->termination = TerminationType::kUserAbort;
    summary->message = "a callback aborted";
    return true;
  }
  if (verdict == CallbackResult::kStop) {
    summary->termination = TerminationType::kUserStop;
    summary->message = "a callback stopped training";
    return true;
  }
  return false;
}

IterationCallback PrintProgress(int every) {
  VFA_THROW_UNLESS(every >= 1, "PrintProgress(): every is " << every << ", expected >= 1");
  return [every](const IterationRecord& record) {
    if (record.iteration % every == 0) {
      std::fprintf(stderr, "iteration %6d  cost %.6e  |g|max %.3e  %.2f s\n", record.iteration,
                   record.cost, record.gradient_max_norm, record.elapsed_seconds);
    }
    return CallbackResult::kContinue;
  };
}

IterationCallback StopAfterSeconds(double seconds) {
  VFA_THROW_UNLESS(seconds > 0, "StopAfterSeconds(): seconds is " << seconds << ", expected > 0");
  return [seconds](const IterationRecord& record) {
    return record.elapsed_seconds >= seconds ? CallbackResult::kStop : CallbackResult::kContinue;
  };
}

IterationCallback StopAtCost(double cost) {
  return [cost](const IterationRecord& record) {
    return record.cost <= cost ? CallbackResult::kStop : CallbackResult::kContinue;
  };
}

}  // namespace vfa
