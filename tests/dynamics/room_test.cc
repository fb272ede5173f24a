#include "vfa/dynamics/room.h"
#include "vfa/dynamics/room_episodes.h"
#include "vfa/dynamics/room_policies.h"

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace vfa {
namespace {

using dynamics::DegreesToRadians;
using dynamics::Room;
using dynamics::ObstacleMotion;
using dynamics::RoomOutcome;
using dynamics::ExplorationPolicy;
using dynamics::FunctionRoomPolicy;
using dynamics::PotentialFieldPolicy;
using dynamics::RoomRunOptions;
using dynamics::StraightToGoalPolicy;
using dynamics::RunRoomEpisodes;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

TEST(RoomTest, ContinuousCheckCatchesCrossingThatEndpointsMiss) {
  // Robot moves (0, 0) -> (1, 0); an obstacle crosses its path head-on, (1, 0) -> (0, 0).
  // At both endpoints the centres are 1 m apart (no overlap); mid-step they coincide.
  const dynamics::ClosestApproach approach = dynamics::ComputeClosestApproach(
      Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 0), Eigen::Vector2d(1, 0), Eigen::Vector2d(0, 0));
  EXPECT_NEAR(approach.distance, 0.0, 1e-12);
  EXPECT_NEAR(approach.tau, 0.5, 1e-12);

  Room::Options options;
  options.num_obstacles = 0;
  Room room(options);
  // Robot at (10, 10) heading +x; obstacle at (11.0, 10) heading to (10.0, 10): swap places.
  room.SetState(Eigen::Vector2d(10, 10), 0.0, Eigen::Vector2d(30, 30),
                {Eigen::Vector2d(11.0, 10.0)}, {Eigen::Vector2d(5.0, 10.0)});
  std::mt19937_64 rng(1);
  const double endpoint_gap_before = (room.obstacles()[0] - room.robot_position()).norm();
  EXPECT_EQ(room.Step(0.0, &rng), RoomOutcome::kCollision);
  const double endpoint_gap_after = (room.obstacles()[0] - room.robot_position()).norm();
  // An endpoint check would have missed it: both endpoint distances are >= 1 m.
  EXPECT_GE(endpoint_gap_before, 1.0);
  EXPECT_GE(endpoint_gap_after, 1.0);

  // The endpoint variant (continuous_collisions = false) misses exactly this crossing, and still
  // catches an overlap at the end of the cycle.
  options.continuous_collisions = false;
  Room endpoint(options);
  endpoint.SetState(Eigen::Vector2d(10, 10), 0.0, Eigen::Vector2d(30, 30),
                    {Eigen::Vector2d(11.0, 10.0)}, {Eigen::Vector2d(5.0, 10.0)});
  EXPECT_EQ(endpoint.Step(0.0, &rng), RoomOutcome::kRunning);
  endpoint.SetState(Eigen::Vector2d(10, 10), 0.0, Eigen::Vector2d(30, 30),
                    {Eigen::Vector2d(11.5, 10.0)}, {Eigen::Vector2d(11.5, 10.0)});
  EXPECT_EQ(endpoint.Step(0.0, &rng), RoomOutcome::kCollision);  // End gap 0.5 m < 1 m.
  const dynamics::ClosestApproach end_only = dynamics::ComputeCollisionApproach(
      Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 0), Eigen::Vector2d(1, 0), Eigen::Vector2d(0, 0),
      false);
  EXPECT_NEAR(end_only.distance, 1.0, 1e-12);
  EXPECT_EQ(end_only.tau, 1.0);
}

TEST(RoomTest, ObstaclesStayInTheRoom) {
  Room room;
  std::mt19937_64 rng(3);
  room.Reset(&rng);
  Room::Options options = room.options();
  for (int t = 0; t < 500; ++t) {
    if (room.outcome() != RoomOutcome::kRunning) room.Reset(&rng);
    room.Step(0.0, &rng);
    for (const Eigen::Vector2d& obstacle : room.obstacles()) {
      ASSERT_GE(obstacle.minCoeff(), 0.5 * options.obstacle_diameter);
      ASSERT_LE(obstacle.maxCoeff(), options.room_size - 0.5 * options.obstacle_diameter);
    }
  }
}

TEST(RoomTest, PerceptionRangesAreHonoured) {
  Room::Options options;
  options.num_obstacles = 0;
  Room room(options);
  // Gap = centre distance - 1 m. Heading +x.
  std::vector<Eigen::Vector2d> obstacles = {
      Eigen::Vector2d(20 + 4.9, 20),      // ahead, gap 3.9: seen (view 4 m)
      Eigen::Vector2d(20 + 5.1, 20),      // ahead, gap 4.1: not seen
      Eigen::Vector2d(20 - 1.9, 20),      // behind, gap 0.9: seen (near 1 m all around)
      Eigen::Vector2d(20 - 2.1, 20),      // behind, gap 1.1: not seen
      Eigen::Vector2d(20, 20 + 3.0),      // at +90 deg, gap 2: seen (view is [-90, 90])
      Eigen::Vector2d(20 - 0.2, 20 + 2.5) // just behind +90 deg, gap ~1.5: not seen
  };
  room.SetState(Eigen::Vector2d(20, 20), 0.0, Eigen::Vector2d(1, 1), obstacles, obstacles);
  std::vector<int> seen;
  for (const dynamics::PerceivedObstacle& o : room.Perceive()) seen.push_back(o.index);
  EXPECT_THAT(seen, ::testing::UnorderedElementsAre(0, 2, 4));
  const Eigen::MatrixXd states = room.PerceivedStates();
  ASSERT_EQ(states.cols(), 3);
  EXPECT_NEAR(states(0, 0), 3.9, 1e-12);
  EXPECT_NEAR(states(1, 0), 0.0, 1e-12);
  // The figure's 3 m view is a parameter.
  options.view_range = 3.0;
  Room narrow(options);
  narrow.SetState(Eigen::Vector2d(20, 20), 0.0, Eigen::Vector2d(1, 1), obstacles, obstacles);
  EXPECT_EQ(narrow.Perceive().size(), 2u);
}

TEST(RoomTest, SameSeedSameEpisode) {
  auto run = [](std::uint64_t seed) {
    Room room;
    std::mt19937_64 rng(seed);
    room.Reset(&rng);
    std::vector<double> trace;
    std::uniform_real_distribution<double> turn(-DegreesToRadians(45), DegreesToRadians(45));
    while (room.outcome() == RoomOutcome::kRunning) {
      room.Step(turn(rng), &rng);
      trace.push_back(room.robot_position().x());
      trace.push_back(room.obstacles()[7].y());
    }
    trace.push_back(static_cast<double>(room.outcome()));
    return trace;
  };
  EXPECT_EQ(run(11), run(11));
  EXPECT_NE(run(11), run(12));
}

TEST(RoomTest, StartIsFreeAndBadTurnsThrow) {
  Room room;
  std::mt19937_64 rng(5);
  room.Reset(&rng);
  for (const Eigen::Vector2d& obstacle : room.obstacles()) {
    EXPECT_GE((obstacle - room.robot_position()).norm(), 1.0);
  }
  EXPECT_GE((room.goal() - room.robot_position()).norm(), room.options().min_start_goal_distance);
  EXPECT_THAT([&] { room.Step(DegreesToRadians(46.0), &rng); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("Room::Step(): turn is")));
  EXPECT_THAT([&] { room.Step(std::nan(""), &rng); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("Room::Step(): turn is")));
}

TEST(RoomTest, StraightWalkReachesGoalOrLeavesRoom) {
  Room::Options options;
  options.num_obstacles = 0;
  Room room(options);
  room.SetState(Eigen::Vector2d(10, 10), 0.0, Eigen::Vector2d(15.2, 10.5), {}, {});
  std::mt19937_64 rng(1);
  RoomOutcome outcome = RoomOutcome::kRunning;
  while (outcome == RoomOutcome::kRunning) outcome = room.Step(0.0, &rng);
  EXPECT_EQ(outcome, RoomOutcome::kReachedGoal);  // passes within 0.5 m of the goal
  room.SetState(Eigen::Vector2d(38, 10), 0.0, Eigen::Vector2d(5, 5), {}, {});
  EXPECT_EQ(room.Step(0.0, &rng), RoomOutcome::kRunning);
  EXPECT_EQ(room.Step(0.0, &rng), RoomOutcome::kLeftRoom);
}


TEST(RoomTest, ObstaclesRetargetWhenTheyArrive) {
  Room::Options options;
  options.num_obstacles = 0;
  Room room(options);
  const Eigen::Vector2d target(20.5, 20.0);
  room.SetState(Eigen::Vector2d(5, 5), 0.0, Eigen::Vector2d(35, 35), {Eigen::Vector2d(20, 20)},
                {target});
  std::mt19937_64 rng(4);
  room.Step(0.0, &rng);
  EXPECT_EQ(room.obstacles()[0], target);  // arrived (0.5 m < 1 m per cycle)
  EXPECT_NE(room.obstacle_targets()[0], target);
  EXPECT_TRUE((room.obstacle_targets()[0].array() >= 0.5).all() &&
              (room.obstacle_targets()[0].array() <= 39.5).all());
  // Then it heads for the new target at 1 m per cycle.
  const Eigen::Vector2d before = room.obstacles()[0];
  room.Step(0.0, &rng);
  EXPECT_NEAR((room.obstacles()[0] - before).norm(), 1.0, 1e-12);
}

// obstacle_motion = stop: one random target, then the obstacle stands on it; retarget (the
// default) moves on from the same start. Both from the same state and generator.
TEST(RoomTest, ObstacleMotionStopStandsOnTheTarget) {
  const Eigen::Vector2d start(20, 20);
  const Eigen::Vector2d target(22.5, 20.0);  // 2.5 m away: arrives on the third cycle
  std::vector<Eigen::Vector2d> paths[2];
  for (int stop = 0; stop < 2; ++stop) {
    Room::Options options;
    options.num_obstacles = 1;
    options.obstacle_motion = stop ? ObstacleMotion::kStop : ObstacleMotion::kRetarget;
    Room room(options);
    room.SetState(Eigen::Vector2d(5, 5), 0.0, Eigen::Vector2d(5, 35), {start}, {target});
    std::mt19937_64 rng(4);
    for (int k = 0; k < 8; ++k) {
      // The robot circles in place (turns of 45 deg on an 8-gon) far from the obstacle.
      ASSERT_EQ(room.Step(DegreesToRadians(45.0), &rng), RoomOutcome::kRunning);
      paths[stop].push_back(room.obstacles()[0]);
    }
    EXPECT_EQ(paths[stop][2], target) << "arrives after 2.5 m at 1 m per cycle";
    if (stop) {
      for (int k = 2; k < 8; ++k) EXPECT_EQ(paths[stop][static_cast<size_t>(k)], target) << k;
      EXPECT_EQ(room.obstacle_targets()[0], target);
    } else {
      EXPECT_NE(room.obstacle_targets()[0], target);
      for (int k = 3; k < 8; ++k) {
        EXPECT_NEAR((paths[stop][static_cast<size_t>(k)] - paths[stop][static_cast<size_t>(k - 1)]).norm(),
                    1.0, 1e-9)
            << "keeps moving at 1 m per cycle, cycle " << k;
      }
    }
  }
  EXPECT_EQ(paths[0][1], paths[1][1]);  // the same until the target
  ObstacleMotion motion;
  EXPECT_TRUE(FromString("stop", &motion));
  EXPECT_EQ(motion, ObstacleMotion::kStop);
  EXPECT_EQ(ToString(ObstacleMotion::kRetarget), "retarget");
  EXPECT_FALSE(FromString("wander", &motion));
  Room::Options bad;
  bad.obstacle_motion = static_cast<ObstacleMotion>(7);
  std::string error;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("obstacle_motion"), std::string::npos) << error;
}

TEST(RoomEpisodesTest, StraightToGoalAlwaysArrivesInAnEmptyRoom) {
  RoomRunOptions options;
  options.room.num_obstacles = 0;
  options.trials = 200;
  const dynamics::RoomSummary summary = RunRoomEpisodes(options, StraightToGoalPolicy());
  // It may leave the room while turning round near a wall (1 m per cycle, 45 deg per cycle:
  // a turning circle of about 2.6 m), but it never collides and never times out.
  EXPECT_EQ(summary.outcomes.at("collision"), 0);
  EXPECT_EQ(summary.outcomes.at("step-limit"), 0);
  EXPECT_GE(summary.success_rate, 0.9);
  EXPECT_EQ(summary.successes + summary.outcomes.at("left-room"), 200);
}

TEST(RoomEpisodesTest, BaselinesInThePapersRoom) {
  // The paper: "The success rate during exploration was close to zero." 250 obstacles in
  // 40 x 40 m leave a mean free path of about 1 / (0.156 m^-2 * 2 m) = 3.2 m, so going
  // straight to a goal >= 10 m away almost always collides too.
  RoomRunOptions options;
  options.trials = 300;
  for (bool moving : {false, true}) {
    options.room.moving_obstacles = moving;
    const dynamics::RoomSummary exploration = RunRoomEpisodes(options, ExplorationPolicy());
    const dynamics::RoomSummary straight = RunRoomEpisodes(options, StraightToGoalPolicy());
    std::printf("[ finding  ] %s obstacles, 300 trials seed 1:\n%s%s",
                moving ? "moving" : "static", exploration.BriefReport().c_str(),
                straight.BriefReport().c_str());
    EXPECT_LE(exploration.success_rate, 0.02);
    EXPECT_LE(straight.success_rate, 0.05);
    EXPECT_GT(straight.outcomes.at("collision"), 250);
    int total = 0;
    for (const auto& [name, count] : straight.outcomes) total += count;
    EXPECT_EQ(total, 300);
  }
}

TEST(RoomEpisodesTest, SameSeedSameResultsWhateverTheThreads) {
  RoomRunOptions options;
  options.trials = 60;
  options.num_traces = 3;
  const PotentialFieldPolicy policy;
  const dynamics::RoomSummary one = RunRoomEpisodes(options, policy);
  options.num_threads = 2;
  const dynamics::RoomSummary two = RunRoomEpisodes(options, policy);
  EXPECT_EQ(one.trial_outcomes, two.trial_outcomes);
  EXPECT_EQ(one.trial_steps, two.trial_steps);
  ASSERT_EQ(two.traces.size(), 3u);
  EXPECT_EQ(one.traces[2].path, two.traces[2].path);
  EXPECT_EQ(one.traces[0].path.cols(), one.traces[0].steps + 1);
  // The same rooms for every policy: trial k's goal and start do not depend on the policy.
  const dynamics::RoomSummary other = RunRoomEpisodes(options, ExplorationPolicy());
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(other.traces[k].goal, one.traces[k].goal);
    EXPECT_EQ(other.traces[k].path.col(0), one.traces[k].path.col(0));
  }
  options.seed = 2;
  EXPECT_NE(RunRoomEpisodes(options, policy).traces[0].goal, one.traces[0].goal);
}

TEST(RoomEpisodesTest, PoliciesAreClampedAndBadOptionsThrow) {
  Room room;
  std::mt19937_64 rng(1);
  room.Reset(&rng);
  FunctionRoomPolicy wild("wild", [](const Room&, std::mt19937_64*) { return 3.0; });
  EXPECT_DOUBLE_EQ(wild.Act(room, &rng), room.options().max_turn);
  FunctionRoomPolicy broken("broken", [](const Room&, std::mt19937_64*) { return std::nan(""); });
  EXPECT_EQ(broken.Act(room, &rng), 0.0);
  EXPECT_THAT([&] { wild.Act(room, nullptr); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("RoomPolicy::Act(): rng is null")));
  EXPECT_THAT([] { dynamics::MakeRoomPolicy("greedy"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("unknown policy 'greedy'")));
  RoomRunOptions options;
  options.trials = 0;
  EXPECT_THAT([&] { RunRoomEpisodes(options, wild); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("trials is 0")));
  ExplorationPolicy::Options exploration;
  exploration.change_probability = 2.0;
  EXPECT_THAT([&] { ExplorationPolicy unused(exploration); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("change_probability")));
  // The turn towards a direction, wrapped.
  EXPECT_NEAR(dynamics::TurnTowards(0.0, Eigen::Vector2d(0, 1)), dynamics::kPi / 2, 1e-15);
  EXPECT_NEAR(dynamics::TurnTowards(3.0, Eigen::Vector2d(1, 0)), -3.0, 1e-15);
  // Heading 3 rad, target bearing -pi + atan(0.01): raw difference -6.13 rad wraps to +0.15.
  EXPECT_NEAR(dynamics::TurnTowards(3.0, Eigen::Vector2d(-1, -0.01)),
              dynamics::kPi - 3.0 + std::atan(0.01), 1e-12);
}

}  // namespace
}  // namespace vfa
