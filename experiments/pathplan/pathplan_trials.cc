#include "pathplan/pathplan_trials.h"

#include <algorithm>
#include <memory>
#include <sstream>

#include "pathplan/grid_turn.h"
#include "vfa/assert.h"
#include "vfa/parallel_for.h"
#include "vfa/random.h"
#include "vfa/statistics.h"

namespace vfa::experiments::pathplan {

using dynamics::Room;
using dynamics::RoomOutcome;

bool PathplanRunOptions::IsValid(std::string* error) const {
  std::string detail;
  std::ostringstream out;
  if (!run.IsValid(&detail)) {
    out << detail;
  } else if (avoidance_candidates < 1) {
    out << "avoidance_candidates is " << avoidance_candidates << ", expected >= 1";
  } else if (first_trial < 0) {
    out << "first_trial is " << first_trial << ", expected >= 0";
  } else if (start_check_cycles < 0 || start_check_candidates < 1) {
    out << "start_check_cycles must be >= 0 and start_check_candidates >= 1";
  } else if (frame_traces < 0) {
    out << "frame_traces is " << frame_traces << ", expected >= 0";
  } else {
    return true;
  }
  if (error != nullptr) *error = out.str();
  return false;
}

std::mt19937_64 TrialGenerator(std::uint64_t seed, int trial, std::uint32_t stream) {
  return TrialRng(seed, static_cast<std::uint64_t>(trial), stream);
}

bool CollisionUnavoidable(const Room& before, const std::mt19937_64& world_rng, int count) {
  for (int i = 0; i < count; ++i) {
    const double turn = GridTurn(before.options().max_turn, i, count);
    Room room = before;
    std::mt19937_64 rng = world_rng;  // The obstacles' true next move (and new targets).
    if (room.Step(turn, &rng) != RoomOutcome::kCollision) return false;
  }
  return true;
}

bool StartDoomed(const Room& start, const std::mt19937_64& world_rng, int count, int cycles) {
  if (cycles <= 0) return false;
  for (int i = 0; i < count; ++i) {
    const double turn = GridTurn(start.options().max_turn, i, count);
    Room room = start;
    std::mt19937_64 rng = world_rng;
    const RoomOutcome outcome = room.Step(turn, &rng);
    if (outcome == RoomOutcome::kReachedGoal || outcome == RoomOutcome::kStepLimit) return false;
    if (outcome == RoomOutcome::kRunning && !StartDoomed(room, rng, count, cycles - 1)) {
      return false;
    }
  }
  return true;
}

namespace {

struct TrialResult {
  RoomOutcome outcome = RoomOutcome::kRunning;
  int steps = 0;
  bool unavoidable = false;
  bool doomed_start = false;
  TrialTrace trace;
};

TrialResult RunTrial(const PathplanRunOptions& options, int index, Room* room,
                     dynamics::RoomPolicy* policy) {
  const int k = options.first_trial + index;
  std::mt19937_64 world_rng = TrialGenerator(options.run.seed, k, 0);
  std::mt19937_64 policy_rng = TrialGenerator(options.run.seed, k, 1);
  room->Reset(&world_rng);
  policy->Reset();
  TrialResult result;
  const bool traced = index < options.run.num_traces;
  const bool framed = index < std::min(options.run.num_traces, options.frame_traces);
  result.trace.trial = k;
  result.trace.goal = room->goal();
  if (traced) result.trace.robot.push_back(room->robot_position());
  if (framed) result.trace.obstacles.push_back(room->obstacles());
  const Room start = *room;
  const std::mt19937_64 start_rng = world_rng;
  while (room->outcome() == RoomOutcome::kRunning) {
    const double turn = policy->Act(*room, &policy_rng);
    const Room before = *room;
    const std::mt19937_64 rng_before = world_rng;
    room->Step(turn, &world_rng);
    if (room->outcome() == RoomOutcome::kCollision) {
      result.unavoidable =
          CollisionUnavoidable(before, rng_before, options.avoidance_candidates);
    }
    if (traced) result.trace.robot.push_back(room->robot_position());
    if (framed) result.trace.obstacles.push_back(room->obstacles());
  }
  result.outcome = room->outcome();
  result.steps = room->steps();
  result.trace.outcome = result.outcome;
  if (result.outcome != RoomOutcome::kReachedGoal) {
    result.doomed_start = StartDoomed(start, start_rng, options.start_check_candidates,
                                      options.start_check_cycles);
  }
  return result;
}

}  // namespace

PathplanSummary RunPathplanTrials(const PathplanRunOptions& options,
                                  const dynamics::RoomPolicy& policy) {
  std::string error;
  VFA_THROW_UNLESS(options.IsValid(&error), "RunPathplanTrials(): invalid options: " << error);
  const int trials = options.run.trials;
  std::vector<TrialResult> results(static_cast<size_t>(trials));
  struct Worker {
    Room room;
    std::unique_ptr<dynamics::RoomPolicy> policy;
  };
  ParallelFor(
      trials, options.run.num_threads,
      [&] { return Worker{Room(options.run.room), policy.Clone()}; },
      [&](Worker& worker, int k) {
        results[static_cast<size_t>(k)] = RunTrial(options, k, &worker.room, worker.policy.get());
      });

  PathplanSummary summary;
  summary.policy = policy.name();
  summary.trials = trials;
  for (RoomOutcome ending : {RoomOutcome::kReachedGoal, RoomOutcome::kCollision,
                             RoomOutcome::kLeftRoom, RoomOutcome::kStepLimit}) {
    summary.outcomes[ToString(ending)] = 0;
  }
  long total_steps = 0;
  for (TrialResult& r : results) {
    ++summary.outcomes[ToString(r.outcome)];
    summary.trial_outcomes.push_back(r.outcome);
    summary.trial_steps.push_back(r.steps);
    summary.trial_unavoidable.push_back(r.unavoidable ? 1 : 0);
    summary.trial_doomed_start.push_back(r.doomed_start ? 1 : 0);
    if (r.doomed_start) ++summary.doomed_starts;
    total_steps += r.steps;
    if (r.outcome == RoomOutcome::kReachedGoal) ++summary.successes;
    if (r.outcome == RoomOutcome::kCollision) {
      ++summary.collisions;
      if (r.unavoidable) ++summary.unavoidable_collisions;
    }
    if (r.trace.trial - options.first_trial < options.run.num_traces) {
      summary.traces.push_back(std::move(r.trace));
    }
  }
  summary.success_rate = static_cast<double>(summary.successes) / trials;
  const Interval wilson = WilsonInterval95(summary.successes, trials);
  summary.ci95_low = wilson.lower;
  summary.ci95_high = wilson.upper;
  summary.mean_steps = static_cast<double>(total_steps) / trials;
  return summary;
}

std::string PathplanSummary::BriefReport() const {
  std::ostringstream out;
  out.precision(4);
  out << policy << ": success " << success_rate << " (" << successes << "/" << trials
      << "), 95% Wilson [" << ci95_low << ", " << ci95_high << "]; outcomes:";
  for (const auto& [name, count] : outcomes) out << " " << name << "=" << count;
  out << "; unavoidable collisions " << unavoidable_collisions << "/" << collisions;
  out << "; doomed starts " << doomed_starts;
  out << "; mean steps " << mean_steps;
  return out.str();
}

}  // namespace vfa::experiments::pathplan
