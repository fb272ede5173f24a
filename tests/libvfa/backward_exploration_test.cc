#include "vfa/backward_exploration.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "backward_exploration_systems.h"

namespace vfa {
namespace {

using testing_systems::AtOrigin;
using testing_systems::Fall;
using testing_systems::ForwardOnly;
using testing_systems::ShiftDynamics;

TEST(BackwardExplorationTest, LabelsAreGammaToTheStepsOnAKnownSystem) {
  // x+ = x - 1 (the action is fixed at -1): from the target 0 the k-th predecessor is k, so the
  // label of the state x is gamma^x; the box [0, 10.5] ends every trajectory after 10 steps.
  ShiftDynamics dynamics(1, -1.0, -1.0);
  BackwardExploration::Options options;
  options.num_trajectories = 3;
  options.max_steps = 50;
  options.gamma = 0.9;
  options.state_box = Box(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Constant(1, 10.5));
  LabelledPatterns patterns;
  const BackwardExploration::Summary summary =
      BackwardExploration(options).Run(dynamics, AtOrigin(1), nullptr, &patterns);
  ASSERT_EQ(patterns.size(), 3 * 11);
  EXPECT_EQ(summary.trajectories, 3);
  EXPECT_EQ(summary.kept_trajectories, 3);
  EXPECT_EQ(summary.ended_left_box, 3);
  EXPECT_EQ(summary.steps, 30);
  EXPECT_EQ(summary.longest_kept, 10);
  for (int j = 0; j < patterns.size(); ++j) {
    EXPECT_DOUBLE_EQ(patterns.states(0, j), patterns.steps(j));
    EXPECT_DOUBLE_EQ(patterns.values(j), std::pow(0.9, patterns.states(0, j)));
    EXPECT_EQ(patterns.trajectory(j), j / 11);
  }
}

TEST(BackwardExplorationTest, EachPatternIsOneStepBeforeTheNextAndActionsPersist) {
  // x+ = x + a, a in [-1, 1]^2. Consecutive patterns of a trajectory differ by one action;
  // with persistence 1 every step uses the first action (a straight line), with kRandom they vary.
  ShiftDynamics dynamics(2, -1.0, 1.0);
  for (const auto policy : {BackwardExploration::ActionPolicy::kPersistent,
                            BackwardExploration::ActionPolicy::kRandom}) {
    BackwardExploration::Options options;
    options.num_trajectories = 5;
    options.max_steps = 20;
    options.gamma = 0.95;
    options.action_policy = policy;
    options.persistence = 1.0;
    LabelledPatterns p;
    const auto summary = BackwardExploration(options).Run(dynamics, AtOrigin(2), nullptr, &p);
    ASSERT_EQ(p.size(), 5 * 21);
    EXPECT_EQ(summary.ended_max_steps, 5);
    int direction_changes = 0;
    for (int j = 1; j < p.size(); ++j) {
      if (p.trajectory(j) != p.trajectory(j - 1)) continue;
      EXPECT_EQ(p.steps(j), p.steps(j - 1) + 1);
      EXPECT_DOUBLE_EQ(p.values(j), std::pow(0.95, p.steps(j)));
      const Eigen::Vector2d step = p.states.col(j) - p.states.col(j - 1);
      EXPECT_LE(step.cwiseAbs().maxCoeff(), 1.0);
      if (p.steps(j) >= 2) {
        const Eigen::Vector2d before = p.states.col(j - 1) - p.states.col(j - 2);
        if ((step - before).norm() > 1e-12) ++direction_changes;
      }
    }
    if (policy == BackwardExploration::ActionPolicy::kPersistent) {
      EXPECT_EQ(direction_changes, 0);
    } else {
      EXPECT_EQ(direction_changes, 5 * 19);
    }
  }
}

TEST(BackwardExplorationTest, AnActionSetLimitsEveryStepToItsColumns) {
  // x+ = x + a: every backward step is minus one of the set's actions, and all of them occur.
  ShiftDynamics dynamics(2, -1.0, 1.0);
  BackwardExploration::Options options;
  options.num_trajectories = 20;
  options.max_steps = 20;
  options.action_policy = BackwardExploration::ActionPolicy::kRandom;
  options.action_set.resize(2, 3);
  options.action_set << 1.0, -0.5, 0.25,
                        0.0, 1.0, -1.0;
  LabelledPatterns p;
  BackwardExploration(options).Run(dynamics, AtOrigin(2), nullptr, &p);
  std::vector<int> used(3, 0);
  for (int j = 1; j < p.size(); ++j) {
    if (p.trajectory(j) != p.trajectory(j - 1)) continue;
    const Eigen::Vector2d action = p.states.col(j - 1) - p.states.col(j);
    int match = -1;
    for (int c = 0; c < 3; ++c) {
      if ((action - options.action_set.col(c)).norm() < 1e-12) match = c;
    }
    ASSERT_GE(match, 0) << "step " << action.transpose() << " is not in the set";
    ++used[match];
  }
  for (int c = 0; c < 3; ++c) EXPECT_GT(used[c], 50) << "column " << c;
  // Columns outside the bounds, the wrong size, or OU actions are refused.
  options.action_set(0, 0) = 2.0;
  EXPECT_THROW(BackwardExploration(options).Run(dynamics, AtOrigin(2), nullptr, &p),
               std::invalid_argument);
  options.action_set = Eigen::MatrixXd::Zero(3, 2);
  EXPECT_THROW(BackwardExploration(options).Run(dynamics, AtOrigin(2), nullptr, &p),
               std::invalid_argument);
  options.action_set = Eigen::MatrixXd::Zero(2, 2);
  options.action_policy = BackwardExploration::ActionPolicy::kOrnsteinUhlenbeck;
  EXPECT_THROW(BackwardExploration{options}, std::invalid_argument);
}

TEST(BackwardExplorationTest, ReachRegionKeepsOnlyTrajectoriesThatEnterIt) {
  // 1-D, a in [-1, 1]: x = -sum a. Keep trajectories that reach x >= 3 within 6 steps; with
  // stop_at_reach_region they end at the first such state.
  ShiftDynamics dynamics(1, -1.0, 1.0);
  BackwardExploration::Options options;
  options.num_trajectories = 200;
  options.max_steps = 6;
  options.persistence = 0.5;
  options.reach_region = Box(Eigen::VectorXd::Constant(1, 3.0), Eigen::VectorXd::Constant(1, 1e9));
  options.stop_at_reach_region = true;
  LabelledPatterns p;
  const auto summary = BackwardExploration(options).Run(dynamics, AtOrigin(1), nullptr, &p);
  EXPECT_GT(summary.kept_trajectories, 0);
  EXPECT_LT(summary.kept_trajectories, 200);
  EXPECT_EQ(summary.ended_in_reach_region, summary.kept_trajectories);
  for (int j = 0; j < p.size(); ++j) {
    const bool last = j + 1 == p.size() || p.trajectory(j + 1) != p.trajectory(j);
    EXPECT_EQ(p.states(0, j) >= 3.0, last) << "pattern " << j;
  }
}

TEST(BackwardExplorationTest, NoPredecessorAndFilterEndTrajectories) {
  // Predecessors beyond x = 4.5 do not exist: with a = -1 each trajectory stops at 4.
  ShiftDynamics dynamics(1, -1.0, -1.0, 4.5);
  BackwardExploration::Options options;
  options.num_trajectories = 2;
  options.max_steps = 100;
  LabelledPatterns p;
  auto summary = BackwardExploration(options).Run(dynamics, AtOrigin(1), nullptr, &p);
  EXPECT_EQ(summary.ended_no_predecessor, 2);
  EXPECT_EQ(p.size(), 2 * 5);
  // A filter rejecting x > 2.5 ends them earlier, counted as leaving the box.
  summary = BackwardExploration(options).Run(
      dynamics, AtOrigin(1), [](CRef x) { return x(0) <= 2.5; }, &p);
  EXPECT_EQ(summary.ended_left_box, 2);
  EXPECT_EQ(p.size(), 2 * 3);
}

TEST(BackwardExplorationTest, RetriesRedrawActionsInsteadOfEndingTrajectories) {
  // 1-D, a in [-1, 1], box x >= 0 from the target 0: the first backward action leaves the box
  // with probability 1/2, so without retries most trajectories end early; with retries every
  // trajectory reaches max_steps and never leaves the box.
  ShiftDynamics dynamics(1, -1.0, 1.0);
  BackwardExploration::Options options;
  options.num_trajectories = 40;
  options.max_steps = 20;
  options.action_policy = BackwardExploration::ActionPolicy::kRandom;
  options.state_box = Box(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Constant(1, 100.0));
  LabelledPatterns p;
  auto summary = BackwardExploration(options).Run(dynamics, AtOrigin(1), nullptr, &p);
  EXPECT_GT(summary.ended_left_box, 20);
  EXPECT_EQ(summary.retries, 0);
  options.retries = 40;
  summary = BackwardExploration(options).Run(dynamics, AtOrigin(1), nullptr, &p);
  EXPECT_EQ(summary.ended_max_steps, 40);
  EXPECT_GT(summary.retries, 40);
  EXPECT_EQ(p.size(), 40 * 21);
  EXPECT_GE(p.states.minCoeff(), 0.0);
}

TEST(BackwardExplorationTest, BacktrackingEscapesDeadEnds) {
  // 2-D "height and vertical speed" like the aircraft: x = (h, v), x+ = (h + v+, v + a) with
  // a in [-1, 1]; backwards h = h+ - v+ does not depend on the action, so once v > h no action
  // keeps h >= 0 and retries cannot help. Backtracking one step lets every trajectory reach
  // max_steps inside the box.
  const Fall fall;
  BackwardExploration::Options options;
  options.num_trajectories = 30;
  options.max_steps = 15;
  options.action_policy = BackwardExploration::ActionPolicy::kRandom;
  options.retries = 10;
  options.state_box = Box(Eigen::Vector2d(0.0, -1e3), Eigen::Vector2d(1e3, 1e3));
  LabelledPatterns p;
  auto summary = BackwardExploration(options).Run(fall, AtOrigin(2), nullptr, &p);
  EXPECT_LT(summary.ended_max_steps, 30);
  EXPECT_EQ(summary.backtracks, 0);
  options.backtrack_steps = 1;
  options.max_backtracks = 1000;
  summary = BackwardExploration(options).Run(fall, AtOrigin(2), nullptr, &p);
  EXPECT_EQ(summary.ended_max_steps, 30);
  EXPECT_GT(summary.backtracks, 0);
  ASSERT_EQ(p.size(), 30 * 16);
  for (int j = 1; j < p.size(); ++j) {
    if (p.trajectory(j) != p.trajectory(j - 1)) continue;
    // Each pattern is the exact predecessor of the one before it (for some admissible action).
    EXPECT_NEAR(p.states(0, j), p.states(0, j - 1) - p.states(1, j - 1), 1e-12);
    EXPECT_LE(std::abs(p.states(1, j - 1) - p.states(1, j)), 1.0);
    EXPECT_GE(p.states(0, j), 0.0);
  }
}

// Fall with |v| <= 1.5, heights >= 0 and the bias region h >= 60: random actions, no retries.
BackwardExploration::Options FallClimbOptions(int trajectories, int max_steps) {
  BackwardExploration::Options options;
  options.num_trajectories = trajectories;
  options.max_steps = max_steps;
  options.action_policy = BackwardExploration::ActionPolicy::kRandom;
  options.state_box = Box(Eigen::Vector2d(0.0, -1.5), Eigen::Vector2d(1e3, 1.5));
  options.bias_region = Box(Eigen::Vector2d(60.0, -1.5), Eigen::Vector2d(1e3, 1.5));
  return options;
}

// Pattern i is the Fall successor of pattern j under an admissible action (|a| <= 1).
bool IsFallSuccessor(const LabelledPatterns& p, int i, int j) {
  return std::abs(p.states(0, i) - p.states(0, j) - p.states(1, i)) < 1e-9 &&
         std::abs(p.states(1, i) - p.states(1, j)) <= 1.0;
}

TEST(BackwardExplorationTest, RestartsFromLabelledStatesReachFartherWithConsistentLabels) {
  // The Fall system with |v| <= 1.5 and no retries or backtracking: trajectories from the
  // target die when h - v < 0 and climb slowly. Restarting from the labelled state closest to
  // h >= 60 grows the population up there; every pattern with k > 0 has a pattern with k - 1
  // that is its successor under an admissible action, and its label is gamma^k.
  const Fall fall;
  BackwardExploration::Options options = FallClimbOptions(300, 150);
  options.gamma = 0.97;
  LabelledPatterns p;
  auto summary = BackwardExploration(options).Run(fall, AtOrigin(2), nullptr, &p);
  const double highest_without = p.states.row(0).maxCoeff();
  EXPECT_EQ(summary.restarts, 0);
  options.restart_probability = 0.9;
  summary = BackwardExploration(options).Run(fall, AtOrigin(2), nullptr, &p);
  const double highest_with = p.states.row(0).maxCoeff();
  std::printf("highest h: %.2f without restarts, %.2f with %d restarts\n", highest_without,
              highest_with, summary.restarts);
  EXPECT_GT(summary.restarts, 200);
  EXPECT_GT(highest_with, 2.0 * highest_without);
  for (int j = 0; j < p.size(); ++j) {
    EXPECT_DOUBLE_EQ(p.values(j), std::pow(0.97, p.steps(j)));
    if (p.steps(j) == 0) continue;
    bool has_successor = false;
    for (int i = 0; i < p.size() && !has_successor; ++i) {
      if (p.steps(i) != p.steps(j) - 1) continue;
      has_successor = IsFallSuccessor(p, i, j);
    }
    EXPECT_TRUE(has_successor) << "pattern " << j << " (k = " << p.steps(j) << ")";
  }
}

TEST(BackwardExplorationTest, RestartIslandsGrowIndependentPopulationsAndCountTheirRoots) {
  // Fall from targets at random heights in [0, 1]: every restarted trajectory's first pattern
  // has, one step closer to the target, its parent's state. Rebuilding the parents from the
  // patterns gives each trajectory's root (the fresh trajectory it descends from): parents lie
  // in the trajectory's own island, and the summary's roots of the bias region's patterns are
  // the rebuilt ones.
  const Fall fall;
  BackwardExploration::Options options = FallClimbOptions(300, 150);
  options.gamma = 0.97;
  options.restart_probability = 0.9;
  const BackwardExploration::TargetSampler at_random_height = [](Rng* rng) {
    return Eigen::Vector2d(std::uniform_real_distribution<double>(0.0, 1.0)(*rng), 0.0).eval();
  };
  for (int islands : {1, 3}) {
    options.restart_islands = islands;
    LabelledPatterns p;
    const auto summary = BackwardExploration(options).Run(fall, at_random_height, nullptr, &p);
    EXPECT_GT(summary.restarts, 200) << islands;
    std::vector<int> first(options.num_trajectories, -1), root(options.num_trajectories, -1);
    for (int j = 0; j < p.size(); ++j) {
      if (first[p.trajectory(j)] < 0) first[p.trajectory(j)] = j;
    }
    for (int t = 0; t < options.num_trajectories; ++t) {
      const int j = first[t];
      if (j < 0) continue;
      if (p.steps(j) == 0) {
        root[t] = t;
        continue;
      }
      int parent = -1;
      for (int i = 0; i < p.size() && p.trajectory(i) < t; ++i) {
        if (p.steps(i) == p.steps(j) - 1 && IsFallSuccessor(p, i, j)) {
          parent = p.trajectory(i);
        }
      }
      ASSERT_GE(parent, 0) << "trajectory " << t;
      EXPECT_EQ(parent % islands, t % islands) << "trajectory " << t;
      root[t] = root[parent];
    }
    std::vector<int> in_region(options.num_trajectories, 0);
    int total = 0;
    for (int j = 0; j < p.size(); ++j) {
      if (!options.bias_region.Contains(p.states.col(j))) continue;
      ++in_region[root[p.trajectory(j)]];
      ++total;
    }
    const int roots = static_cast<int>(std::count_if(in_region.begin(), in_region.end(),
                                                     [](int c) { return c > 0; }));
    ASSERT_GT(total, 0) << islands;
    EXPECT_EQ(summary.bias_region_roots, roots) << islands;
    EXPECT_DOUBLE_EQ(summary.bias_region_top_root_share,
                     double(*std::max_element(in_region.begin(), in_region.end())) / total);
    std::printf("%d islands: %d patterns in the region from %d roots (largest %.0f%%)\n", islands,
                total, roots, 100.0 * summary.bias_region_top_root_share);
  }
  // One island per trajectory leaves nothing to restart from; none is not an option.
  options.restart_islands = options.num_trajectories;
  LabelledPatterns p;
  EXPECT_EQ(BackwardExploration(options).Run(fall, at_random_height, nullptr, &p).restarts, 0);
  options.restart_islands = 0;
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("restart_islands"), std::string::npos) << error;
}

TEST(BackwardExplorationTest, BiasHorizonSeesEffectsThatTakeSeveralSteps) {
  // Fall: a predecessor's height h - v is fixed by the current speed, so a one-step bias towards
  // h >= 60 has nothing to choose between; with a horizon, the candidate that lowers the
  // predecessor's speed (higher heights a few steps back) wins. Held actions leave the speed box
  // within a few steps, so the rollouts are short; still the climb is well above the random one.
  const Fall fall;
  BackwardExploration::Options options = FallClimbOptions(20, 40);
  options.retries = 5;
  options.bias_probability = 1.0;
  auto mean_top = [&](int horizon) {
    options.bias_horizon = horizon;
    LabelledPatterns p;
    BackwardExploration(options).Run(fall, AtOrigin(2), nullptr, &p);
    double sum = 0.0;
    int count = 0;
    for (int j = 0; j < p.size(); ++j) {
      if (p.steps(j) == 40) {
        sum += p.states(0, j);
        ++count;
      }
    }
    return count > 0 ? sum / count : 0.0;
  };
  const double one_step = mean_top(0), with_horizon = mean_top(10);
  std::printf("mean height after 40 steps: %.1f one-step bias, %.1f with horizon 10\n", one_step,
              with_horizon);
  EXPECT_GT(with_horizon, 20.0);  // Over half a unit per step (the maximum is 1.5).
  EXPECT_GT(with_horizon, 2.0 * one_step);
  options.bias_horizon = -1;
  EXPECT_THROW(BackwardExploration{options}, std::invalid_argument);
}

TEST(BackwardExplorationTest, OrnsteinUhlenbeckActionsRevertToTheCentreAndMoveSmoothly) {
  // x+ = x + a: consecutive patterns differ by the action. theta = 1, sigma = 0: after the first
  // (uniform) action every action is the bounds' centre 0.5; theta = 0 and a small sigma: actions
  // change by at most a few sigma half-widths per step.
  ShiftDynamics dynamics(1, 0.0, 1.0);
  BackwardExploration::Options options;
  options.num_trajectories = 5;
  options.max_steps = 30;
  options.action_policy = BackwardExploration::ActionPolicy::kOrnsteinUhlenbeck;
  options.ou_theta = 1.0;
  options.ou_sigma = 0.0;
  LabelledPatterns p;
  BackwardExploration(options).Run(dynamics, AtOrigin(1), nullptr, &p);
  auto action_at = [&](int j) { return p.states(0, j) - p.states(0, j + 1); };  // x_k - x_{k+1}.
  for (int j = 0; j + 1 < p.size(); ++j) {
    if (p.trajectory(j) != p.trajectory(j + 1) || p.steps(j) == 0) continue;
    EXPECT_NEAR(action_at(j), 0.5, 1e-12) << j;
  }
  options.ou_theta = 0.0;
  options.ou_sigma = 0.01;
  BackwardExploration(options).Run(dynamics, AtOrigin(1), nullptr, &p);
  double largest_change = 0.0;
  for (int j = 0; j + 2 < p.size(); ++j) {
    if (p.trajectory(j) != p.trajectory(j + 2)) continue;
    largest_change = std::max(largest_change, std::abs(action_at(j + 1) - action_at(j)));
  }
  EXPECT_GT(largest_change, 0.0);
  EXPECT_LT(largest_change, 5 * 0.01 * 0.5 + 1e-12);
  EXPECT_EQ(BackwardActionPolicyFromString("ou"),
            BackwardExploration::ActionPolicy::kOrnsteinUhlenbeck);
  options.ou_theta = 1.5;
  EXPECT_THROW(BackwardExploration{options}, std::invalid_argument);
}

TEST(BackwardExplorationTest, RecordEveryAndDeterminism) {
  ShiftDynamics dynamics(2, -1.0, 1.0);
  BackwardExploration::Options options;
  options.num_trajectories = 4;
  options.max_steps = 10;
  options.record_every = 3;
  options.seed = 7;
  LabelledPatterns a, b;
  BackwardExploration(options).Run(dynamics, AtOrigin(2), nullptr, &a);
  BackwardExploration(options).Run(dynamics, AtOrigin(2), nullptr, &b);
  ASSERT_EQ(a.size(), 4 * 4);  // k = 0, 3, 6, 9
  EXPECT_EQ(a.states, b.states);
  for (int j = 0; j < a.size(); ++j) EXPECT_EQ(a.steps(j) % 3, 0);
  options.seed = 8;
  BackwardExploration(options).Run(dynamics, AtOrigin(2), nullptr, &b);
  EXPECT_NE(a.states, b.states);
}

TEST(BackwardExplorationTest, PredecessorNoiseHasItsStandardDeviationPerDimension) {
  // x+ = x + a with one action per trajectory (persistence 1): without noise every step of a
  // trajectory is the same vector, so with noise the steps' spread about their trajectory's mean
  // is the noise itself, its standard deviation in each dimension (2 and 0.5).
  ShiftDynamics dynamics(2, -1.0, 1.0);
  BackwardExploration::Options options;
  options.num_trajectories = 20;
  options.max_steps = 100;
  options.persistence = 1.0;
  options.state_box = Box(Eigen::Vector2d(-1000.0, -250.0), Eigen::Vector2d(1000.0, 250.0));
  options.predecessor_noise = Eigen::Vector2d(2.0, 0.5);
  LabelledPatterns p;
  const auto summary = BackwardExploration(options).Run(dynamics, AtOrigin(2), nullptr, &p);
  ASSERT_EQ(summary.ended_max_steps, 20);
  ASSERT_EQ(p.size(), 20 * 101);
  Eigen::Vector2d sum_squares = Eigen::Vector2d::Zero();
  int degrees = 0;
  for (int t = 0; t < 20; ++t) {
    // The columns of trajectory t are t * 101 ... t * 101 + 100, in step order.
    const Eigen::MatrixXd states = p.states.middleCols(t * 101, 101);
    ASSERT_EQ(p.trajectory(t * 101), t);
    EXPECT_DOUBLE_EQ(p.values(t * 101 + 100), std::pow(options.gamma, 100));
    const Eigen::MatrixXd steps = states.rightCols(100) - states.leftCols(100);
    const Eigen::Vector2d mean = steps.rowwise().mean();
    sum_squares += (steps.colwise() - mean).rowwise().squaredNorm();
    degrees += 99;
  }
  const Eigen::Vector2d spread = (sum_squares / degrees).cwiseSqrt();
  EXPECT_NEAR(spread(0), 2.0, 0.12);
  EXPECT_NEAR(spread(1), 0.5, 0.03);
  // Deterministic with the seed; without noise the steps are exact again.
  LabelledPatterns again;
  BackwardExploration(options).Run(dynamics, AtOrigin(2), nullptr, &again);
  EXPECT_EQ(again.states, p.states);
  options.predecessor_noise = Eigen::Vector2d::Zero();
  BackwardExploration(options).Run(dynamics, AtOrigin(2), nullptr, &again);
  const Eigen::MatrixXd exact_steps = again.states.middleCols(1, 100) - again.states.leftCols(100);
  EXPECT_LT((exact_steps.colwise() - exact_steps.col(0)).cwiseAbs().maxCoeff(), 1e-9);
  // Zeros are no noise at all: the same random stream, so the same patterns as without it.
  LabelledPatterns off;
  options.predecessor_noise.resize(0);
  BackwardExploration(options).Run(dynamics, AtOrigin(2), nullptr, &off);
  EXPECT_EQ(off.states, again.states);
}

TEST(BackwardExplorationTest, RejectsBadInput) {
  BackwardExploration::Options options;
  options.gamma = 1.5;
  EXPECT_THROW(BackwardExploration{options}, std::invalid_argument);
  options = {};
  options.max_steps = 0;
  EXPECT_THROW(BackwardExploration{options}, std::invalid_argument);
  EXPECT_EQ(BackwardActionPolicyFromString("persistent"),
            BackwardExploration::ActionPolicy::kPersistent);
  EXPECT_THROW(BackwardActionPolicyFromString("greedy"), std::invalid_argument);

  LabelledPatterns p;
  const BackwardExploration exploration;
  try {
    exploration.Run(ForwardOnly(), AtOrigin(1), nullptr, &p);
    FAIL() << "expected a throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cannot step back"), std::string::npos) << e.what();
  }
  ShiftDynamics dynamics(2, -1.0, 1.0);
  EXPECT_THROW(exploration.Run(dynamics, AtOrigin(3), nullptr, &p), std::invalid_argument);
  EXPECT_THROW(exploration.Run(dynamics, AtOrigin(2), nullptr, nullptr), std::invalid_argument);
  options = {};
  options.state_box = Box(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Ones(1));
  EXPECT_THROW(BackwardExploration(options).Run(dynamics, AtOrigin(2), nullptr, &p),
               std::invalid_argument);
  options = {};
  for (double noise : {-0.1, std::nan("")}) {
    options.predecessor_noise = Eigen::Vector2d(0.1, noise);
    std::string error;
    EXPECT_FALSE(options.IsValid(&error)) << noise;
    EXPECT_NE(error.find("predecessor_noise"), std::string::npos) << error;
  }
  options.predecessor_noise = Eigen::Vector3d::Constant(0.1);  // valid, but the state has 2
  try {
    BackwardExploration(options).Run(dynamics, AtOrigin(2), nullptr, &p);
    FAIL() << "expected a throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("predecessor_noise has 3 entries"), std::string::npos)
        << e.what();
  }
}

TEST(BackwardExplorationTest, ResizeSizesEveryFieldAlike) {
  LabelledPatterns p;
  p.Resize(3, 7);
  EXPECT_EQ(p.states.rows(), 3);
  EXPECT_EQ(p.states.cols(), 7);
  EXPECT_EQ(p.values.size(), 7);
  EXPECT_EQ(p.steps.size(), 7);
  EXPECT_EQ(p.trajectory.size(), 7);
  EXPECT_EQ(p.size(), 7);
  p.Resize(2, 0);
  EXPECT_EQ(p.states.rows(), 2);
  EXPECT_EQ(p.size(), 0);
  EXPECT_EQ(p.steps.size(), 0);
  EXPECT_EQ(p.trajectory.size(), 0);
}

}  // namespace
}  // namespace vfa
