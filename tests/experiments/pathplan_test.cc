// The path-planning experiment's pieces: V1 data and fit, the min-over-obstacles action value,
// the planner policy, the trial runner (seeding, threads, unavoidable collisions), the config.

#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "pathplan/pathplan.h"
#include "pathplan/pathplan_trials.h"
#include "pathplan/planner_policy.h"
#include "pathplan/v1_training.h"
#include "pathplan_small_config.h"
#include "vfa/dynamics/room_episodes.h"
#include "vfa/dynamics/room_policies.h"

namespace vfa::experiments::pathplan {
namespace {

using dynamics::DegreesToRadians;
using dynamics::kPi;
using dynamics::Room;
using dynamics::RoomOutcome;

// A small V1, trained once for all tests.
std::shared_ptr<const RbfNetwork> SmallV1() {
  static const std::shared_ptr<const RbfNetwork> v1 = [] {
    const Room::Options room;
    return std::make_shared<const RbfNetwork>(
        FitV1(room, MakeV1Data(room, SmallV1Data()), SmallV1Fit()).network);
  }();
  return v1;
}

TEST(V1DataTest, LabelsFollowEquationTwoAndAreDeterministic) {
  V1DataOptions options;
  options.start_states = 200;
  options.rollouts = 3;
  const Room::Options room;
  const V1Data a = MakeV1Data(room, options);
  const V1Data b = MakeV1Data(room, options);
  ASSERT_EQ(a.points.cols(), a.labels.size());
  EXPECT_EQ(a.points, b.points);
  EXPECT_EQ(a.labels, b.labels);
  EXPECT_EQ(a.rollouts, 600);
  const int half = static_cast<int>(a.points.cols()) / 2;  // mirrored second half
  for (int i = 0; i < a.points.cols(); ++i) {
    const double label = a.labels(i);
    // 0 (never reached), gamma^k with 1 <= k <= horizon, or 1 for a target state, which is
    // not perceived.
    const double gap = a.points(0, i);
    const double angle = a.points(1, i);
    const bool perceived =
        gap <= room.near_range || (gap <= room.view_range && std::abs(angle) <= room.view_half_angle);
    if (label == 1.0) {
      EXPECT_FALSE(perceived) << "d " << gap << " alpha " << angle;
    } else if (label != 0.0) {
      EXPECT_TRUE(perceived);
      const double k = std::log(label) / std::log(options.gamma);
      EXPECT_NEAR(k, std::round(k), 1e-9);
      EXPECT_GE(std::round(k), 1);
      EXPECT_LE(std::round(k), options.horizon);
    }
    if (a.points(0, i) < 0.0) {
      EXPECT_EQ(label, 0.0) << "a collision never reaches the target";
    }
    if (i < half) {
      EXPECT_EQ(a.points(0, half + i), a.points(0, i));
      EXPECT_NEAR(std::remainder(a.points(1, half + i) + a.points(1, i), 2 * kPi), 0.0, 1e-12);
      EXPECT_EQ(a.labels(half + i), label);
    }
  }
  options.labels = "guess";
  EXPECT_THROW(MakeV1Data(room, options), std::invalid_argument);
}

TEST(V1FitTest, RanksHeadOnBelowBehind) {
  const RbfNetwork& v1 = *SmallV1();
  // The check: an obstacle dead ahead at 1.5 m is worse than one behind at 1.5 m.
  EXPECT_LT(EvaluateV1(v1, 1.5, 0.0) + 0.05, EvaluateV1(v1, 1.5, kPi));
  // Closer ahead is worse; a collision is worth (almost) nothing.
  EXPECT_LT(EvaluateV1(v1, 0.3, 0.0), EvaluateV1(v1, 3.0, 0.0));
  EXPECT_LT(EvaluateV1(v1, -0.5, 0.0), 0.15);
  // Symmetrised in alpha, and the raw network nearly so (mirrored data).
  EXPECT_DOUBLE_EQ(EvaluateV1(v1, 1.0, 0.6), EvaluateV1(v1, 1.0, -0.6));
  EXPECT_NEAR(v1.Evaluate(Eigen::Vector2d(1.0, 0.6)), v1.Evaluate(Eigen::Vector2d(1.0, -0.6)), 0.15);
}

TEST(V1TableTest, MatchesTheNetwork) {
  const RbfNetwork& v1 = *SmallV1();
  const V1Table table(v1, -1.0, 10.0, V1Table::kDistanceStep,
                      DegreesToRadians(V1Table::kAngleStepDegrees));
  double worst = 0.0;
  double worst_gap = 0.0;
  double worst_angle = 0.0;
  std::mt19937_64 rng(3);
  // Gaps >= 0: the planner detects collisions geometrically, V1 only sees free successors.
  std::uniform_real_distribution<double> d(0.0, 5.0);
  std::uniform_real_distribution<double> a(-kPi, kPi);
  for (int i = 0; i < 2000; ++i) {
    const double gap = d(rng);
    const double angle = a(rng);
    const double error = std::abs(table(gap, angle) - EvaluateV1(v1, gap, angle));
    if (error > worst) {
      worst = error;
      worst_gap = gap;
      worst_angle = angle;
    }
  }
  EXPECT_LT(worst, 0.01) << "at d = " << worst_gap << " m, alpha = " << worst_angle << " rad";
}

PlannerOptions OneStep() {  // the paper's rule: one step, no survival check, no memory
  PlannerOptions o;
  o.depth = 1;
  o.survival_depth = 0;
  o.memory = 0;
  o.prediction = "static";
  return o;
}

// The robot at (20, 20) heading +x, `ahead` in front of it, and obstacles 1.9 m around its
// left successor (45 deg turn) over headings 0..112.5 deg: every second step from there ends
// within 1 m of one, while the right turn keeps a free continuation.
std::vector<PredictedObstacle> DeadEndOnTheLeft(const Eigen::Vector2d& ahead) {
  const Eigen::Vector2d left(20.0 + std::sqrt(0.5), 20.0 + std::sqrt(0.5));
  std::vector<PredictedObstacle> obstacles{{ahead, ahead}};
  for (int i = 0; i <= 5; ++i) {
    const double a = DegreesToRadians(22.5 * i);
    const Eigen::Vector2d p = left + 1.9 * Eigen::Vector2d(std::cos(a), std::sin(a));
    obstacles.push_back({p, p});
  }
  return obstacles;
}

TEST(ObstacleMinValueTest, CollisionsGoalAndWalls) {
  const RbfNetwork& v1 = *SmallV1();
  const Room::Options room;
  const Eigen::Vector2d robot(20.0, 20.0);
  const Eigen::Vector2d ahead(21.6, 20.0);  // gap 0.6 m dead ahead: straight on collides
  const ObstacleMinValue q(v1, nullptr, room, OneStep(), robot, 0.0, Eigen::Vector2d(5.0, 5.0),
                           {{ahead, ahead}});
  Eigen::MatrixXd turns(1, 3);
  turns << 0.0, DegreesToRadians(45.0), -DegreesToRadians(45.0);
  Eigen::VectorXd values;
  q.Values(turns, &values);
  EXPECT_LT(values(0), 0.0);  // doomed
  EXPECT_GE(values(1), 0.0);
  EXPECT_GE(values(2), 0.0);
  EXPECT_EQ(q.ObstacleValue(0.0), 0.0);
  EXPECT_GT(q.ObstacleValue(DegreesToRadians(45.0)), 0.0);

  // The goal 0.9 m ahead: reached this cycle, best possible.
  const ObstacleMinValue goal(v1, nullptr, room, OneStep(), robot, 0.0,
                              Eigen::Vector2d(20.9, 20.0), {});
  goal.Values(turns, &values);
  EXPECT_EQ(values(0), ObstacleMinValue::kReachGoal);

  // Facing the wall 0.8 m away: straight on leaves the room.
  const ObstacleMinValue wall(v1, nullptr, room, OneStep(), Eigen::Vector2d(39.2 - 0.5, 20.0), 0.0,
                              Eigen::Vector2d(5.0, 5.0), {});
  wall.Values(turns, &values);
  EXPECT_LT(values(0), 0.0);

  // A dead end after turning left (DeadEndOnTheLeft). One step cannot tell; two cycles of
  // lookahead can.
  const std::vector<PredictedObstacle> obstacles = DeadEndOnTheLeft(ahead);
  PlannerOptions two = OneStep();
  const ObstacleMinValue shallow(v1, nullptr, room, two, robot, 0.0, Eigen::Vector2d(5.0, 5.0),
                                 obstacles);
  shallow.Values(turns, &values);
  EXPECT_GE(values(1), 0.0);
  two.depth = 2;
  const ObstacleMinValue deep(v1, nullptr, room, two, robot, 0.0, Eigen::Vector2d(5.0, 5.0),
                              obstacles);
  deep.Values(turns, &values);
  EXPECT_LT(values(0), values(1));  // colliding now is worse than colliding next cycle
  EXPECT_LT(values(1), 0.0);
  EXPECT_GE(values(2), 0.0);
}

// The same dead end as above, seen by the one-step rule with the survival check: the left turn
// has no free continuation even one cycle long, so it is doomed (but ranked above colliding
// now), and a check that runs out of budget does not doom it.
TEST(ObstacleMinValueTest, SurvivalCheckDoomsADeadEnd) {
  const RbfNetwork& v1 = *SmallV1();
  const Room::Options room;
  const Eigen::Vector2d robot(20.0, 20.0);
  const Eigen::Vector2d ahead(21.6, 20.0);
  const std::vector<PredictedObstacle> obstacles = DeadEndOnTheLeft(ahead);
  Eigen::MatrixXd turns(1, 3);
  turns << 0.0, DegreesToRadians(45.0), -DegreesToRadians(45.0);
  Eigen::VectorXd values;
  PlannerOptions options = OneStep();
  options.survival_depth = 3;
  const ObstacleMinValue checked(v1, nullptr, room, options, robot, 0.0, Eigen::Vector2d(5.0, 5.0),
                                 obstacles);
  checked.Values(turns, &values);
  EXPECT_LT(values(0), values(1));  // colliding now is worse than having no way on
  EXPECT_LT(values(1), 0.0);
  EXPECT_GE(values(2), 0.0);        // the right turn's way stays open
  EXPECT_EQ(checked.ObstacleValue(DegreesToRadians(45.0)), 0.0);

  options.survival_budget = 1;  // the first node exhausts it: unknown, not doomed
  const ObstacleMinValue unknown(v1, nullptr, room, options, robot, 0.0,
                                 Eigen::Vector2d(5.0, 5.0), obstacles);
  unknown.Values(turns, &values);
  EXPECT_GE(values(1), 0.0);

  // A free room: the check dooms nothing, and the values equal those without it.
  const ObstacleMinValue plain(v1, nullptr, room, OneStep(), robot, 0.0,
                               Eigen::Vector2d(5.0, 5.0), {{ahead, ahead}});
  Eigen::VectorXd plain_values;
  options.survival_budget = 2000;
  const ObstacleMinValue open_checked(v1, nullptr, room, options, robot, 0.0,
                                      Eigen::Vector2d(5.0, 5.0), {{ahead, ahead}});
  open_checked.Values(turns, &values);
  plain.Values(turns, &plain_values);
  EXPECT_EQ(values(1), plain_values(1));
  EXPECT_EQ(values(2), plain_values(2));
}

// planner.memory: an obstacle that drops out of view stays known for `memory` cycles.
TEST(PlannerPolicyTest, MemoryKeepsObstaclesOutOfView) {
  Room::Options options;
  options.num_obstacles = 1;
  options.moving_obstacles = false;
  Room room(options);
  const Eigen::Vector2d obstacle(23.0, 20.0);  // 2 m gap dead ahead
  const double turn = DegreesToRadians(45.0);
  for (int memory : {0, 1, 5}) {
    room.SetState(Eigen::Vector2d(20.0, 20.0), 0.0, Eigen::Vector2d(5.0, 35.0), {obstacle},
                  {obstacle});
    PlannerOptions planner;
    planner.memory = memory;
    ValueFunctionPolicy policy(SmallV1(), planner);
    policy.Reset();
    std::mt19937_64 rng(1);
    std::vector<size_t> known;
    for (int step = 0; step < 4; ++step) {
      known.push_back(policy.Predict(room).size());
      room.Step(turn, &rng);  // turning left: the obstacle leaves the view after two cycles
    }
    EXPECT_EQ(known[0], 1u);
    EXPECT_EQ(known[1], 1u);  // still perceived (-62 deg, gap 1.4 m)
    EXPECT_EQ(known[2], memory >= 1 ? 1u : 0u) << "memory " << memory;
    EXPECT_EQ(known[3], memory >= 2 ? 1u : 0u) << "memory " << memory;
  }
  PlannerOptions remembered;
  remembered.memory = 5;
  ValueFunctionPolicy policy(SmallV1(), remembered);
  room.SetState(Eigen::Vector2d(20.0, 20.0), 0.0, Eigen::Vector2d(5.0, 35.0), {obstacle},
                {obstacle});
  policy.Reset();
  std::mt19937_64 rng(1);
  policy.Predict(room);
  room.Step(turn, &rng);
  room.Step(turn, &rng);
  const std::vector<PredictedObstacle> out_of_view = policy.Predict(room);
  ASSERT_EQ(out_of_view.size(), 1u);
  EXPECT_NEAR((out_of_view[0].start - obstacle).norm(), 0.0, 1e-9);  // standing: it stays put
  EXPECT_NEAR((out_of_view[0].end - obstacle).norm(), 0.0, 1e-9);
}

TEST(PlannerPolicyTest, ConstantVelocityPredictsTheLastDisplacement) {
  Room::Options options;
  options.num_obstacles = 1;
  Room room(options);
  const Eigen::Vector2d obstacle(22.0, 20.0);
  const Eigen::Vector2d target(22.0, 30.0);  // moving +y, 1 m per cycle
  room.SetState(Eigen::Vector2d(20.0, 20.0), 0.0, Eigen::Vector2d(5.0, 5.0), {obstacle}, {target});
  ValueFunctionPolicy policy(SmallV1(), PlannerOptions());
  policy.Reset();
  std::vector<PredictedObstacle> first = policy.Predict(room);
  ASSERT_EQ(first.size(), 1u);
  EXPECT_NEAR((first[0].end - first[0].start).norm(), 0.0, 1e-12);  // first sight: static
  std::mt19937_64 rng(1);
  room.Step(0.0, &rng);
  std::vector<PredictedObstacle> second = policy.Predict(room);
  ASSERT_EQ(second.size(), 1u);
  EXPECT_NEAR((second[0].start - Eigen::Vector2d(22.0, 21.0)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((second[0].end - Eigen::Vector2d(22.0, 22.0)).norm(), 0.0, 1e-9);

  PlannerOptions bad;
  bad.prediction = "psychic";
  EXPECT_THROW(ValueFunctionPolicy(SmallV1(), bad), std::invalid_argument);
  bad = PlannerOptions();
  bad.depth = 0;
  EXPECT_THROW(ValueFunctionPolicy(SmallV1(), bad), std::invalid_argument);
  bad = PlannerOptions();
  bad.survival_depth = 9;  // doomed scores would reach the surviving ones
  EXPECT_THROW(ValueFunctionPolicy(SmallV1(), bad), std::invalid_argument);
  bad = PlannerOptions();
  bad.memory = -1;
  EXPECT_THROW(ValueFunctionPolicy(SmallV1(), bad), std::invalid_argument);
  EXPECT_THROW(ValueFunctionPolicy(nullptr, PlannerOptions()), std::invalid_argument);
}

TEST(PathplanTrialsTest, UnavoidableCollisions) {
  Room::Options options;
  options.moving_obstacles = false;
  Room room(options);
  std::vector<Eigen::Vector2d> ring;
  for (int i = 0; i < 12; ++i) {
    const double a = 2 * kPi * i / 12;
    ring.emplace_back(20.0 + 1.6 * std::cos(a), 20.0 + 1.6 * std::sin(a));
  }
  room.SetState(Eigen::Vector2d(20.0, 20.0), 0.0, Eigen::Vector2d(5.0, 5.0), ring, ring);
  std::mt19937_64 rng(1);
  EXPECT_TRUE(CollisionUnavoidable(room, rng, 40));
  const Eigen::Vector2d ahead(21.6, 20.0);
  room.SetState(Eigen::Vector2d(20.0, 20.0), 0.0, Eigen::Vector2d(5.0, 5.0), {ahead}, {ahead});
  EXPECT_FALSE(CollisionUnavoidable(room, rng, 40));
  EXPECT_TRUE(CollisionUnavoidable(room, rng, 1));  // straight on only
}

TEST(PathplanTrialsTest, DoomedStarts) {
  Room::Options options;
  options.moving_obstacles = false;
  Room room(options);
  std::mt19937_64 rng(1);
  // Facing the wall 0.3 m away: every turn of the first cycle leaves the room.
  room.SetState(Eigen::Vector2d(39.2, 20.0), 0.0, Eigen::Vector2d(5.0, 5.0), {}, {});
  EXPECT_TRUE(StartDoomed(room, rng, 9, 1));
  EXPECT_TRUE(StartDoomed(room, rng, 9, 4));
  // 3 m from the wall: turning hard (45 deg per cycle) clears it; straight on leaves.
  room.SetState(Eigen::Vector2d(37.0, 20.0), 0.0, Eigen::Vector2d(5.0, 5.0), {}, {});
  EXPECT_FALSE(StartDoomed(room, rng, 9, 4));
  EXPECT_TRUE(StartDoomed(room, rng, 1, 4));
  EXPECT_FALSE(StartDoomed(room, rng, 9, 0));  // no cycles checked: never doomed
  // Inside a closed ring of obstacles: every continuation collides within a few cycles.
  std::vector<Eigen::Vector2d> ring;
  for (int i = 0; i < 16; ++i) {
    const double a = 2 * kPi * i / 16;
    ring.emplace_back(20.0 + 2.2 * std::cos(a), 20.0 + 2.2 * std::sin(a));
  }
  room.SetState(Eigen::Vector2d(20.0, 20.0), 0.0, Eigen::Vector2d(5.0, 5.0), ring, ring);
  EXPECT_TRUE(StartDoomed(room, rng, 9, 4));
  EXPECT_FALSE(StartDoomed(room, rng, 9, 1));  // the first cycle alone is free
}

TEST(PathplanTrialsTest, SameRoomsAsTheRoomRunner) {
  for (bool moving : {false, true}) {
    PathplanRunOptions options;
    options.run.room.moving_obstacles = moving;
    options.run.trials = 40;
    options.run.seed = 11;
    const dynamics::StraightToGoalPolicy straight;
    const PathplanSummary ours = RunPathplanTrials(options, straight);
    const dynamics::RoomSummary theirs = dynamics::RunRoomEpisodes(options.run, straight);
    EXPECT_EQ(ours.trial_outcomes, theirs.trial_outcomes);
    EXPECT_EQ(ours.trial_steps, theirs.trial_steps);
    EXPECT_EQ(ours.successes, theirs.successes);
  }
}

TEST(PathplanTrialsTest, SameSeedSameResultsWhateverTheThreads) {
  PathplanRunOptions options;
  options.run.room.moving_obstacles = true;
  options.run.trials = 24;
  options.run.seed = 5;
  PlannerOptions planner;
  planner.depth = 2;
  const ValueFunctionPolicy policy(SmallV1(), planner);
  options.run.num_threads = 1;
  const PathplanSummary one = RunPathplanTrials(options, policy);
  options.run.num_threads = 3;
  const PathplanSummary three = RunPathplanTrials(options, policy);
  EXPECT_EQ(one.trial_outcomes, three.trial_outcomes);
  EXPECT_EQ(one.trial_steps, three.trial_steps);
  EXPECT_EQ(one.trial_unavoidable, three.trial_unavoidable);
  // Replaying one trial (the animation) gives the same episode, now with obstacle frames.
  PathplanRunOptions replay = options;
  replay.first_trial = 7;
  replay.run.trials = 1;
  replay.run.num_traces = 1;
  replay.frame_traces = 1;
  const PathplanSummary seven = RunPathplanTrials(replay, policy);
  EXPECT_EQ(seven.trial_outcomes[0], one.trial_outcomes[7]);
  EXPECT_EQ(seven.trial_steps[0], one.trial_steps[7]);
  ASSERT_EQ(seven.traces.size(), 1u);
  EXPECT_EQ(seven.traces[0].obstacles.size(), seven.traces[0].robot.size());
  EXPECT_EQ(seven.traces[0].robot.size(), static_cast<size_t>(one.trial_steps[7] + 1));
  options.run.trials = 0;
  EXPECT_THROW(RunPathplanTrials(options, policy), std::invalid_argument);
}

// A reduced configuration reaches a stated success rate on seeded trials (tuning seeds, not
// the evaluation seed 1): static in the paper's room; dynamic with 50 obstacles, where the
// paper's 250 leave even an oracle planner below 20% (docs/pathplan.md).
TEST(PathplanTrialsTest, ReducedConfigurationSucceeds) {
  const PlannerOptions planner;  // the defaults: depth 3, survival check, memory
  const ValueFunctionPolicy policy(SmallV1(), planner);
  PathplanRunOptions options;
  options.run.trials = 60;
  options.run.seed = 1000;
  options.run.num_threads = 2;
  options.run.room.moving_obstacles = false;
  const PathplanSummary stat = RunPathplanTrials(options, policy);
  const PathplanSummary stat_straight =
      RunPathplanTrials(options, dynamics::StraightToGoalPolicy());
  std::printf("static: %s\n", stat.BriefReport().c_str());
  // Measured (Release, this seed): 59/60 = 0.98 (57/60 before the survival check and memory);
  // straight: a few percent.
  EXPECT_GE(stat.success_rate, 0.8) << stat.BriefReport();
  EXPECT_GE(stat.success_rate, stat_straight.success_rate + 0.4);
  options.run.room.moving_obstacles = true;
  options.run.room.num_obstacles = 50;
  const PathplanSummary dyn = RunPathplanTrials(options, policy);
  const PathplanSummary dyn_straight = RunPathplanTrials(options, dynamics::StraightToGoalPolicy());
  std::printf("dynamic, 50 obstacles: %s\n", dyn.BriefReport().c_str());
  // Measured (Release, this seed): 26/60 = 0.43 against straight 7/60 = 0.12.
  EXPECT_GE(dyn.success_rate, 0.3) << dyn.BriefReport();
  EXPECT_GE(dyn.success_rate, dyn_straight.success_rate + 0.2) << dyn_straight.BriefReport();
}

TEST(PathplanConfigTest, BadOptionsGiveClearErrors) {
  PathplanConfig config;
  std::string error;
  EXPECT_TRUE(config.IsValid(&error)) << error;
  config.obstacles = "some";
  EXPECT_FALSE(config.IsValid(&error));
  EXPECT_NE(error.find("obstacles is 'some'"), std::string::npos);
  config = PathplanConfig();
  config.baselines = "straight,teleport";
  EXPECT_FALSE(config.IsValid(&error));
  EXPECT_NE(error.find("teleport"), std::string::npos);
  config = PathplanConfig();
  config.planner.goal_term = "hope";
  EXPECT_FALSE(config.IsValid(&error));
  EXPECT_NE(error.find("goal_term"), std::string::npos);
  config = PathplanConfig();
  config.data.labels = "greedy";
  config.data.greedy_epsilon = 2.0;
  EXPECT_FALSE(config.IsValid(&error));
  EXPECT_NE(error.find("greedy_epsilon is 2"), std::string::npos) << error;
  config = PathplanConfig();
  config.fit.refit = "hot";
  EXPECT_FALSE(config.IsValid(&error));
  EXPECT_NE(error.find("refit is 'hot'"), std::string::npos) << error;
  config = PathplanConfig();
  config.room.obstacle_motion = "wander";
  EXPECT_FALSE(config.IsValid(&error));
  EXPECT_NE(error.find("obstacle_motion is 'wander'"), std::string::npos) << error;
  config = PathplanConfig();
  config.data.gamma = 1.5;
  EXPECT_FALSE(config.IsValid(&error));
  EXPECT_THROW(RunPathplan(config, "/tmp/unused", ""), std::invalid_argument);
}

}  // namespace
}  // namespace vfa::experiments::pathplan
