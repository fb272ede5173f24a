#include "vfa/dynamics/room_episodes.h"

#include <memory>
#include <sstream>
#include <utility>

#include "vfa/assert.h"
#include "vfa/parallel_for.h"
#include "vfa/random.h"
#include "vfa/statistics.h"

namespace vfa::dynamics {

RoomEpisode RunRoomEpisode(Room* room, RoomPolicy* policy, std::mt19937_64* world_rng,
                           std::mt19937_64* policy_rng, bool record_path) {
  VFA_THROW_UNLESS(room != nullptr && policy != nullptr && world_rng != nullptr &&
                       policy_rng != nullptr,
                   "RunRoomEpisode(): a pointer is null");
  VFA_THROW_LOGIC_UNLESS(room->outcome() == RoomOutcome::kRunning,
                         "RunRoomEpisode(): the room's episode is over; Reset it first");
  RoomEpisode episode;
  episode.goal = room->goal();
  episode.start_goal_distance = (room->goal() - room->robot_position()).norm();
  std::vector<Eigen::Vector2d> path;
  if (record_path) path.push_back(room->robot_position());
  policy->Reset();
  while (room->outcome() == RoomOutcome::kRunning) {
    room->Step(policy->Act(*room, policy_rng), world_rng);
    if (record_path) path.push_back(room->robot_position());
  }
  episode.outcome = room->outcome();
  episode.steps = room->steps();
  if (record_path) {
    episode.path.resize(2, static_cast<Eigen::Index>(path.size()));
    for (size_t i = 0; i < path.size(); ++i) episode.path.col(static_cast<Eigen::Index>(i)) = path[i];
  }
  return episode;
}

bool RoomRunOptions::IsValid(std::string* error) const {
  std::string detail;
  std::ostringstream out;
  if (!room.IsValid(&detail)) {
    out << "room: " << detail;
  } else if (trials < 1) {
    out << "trials is " << trials << ", expected >= 1";
  } else if (num_threads < 1) {
    out << "num_threads is " << num_threads << ", expected >= 1";
  } else if (num_traces < 0) {
    out << "num_traces is " << num_traces << ", expected >= 0";
  } else {
    return true;
  }
  if (error != nullptr) *error = out.str();
  return false;
}


RoomSummary RunRoomEpisodes(const RoomRunOptions& options, const RoomPolicy& policy) {
  std::string error;
  VFA_THROW_UNLESS(options.IsValid(&error), "RunRoomEpisodes(): invalid options: " << error);
  std::vector<RoomEpisode> episodes(static_cast<size_t>(options.trials));
  struct Worker {
    Room room;
    std::unique_ptr<RoomPolicy> policy;
  };
  ParallelFor(
      options.trials, options.num_threads,
      [&] { return Worker{Room(options.room), policy.Clone()}; },
      [&](Worker& worker, int k) {
        std::mt19937_64 world_rng = TrialRng(options.seed, k, 0);
        std::mt19937_64 policy_rng = TrialRng(options.seed, k, 1);
        worker.room.Reset(&world_rng);
        episodes[static_cast<size_t>(k)] = RunRoomEpisode(
            &worker.room, worker.policy.get(), &world_rng, &policy_rng, k < options.num_traces);
      });

  RoomSummary summary;
  summary.policy = policy.name();
  summary.trials = options.trials;
  for (RoomOutcome ending : {RoomOutcome::kReachedGoal, RoomOutcome::kCollision,
                             RoomOutcome::kLeftRoom, RoomOutcome::kStepLimit}) {
    summary.outcomes[ToString(ending)] = 0;
  }
  long total_steps = 0;
  long success_steps = 0;
  for (size_t k = 0; k < episodes.size(); ++k) {
    RoomEpisode& episode = episodes[k];
    ++summary.outcomes[ToString(episode.outcome)];
    summary.trial_outcomes.push_back(episode.outcome);
    summary.trial_steps.push_back(episode.steps);
    total_steps += episode.steps;
    if (episode.outcome == RoomOutcome::kReachedGoal) {
      ++summary.successes;
      success_steps += episode.steps;
    }
    if (static_cast<int>(k) < options.num_traces) summary.traces.push_back(std::move(episode));
  }
  summary.success_rate = static_cast<double>(summary.successes) / summary.trials;
  const Interval wilson = WilsonInterval95(summary.successes, summary.trials);
  summary.wilson_lower = wilson.lower;
  summary.wilson_upper = wilson.upper;
  summary.mean_steps = static_cast<double>(total_steps) / summary.trials;
  if (summary.successes > 0) {
    summary.mean_success_steps = static_cast<double>(success_steps) / summary.successes;
  }
  return summary;
}

std::string RoomSummary::BriefReport() const {
  std::ostringstream out;
  out.precision(4);
  out << policy << ": success rate " << success_rate << " (" << successes << " of " << trials
      << "), 95% Wilson interval [" << wilson_lower << ", " << wilson_upper << "]\n  outcomes:";
  for (const auto& [name, count] : outcomes) out << " " << name << "=" << count;
  out << "\n  steps: mean " << mean_steps;
  if (successes > 0) out << "; reached: mean " << mean_success_steps;
  out << "\n";
  return out.str();
}

}  // namespace vfa::dynamics
