// vfa::UniformGrid and vfa::TabularQLearning (eq. 13): hand-computed cell indices, and Q-learning
// on small deterministic grid worlds whose optimum is known in closed form, Q*(s, a) = gamma^d(s')
// with d the Manhattan distance from the successor s' to the goal (reward 1 on entering it).

#include "vfa/q_learning.h"

#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "vfa/uniform_grid.h"

namespace vfa {
namespace {

using ::testing::HasSubstr;

Eigen::VectorXd V(std::initializer_list<double> values) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(values.size()));
  int i = 0;
  for (double x : values) v(i++) = x;
  return v;
}

template <class F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no std::invalid_argument)";
}

// ---------------------------------------------------------------------------------------------
// UniformGrid

TEST(UniformGridTest, HandComputedCellsFirstDimensionFastest) {
  // [0, 1] x [0, 2] in 2 x 4 bins of 0.5 x 0.5.
  const UniformGrid grid(Box(V({0, 0}), V({1, 2})), std::vector<int>{2, 4});
  EXPECT_EQ(grid.num_cells(), 8);
  EXPECT_EQ(grid.CellIndex(V({0.25, 0.1})), 0);
  EXPECT_EQ(grid.CellIndex(V({0.75, 0.1})), 1);
  EXPECT_EQ(grid.CellIndex(V({0.25, 0.6})), 2);
  EXPECT_EQ(grid.CellIndex(V({0.75, 1.9})), 1 + 2 * 3);
  // A bin boundary belongs to the upper bin; the upper face to the last bin.
  EXPECT_EQ(grid.CellIndex(V({0.5, 0.5})), 1 + 2 * 1);
  EXPECT_EQ(grid.CellIndex(V({1.0, 2.0})), 7);
  // Outside the box: the nearest edge cell, even very far away.
  EXPECT_EQ(grid.CellIndex(V({-5.0, 100.0})), 0 + 2 * 3);
  EXPECT_EQ(grid.CellIndex(V({1e300, -1e300})), 1);
  EXPECT_EQ(grid.BinsOf(V({0.75, 1.2})), (std::vector<int>{1, 2}));
  EXPECT_TRUE(grid.CellCenter(7).isApprox(V({0.75, 1.75})));
  EXPECT_TRUE(grid.CellCenter(2).isApprox(V({0.25, 0.75})));
  for (std::int64_t c = 0; c < grid.num_cells(); ++c) {
    EXPECT_EQ(grid.CellIndexOfBins(grid.BinsOfCell(c)), c);
    EXPECT_EQ(grid.CellIndex(grid.CellCenter(c)), c);
  }
  const UniformGrid cube(Box(V({0, 0, 0}), V({3, 3, 3})), 3);
  EXPECT_EQ(cube.num_cells(), 27);
  EXPECT_EQ(cube.CellIndex(V({2.5, 1.5, 0.5})), 2 + 3 * 1 + 9 * 0);
}

TEST(UniformGridTest, RejectsBadInputWithClearMessages) {
  const UniformGrid grid(Box(V({0, 0}), V({1, 2})), std::vector<int>{2, 4});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(ErrorOf([&] { grid.CellIndex(V({0.5})); }),
              HasSubstr("UniformGrid::CellIndex(): state has size 1, expected 2"));
  EXPECT_THAT(ErrorOf([&] { grid.CellIndex(V({0.5, nan})); }), HasSubstr("not finite"));
  EXPECT_THAT(ErrorOf([&] { grid.BinsOf(V({std::numeric_limits<double>::infinity(), 0})); }),
              HasSubstr("UniformGrid::BinsOf(): the state is not finite"));
  EXPECT_THAT(ErrorOf([&] { grid.CellCenter(8); }), HasSubstr("cell 8 outside [0, 8)"));
  EXPECT_THAT(ErrorOf([&] { grid.CellIndexOfBins({2, 0}); }), HasSubstr("bin 2 of dimension 0"));
  EXPECT_THAT(ErrorOf([] { UniformGrid(Box(V({0, 0}), V({1, 1})), std::vector<int>{2}); }),
              HasSubstr("bins has size 1, the box has dimension 2"));
  EXPECT_THAT(ErrorOf([] { UniformGrid(Box(V({0, 0}), V({1, 1})), std::vector<int>{2, 0}); }),
              HasSubstr("bins[1] is 0, expected >= 1"));
  EXPECT_THAT(ErrorOf([] { UniformGrid(Box(V({0, 1}), V({1, 1})), 3); }),
              HasSubstr("dimension 1 has zero width"));
  EXPECT_THAT(ErrorOf([] { UniformGrid(Box(V({0, 0}), V({-1, 1})), 3); }),
              HasSubstr("UniformGrid(): invalid box"));
  EXPECT_THAT(ErrorOf([] { UniformGrid(Box(V({0, 0, 0}), V({1, 1, 1})), 1 << 20); }),
              HasSubstr("more than"));
}

// ---------------------------------------------------------------------------------------------
// A W x H grid world: integer positions, actions are unit moves (clamped at the walls).

class GridWorld final : public Dynamics {
 public:
  GridWorld(int width, int height, bool fail_at_origin = false)
      : Dynamics(2, 2, 1.0, Box(V({-1, -1}), V({1, 1}))),
        width_(width), height_(height), fail_at_origin_(fail_at_origin) {}
  std::unique_ptr<Dynamics> Clone() const override { return std::make_unique<GridWorld>(*this); }

 private:
  void DoStep(CRef state, CRef action, Eigen::VectorXd* next) const override {
    next->resize(2);
    (*next)(0) = std::min<double>(width_ - 1, std::max(0.0, state(0) + action(0)));
    (*next)(1) = std::min<double>(height_ - 1, std::max(0.0, state(1) + action(1)));
    if (fail_at_origin_ && (*next)(0) == 0 && (*next)(1) == 0) next->setConstant(NAN);
  }
  int width_, height_;
  bool fail_at_origin_;
};

// Left, right, down, up.
Eigen::MatrixXd Moves() {
  Eigen::MatrixXd a(2, 4);
  a << -1, 1, 0, 0,
        0, 0, -1, 1;
  return a;
}

struct World {
  int width, height;
  Eigen::Vector2d goal() const { return {width - 1.0, height - 1.0}; }
  int Distance(CRef s) const {
    return static_cast<int>(std::abs(s(0) - goal()(0)) + std::abs(s(1) - goal()(1)));
  }
  UniformGrid Grid() const {
    return UniformGrid(Box(V({-0.5, -0.5}), V({width - 0.5, height - 0.5})),
                       std::vector<int>{width, height});
  }
  QLearningTask Task() const {
    QLearningTask task;
    const World w = *this;
    task.sample_start = [w](Rng* rng) {
      // Uniform over the cells other than the goal.
      const int cells = w.width * w.height - 1;
      const int c = std::min(cells - 1, static_cast<int>(Uniform01(rng) * cells));
      return V({static_cast<double>(c % w.width), static_cast<double>(c / w.width)});
    };
    task.feedback = [w](CRef, CRef, CRef next, int) {
      QLearningFeedback f;
      if (w.Distance(next) == 0) f = {1.0, true, true};
      return f;
    };
    return task;
  }
};

TabularQLearning::Options FastOptions() {
  TabularQLearning::Options o;
  o.episodes = 3000;
  o.max_steps = 100;
  o.gamma = 0.9;
  o.learning_rate = 0.5;
  o.epsilon_start = 1.0;  // Q-learning is off-policy: random behaviour still learns Q*.
  o.epsilon_end = 0.3;
  o.seed = 7;
  return o;
}

TEST(TabularQLearningTest, LearnsTheKnownOptimumOnAGridWorld) {
  const World world{5, 4};
  const GridWorld dynamics(world.width, world.height);
  TabularQLearning learner(world.Grid(), Moves(), FastOptions());
  const TabularQLearning::Summary s = learner.Learn(dynamics, world.Task());
  EXPECT_EQ(s.episodes, 3000);
  EXPECT_EQ(s.successes, s.terminal_episodes);
  EXPECT_GT(s.successes, 2900);
  EXPECT_EQ(s.cells, 20);
  EXPECT_EQ(s.visited_cells, 19);  // The goal is terminal: never a state that is updated.
  EXPECT_EQ(s.visited_pairs, 19 * 4);
  EXPECT_EQ(static_cast<int>(s.records.size()), 3000);
  double worst = 0.0;
  for (std::int64_t c = 0; c < learner.grid().num_cells(); ++c) {
    const Eigen::VectorXd z = learner.grid().CellCenter(c);
    if (world.Distance(z) == 0) continue;
    for (int a = 0; a < 4; ++a) {
      Eigen::VectorXd next;
      dynamics.Step(z, Moves().col(a), &next);
      const double q_star = std::pow(0.9, world.Distance(next));
      worst = std::max(worst, std::abs(learner.table()(a, c) - q_star));
    }
    // The greedy policy is optimal: it moves one step closer to the goal.
    Eigen::VectorXd next;
    dynamics.Step(z, learner.GreedyAction(z), &next);
    EXPECT_EQ(world.Distance(next), world.Distance(z) - 1) << "cell " << c;
    EXPECT_TRUE(learner.IsVisited(z));
  }
  // Deterministic world, alpha 0.5 and thousands of updates per entry: the fixed point is
  // reached to rounding level; 1e-6 leaves room only for the last few contractions.
  EXPECT_LT(worst, 1e-6);
  EXPECT_NEAR(learner.StateValue(V({0, 0})), std::pow(0.9, 6), 1e-6);
}

TEST(TabularQLearningTest, InverseVisitSchedulesAndExponentialDecayAlsoConverge) {
  const World world{6, 1};  // A chain: Q*(x, right) = gamma^(4 - x).
  const GridWorld dynamics(world.width, world.height);
  TabularQLearning::Options o = FastOptions();
  o.learning_rate_schedule = TabularQLearning::LearningRateSchedule::kInverseVisits;
  o.learning_rate = 1.0;
  o.learning_rate_power = 0.6;
  o.epsilon_schedule = TabularQLearning::ExplorationSchedule::kExponential;
  TabularQLearning learner(world.Grid(), Moves(), o);
  learner.Learn(dynamics, world.Task());
  for (int x = 0; x < 5; ++x) {
    // Decaying rates converge more slowly than a constant 0.5 on a deterministic chain.
    EXPECT_NEAR(learner.table()(1, x), std::pow(0.9, 4 - x), 1e-3) << x;
    EXPECT_EQ(learner.GreedyActionIndex(V({static_cast<double>(x), 0})), 1) << x;
  }
}

TEST(TabularQLearningTest, OptimisticInitialValuesExploreWithoutRandomActions) {
  const World world{8, 1};
  const GridWorld dynamics(world.width, world.height);
  TabularQLearning::Options o = FastOptions();
  o.episodes = 300;
  o.epsilon_start = 0.0;
  o.epsilon_end = 0.0;
  o.initial_value = 1.0;
  TabularQLearning learner(world.Grid(), Moves(), o);
  const TabularQLearning::Summary s = learner.Learn(dynamics, world.Task());
  EXPECT_EQ(s.final_epsilon, 0.0);
  EXPECT_EQ(s.successes, 300);
  for (int x = 0; x < 7; ++x) {
    EXPECT_EQ(learner.GreedyActionIndex(V({static_cast<double>(x), 0})), 1) << x;
  }
}

TEST(TabularQLearningTest, SameSeedSameTableOtherSeedOtherTable) {
  const World world{5, 5};
  const GridWorld dynamics(world.width, world.height);
  TabularQLearning::Options o = FastOptions();
  o.episodes = 30;
  TabularQLearning a(world.Grid(), Moves(), o), b(world.Grid(), Moves(), o);
  a.Learn(dynamics, world.Task());
  b.Learn(dynamics, world.Task());
  EXPECT_EQ(a.table(), b.table());
  o.seed = 8;
  TabularQLearning c(world.Grid(), Moves(), o);
  c.Learn(dynamics, world.Task());
  EXPECT_NE(a.table(), c.table());
}

TEST(TabularQLearningTest, CutsFailuresAndSchedulesAreCounted) {
  const World world{4, 4};
  TabularQLearning::Options o = FastOptions();
  o.episodes = 10;
  o.max_steps = 1;
  o.epsilon_start = 0.9;
  o.epsilon_end = 0.1;
  o.epsilon_decay_fraction = 0.5;
  {
    TabularQLearning learner(world.Grid(), Moves(), o);
    const auto s = learner.Learn(GridWorld(4, 4), world.Task());
    EXPECT_EQ(s.steps, 10);
    EXPECT_EQ(s.cut_episodes + s.terminal_episodes, 10);
    EXPECT_DOUBLE_EQ(s.final_epsilon, 0.1);  // Episode 9 is past the decay (episode 5).
  }
  o.epsilon_schedule = TabularQLearning::ExplorationSchedule::kExponential;
  o.max_steps = 100;
  o.failed_step_reward = -1.0;
  {
    // Stepping onto the origin fails: those episodes end with reward -1.
    TabularQLearning learner(world.Grid(), Moves(), o);
    const auto s = learner.Learn(GridWorld(4, 4, true), world.Task());
    EXPECT_NEAR(s.final_epsilon, 0.1 + 0.8 * std::pow(0.01, 9.0 / 5.0), 1e-12);
    EXPECT_EQ(s.failed_steps + s.terminal_episodes + s.cut_episodes, 10);
    EXPECT_GT(s.failed_steps, 0);
    // From (1, 0) moving left fails: its entry moved from 0 towards -1 (alpha 0.5 per visit).
    const std::int64_t cell = learner.grid().CellIndex(V({1, 0}));
    if (learner.visits(cell, 0) > 0) {
      EXPECT_LT(learner.table()(0, cell), 0.0);
    }
    double lowest = 0.0;
    for (std::int64_t c = 0; c < 16; ++c) lowest = std::min(lowest, learner.table().col(c).minCoeff());
    EXPECT_LE(lowest, -0.5);
  }
}

TEST(TabularQLearningTest, CountsStepsThatStayInTheirCell) {
  const World world{4, 4};
  const GridWorld dynamics(4, 4);
  TabularQLearning::Options o = FastOptions();
  o.episodes = 50;
  // One cell for the whole world: every step that does not end the episode stays in it.
  TabularQLearning one_cell(UniformGrid(Box(V({-0.5, -0.5}), V({3.5, 3.5})), 1), Moves(), o);
  const auto s = one_cell.Learn(dynamics, world.Task());
  EXPECT_EQ(s.same_cell_steps, s.steps - s.terminal_episodes);
  // One cell per position: only moves into a wall stay.
  TabularQLearning fine(world.Grid(), Moves(), o);
  const auto t = fine.Learn(dynamics, world.Task());
  EXPECT_GT(t.same_cell_steps, 0);
  EXPECT_LT(t.same_cell_steps, t.steps / 2);
}

TEST(TabularQLearningTest, RejectsBadOptionsAndArguments) {
  const World world{3, 3};
  auto make = [&](TabularQLearning::Options o) {
    return ErrorOf([&] { TabularQLearning(world.Grid(), Moves(), o); });
  };
  TabularQLearning::Options o;
  o.episodes = 0;
  EXPECT_THAT(make(o), HasSubstr("TabularQLearning(): invalid options: episodes is 0"));
  o = {};
  o.gamma = 1.5;
  EXPECT_THAT(make(o), HasSubstr("gamma is 1.5"));
  o = {};
  o.learning_rate = 0.0;
  EXPECT_THAT(make(o), HasSubstr("learning_rate is 0"));
  o = {};
  o.learning_rate_power = 2.0;
  EXPECT_THAT(make(o), HasSubstr("learning_rate_power is 2"));
  o = {};
  o.epsilon_end = -0.1;
  EXPECT_THAT(make(o), HasSubstr("epsilon_start is 1 and epsilon_end -0.1"));
  o = {};
  o.epsilon_decay_fraction = 0.0;
  EXPECT_THAT(make(o), HasSubstr("epsilon_decay_fraction is 0"));
  o = {};
  o.initial_value = std::numeric_limits<double>::infinity();
  EXPECT_THAT(make(o), HasSubstr("initial_value is inf"));
  o = {};
  o.max_steps = 0;
  EXPECT_THAT(make(o), HasSubstr("max_steps is 0"));
  // The memory cap: 100^3 cells x 40 actions = 4e7 entries > 2^25.
  EXPECT_THAT(ErrorOf([] {
                TabularQLearning(UniformGrid(Box(V({0, 0, 0}), V({1, 1, 1})), 100),
                                 Eigen::MatrixXd::Zero(1, 40), {});
              }),
              HasSubstr("1000000 cells x 40 actions, more than max_table_entries = 33554432"));
  EXPECT_THAT(ErrorOf([&] { TabularQLearning(world.Grid(), Eigen::MatrixXd(2, 0), {}); }),
              HasSubstr("the action set is empty"));
  Eigen::MatrixXd bad = Moves();
  bad(0, 0) = NAN;
  EXPECT_THAT(ErrorOf([&] { TabularQLearning(world.Grid(), bad, {}); }), HasSubstr("not finite"));
  EXPECT_THAT(ErrorOf([] { LearningRateScheduleFromString("adam"); }),
              HasSubstr("unknown schedule 'adam', expected constant or inverse-visits"));
  EXPECT_EQ(ExplorationScheduleFromString("exponential"),
            TabularQLearning::ExplorationSchedule::kExponential);

  // Learn's arguments.
  const GridWorld dynamics(3, 3);
  TabularQLearning::Options small;
  small.episodes = 2;
  TabularQLearning learner(world.Grid(), Moves(), small);
  QLearningTask task = world.Task();
  task.feedback = nullptr;
  EXPECT_THAT(ErrorOf([&] { learner.Learn(dynamics, task); }), HasSubstr("empty sample_start or feedback"));
  task = world.Task();
  task.sample_start = [](Rng*) { return V({0.0}); };
  EXPECT_THAT(ErrorOf([&] { learner.Learn(dynamics, task); }),
              HasSubstr("sample_start gave a state of size 1"));
  TabularQLearning too_far(world.Grid(), 2.0 * Moves(), small);
  EXPECT_THAT(ErrorOf([&] { too_far.Learn(dynamics, world.Task()); }),
              HasSubstr("action 0 lies outside the dynamics' bounds"));
  TabularQLearning one_d(UniformGrid(Box(V({0}), V({1})), 3), Moves(), small);
  EXPECT_THAT(ErrorOf([&] { one_d.Learn(dynamics, world.Task()); }),
              HasSubstr("state has size 2, the grid has dimension 1"));
  EXPECT_THAT(ErrorOf([&] { learner.GreedyActionIndex(V({NAN, 0})); }), HasSubstr("not finite"));
  EXPECT_THAT(ErrorOf([&] { learner.visits(9, 0); }), HasSubstr("outside the table"));
}

}  // namespace
}  // namespace vfa
