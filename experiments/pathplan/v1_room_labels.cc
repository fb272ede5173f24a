#include "pathplan/v1_room_labels.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <unordered_map>
#include <vector>

#include "pathplan/planner_policy.h"
#include "vfa/assert.h"

namespace vfa::experiments::pathplan {
namespace {

double Wrap(double angle) {
  angle = std::remainder(angle, 2.0 * dynamics::kPi);
  return angle <= -dynamics::kPi ? angle + 2.0 * dynamics::kPi : angle;
}

struct Sighting {
  int cycle;  // perceived before the action of this cycle (0-based)
  double distance;
  double angle;
};

}  // namespace

V1RoomPatterns AddV1RoomPatterns(const dynamics::Room::Options& room, const V1DataOptions& options,
                                 const RbfNetwork& v1, int round, V1Data* data) {
  std::string error;
  VFA_THROW_UNLESS(options.IsValid(&error), "AddV1RoomPatterns(): invalid options: " << error);
  VFA_THROW_UNLESS(room.IsValid(&error), "AddV1RoomPatterns(): invalid room: " << error);
  VFA_THROW_UNLESS(data != nullptr, "AddV1RoomPatterns(): data is null");
  VFA_THROW_UNLESS(v1.dim() == 2 && v1.num_neurons() > 0,
                   "AddV1RoomPatterns(): V1 must be a non-empty 2-D network");
  const auto start_time = std::chrono::steady_clock::now();
  dynamics::Room::Options static_room = room;
  static_room.moving_obstacles = false;
  PlannerOptions planner;
  planner.depth = options.room_depth;
  planner.prediction = "static";
  // The planner these patterns were measured with (docs/pathplan.md, "V1 labels"): no survival
  // check, no memory.
  planner.survival_depth = 0;
  planner.memory = 0;
  ValueFunctionPolicy policy(std::make_shared<const RbfNetwork>(v1), planner);
  const double radii = 0.5 * (room.robot_diameter + room.obstacle_diameter);
  std::seed_seq seq{options.seed, options.seed >> 32, static_cast<std::uint64_t>(round),
                    std::uint64_t{11}};
  std::mt19937_64 rng(seq);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_real_distribution<double> random_turn(-room.max_turn, room.max_turn);
  std::vector<Eigen::Vector2d> points;
  std::vector<double> labels;
  V1RoomPatterns summary;
  int successes = 0;
  for (int episode = 0; episode < options.room_episodes; ++episode) {
    dynamics::Room world(static_room);
    world.Reset(&rng);
    policy.Reset();
    // Per obstacle: its open sightings (not yet labelled), in cycle order.
    std::unordered_map<int, std::vector<Sighting>> open;
    std::vector<int> hit;
    int cycle = 0;
    while (world.outcome() == dynamics::RoomOutcome::kRunning) {
      std::unordered_map<int, bool> seen_now;
      for (const dynamics::PerceivedObstacle& p : world.Perceive()) {
        open[p.index].push_back({cycle, p.distance, p.angle});
        seen_now[p.index] = true;
      }
      const double greedy_turn = policy.Act(world, &rng);
      const double turn = unit(rng) < options.greedy_epsilon ? random_turn(rng) : greedy_turn;
      const Eigen::Vector2d before = world.robot_position();
      world.Step(turn, &rng);
      ++cycle;
      if (world.outcome() == dynamics::RoomOutcome::kCollision) {
        for (const auto& [index, sightings] : open) {
          const Eigen::Vector2d at = world.obstacles()[static_cast<size_t>(index)];
          if (dynamics::ComputeClosestApproach(before, world.robot_position(), at, at).distance <
              radii) {
            hit.push_back(index);
          }
        }
        break;
      }
      const bool reached = world.outcome() == dynamics::RoomOutcome::kReachedGoal;
      if (world.outcome() != dynamics::RoomOutcome::kRunning && !reached) break;
      // Obstacles no longer perceived (or all of them, at the goal): their sightings reach
      // the target now.
      std::unordered_map<int, bool> still;
      if (!reached) {
        for (const dynamics::PerceivedObstacle& p : world.Perceive()) still[p.index] = true;
      }
      for (auto it = open.begin(); it != open.end();) {
        if (still.count(it->first) != 0) {
          ++it;
          continue;
        }
        for (const Sighting& s : it->second) {
          points.emplace_back(s.distance, s.angle);
          labels.push_back(std::pow(options.gamma, cycle - s.cycle));
        }
        it = open.erase(it);
      }
      if (reached) ++successes;
    }
    for (int index : hit) {
      for (const Sighting& s : open[index]) {
        points.emplace_back(s.distance, s.angle);
        labels.push_back(0.0);
      }
    }
  }
  // At most room_patterns of them, uniformly (a partial Fisher-Yates shuffle).
  const size_t keep = std::min(points.size(), static_cast<size_t>(options.room_patterns));
  for (size_t i = 0; i < keep; ++i) {
    std::uniform_int_distribution<size_t> pick(i, points.size() - 1);
    const size_t j = pick(rng);
    std::swap(points[i], points[j]);
    std::swap(labels[i], labels[j]);
  }
  const Eigen::Index old = data->points.cols();
  const auto added = static_cast<Eigen::Index>(keep);
  const Eigen::Index total = old + (options.mirror ? 2 * added : added);
  data->points.conservativeResize(2, total);
  data->labels.conservativeResize(total);
  for (Eigen::Index i = 0; i < added; ++i) {
    const Eigen::Vector2d& p = points[static_cast<size_t>(i)];
    data->points.col(old + i) = p;
    data->labels(old + i) = labels[static_cast<size_t>(i)];
    if (options.mirror) {
      data->points(0, old + added + i) = p.x();
      data->points(1, old + added + i) = Wrap(-p.y());
      data->labels(old + added + i) = labels[static_cast<size_t>(i)];
    }
  }
  summary.episodes = options.room_episodes;
  summary.patterns = static_cast<int>(keep);
  summary.success_rate =
      options.room_episodes > 0 ? static_cast<double>(successes) / options.room_episodes : 0.0;
  summary.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  return summary;
}

}  // namespace vfa::experiments::pathplan
