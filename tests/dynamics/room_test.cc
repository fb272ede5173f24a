#include "vfa/dynamics/room.h"

#include <cmath>
#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace vfa {
namespace {

using dynamics::DegreesToRadians;
using dynamics::Room;
using dynamics::RoomOutcome;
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

}  // namespace
}  // namespace vfa
