#include "vfa/backward_exploration.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "backward_exploration_systems.h"

namespace vfa {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;
using testing_systems::AtOrigin;
using testing_systems::ShiftDynamics;

TEST(BackwardExplorationTest, BiasSteersTrajectoriesToTheBiasRegion) {
  // 1-D, a in [-1, 1], x = -sum a: unbiased, x after 15 steps has standard deviation ~2.2;
  // biased towards [10, 11] with 10 candidates per step, each step moves x by ~0.9 towards it.
  ShiftDynamics dynamics(1, -1.0, 1.0);
  BackwardExploration::Options options;
  options.num_trajectories = 20;
  options.max_steps = 15;
  options.action_policy = BackwardExploration::ActionPolicy::kRandom;
  options.bias_region = Box(Eigen::VectorXd::Constant(1, 10.0), Eigen::VectorXd::Constant(1, 11.0));
  options.reach_region = options.bias_region;
  LabelledPatterns p;
  auto summary = BackwardExploration(options).Run(dynamics, AtOrigin(1), nullptr, &p);
  EXPECT_EQ(summary.kept_trajectories, 0);
  EXPECT_EQ(summary.biased_steps, 0);
  options.bias_probability = 1.0;
  summary = BackwardExploration(options).Run(dynamics, AtOrigin(1), nullptr, &p);
  EXPECT_EQ(summary.kept_trajectories, 20);
  EXPECT_EQ(summary.biased_steps, 20 * 15);
  for (int j = 0; j < p.size(); ++j) {
    if (p.steps(j) == 15) {
      EXPECT_GE(p.states(0, j), 10.0);
    }
  }
}

// Random actions, every step biased towards the bias region [10, 20] (for ShiftDynamics(1)).
BackwardExploration::Options WalkIntoTenToTwenty(int trajectories, int max_steps) {
  BackwardExploration::Options options;
  options.num_trajectories = trajectories;
  options.max_steps = max_steps;
  options.action_policy = BackwardExploration::ActionPolicy::kRandom;
  options.bias_region = Box(Eigen::VectorXd::Constant(1, 10.0), Eigen::VectorXd::Constant(1, 20.0));
  options.bias_probability = 1.0;
  return options;
}

TEST(BackwardExplorationTest, SampledPointAimsSpreadTrajectoriesOverTheBiasRegion) {
  // 1-D, a in [-1, 1], x = -sum a, bias towards [10, 20] at every step for 25 steps. Aiming at
  // the region, a trajectory enters at 10 (after ~12 steps: the best of 10 uniform candidates
  // moves ~0.82 per step) and then walks freely, pushed back
  // at 10: after 25 steps it is rarely above 15 (a walk of ~14 steps has sd ~2.2). Aiming at a
  // point drawn uniformly in [10, 20] (reachable in 25 steps), it ends near its point:
  // about half above 15.
  ShiftDynamics dynamics(1, -1.0, 1.0);
  BackwardExploration::Options options = WalkIntoTenToTwenty(200, 25);
  auto share_above_15 = [&](BackwardExploration::BiasAim aim, double* lowest) {
    options.bias_aim = aim;
    LabelledPatterns p;
    BackwardExploration(options).Run(dynamics, AtOrigin(1), nullptr, &p);
    int ends = 0, above = 0;
    *lowest = 1e300;
    for (int j = 0; j < p.size(); ++j) {
      if (p.steps(j) != 25) continue;
      ++ends;
      above += p.states(0, j) > 15.0;
      *lowest = std::min(*lowest, p.states(0, j));
    }
    EXPECT_EQ(ends, 200);
    return static_cast<double>(above) / std::max(ends, 1);
  };
  double lowest = 0.0;
  EXPECT_LT(share_above_15(BackwardExploration::BiasAim::kRegion, &lowest), 0.1);
  EXPECT_GT(lowest, 8.5);
  const double share = share_above_15(BackwardExploration::BiasAim::kSampledPoint, &lowest);
  EXPECT_GT(share, 0.35);
  EXPECT_LT(share, 0.65);
  EXPECT_GT(lowest, 8.5);
}

TEST(BackwardExplorationTest, SparsestCellAimsEvenOutTheBiasRegionsCoverage) {
  // The walk of the test above, 30 steps, bias region [10, 20] in 5 cells. Aiming at the region,
  // the patterns pile up in the first cell; aiming at uniform points, the near cells still get
  // more (every trajectory crosses them); aiming at the sparsest of 16 points, later trajectories
  // head for the cells the earlier ones left thin, and the five cells end up nearly even (shares
  // of the least covered cell, measured: 0.0002, 0.09, 0.20, and 0.13 with aim_share 0.5).
  ShiftDynamics dynamics(1, -1.0, 1.0);
  BackwardExploration::Options options = WalkIntoTenToTwenty(300, 30);
  options.aim_bins = 5;
  auto cells = [&](BackwardExploration::BiasAim aim, double share) {
    options.bias_aim = aim;
    options.aim_share = share;
    LabelledPatterns p;
    BackwardExploration(options).Run(dynamics, AtOrigin(1), nullptr, &p);
    Eigen::VectorXd count = Eigen::VectorXd::Zero(5);
    for (int j = 0; j < p.size(); ++j) {
      const double x = p.states(0, j);
      if (x >= 10.0 && x <= 20.0) count(std::min(4, static_cast<int>((x - 10.0) / 2.0))) += 1.0;
    }
    return Eigen::VectorXd(count / count.sum());
  };
  const Eigen::VectorXd region = cells(BackwardExploration::BiasAim::kRegion, 1.0);
  const Eigen::VectorXd point = cells(BackwardExploration::BiasAim::kSampledPoint, 1.0);
  const Eigen::VectorXd sparse = cells(BackwardExploration::BiasAim::kSparsestCell, 1.0);
  const Eigen::VectorXd half = cells(BackwardExploration::BiasAim::kSparsestCell, 0.5);
  EXPECT_LT(region.minCoeff(), 0.02);
  EXPECT_GT(point.minCoeff(), region.minCoeff());
  EXPECT_GT(sparse.minCoeff(), 1.5 * point.minCoeff());
  EXPECT_GT(half.minCoeff(), region.minCoeff());
  EXPECT_LT(half.minCoeff(), sparse.minCoeff());
  // aim_share = 0: every trajectory aims at the region, the same patterns as kRegion.
  EXPECT_TRUE(cells(BackwardExploration::BiasAim::kSparsestCell, 0.0).isApprox(region));
}

TEST(BackwardExplorationTest, SparsestCellRefusesAGridTooLargeAndBadAimOptions) {
  BackwardExploration::Options options;
  options.aim_share = 1.5;
  EXPECT_THAT([&] { BackwardExploration b(options); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("aim_share is 1.5")));
  options.aim_share = 1.0;
  options.aim_bins = 0;
  EXPECT_THAT([&] { BackwardExploration b(options); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("aim_bins 0")));
  options.aim_bins = 64;  // 64^4 = 2^24 cells
  options.bias_aim = BackwardExploration::BiasAim::kSparsestCell;
  options.bias_probability = 1.0;
  options.bias_region = Box(Eigen::VectorXd::Zero(4), Eigen::VectorXd::Ones(4));
  ShiftDynamics dynamics(4, -1.0, 1.0);
  LabelledPatterns p;
  EXPECT_THAT([&] { BackwardExploration(options).Run(dynamics, AtOrigin(4), nullptr, &p); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("more than 1048576 cells")));
}

}  // namespace
}  // namespace vfa
