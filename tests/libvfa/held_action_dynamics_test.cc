#include "vfa/held_action_dynamics.h"

#include <cmath>
#include <memory>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace vfa {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

// x+ = 0.5 x + u on a 2-D state and a 1-D action in [-1, 1], time step 0.25 s; a step from a
// state with x_1 > 1 fails (NaN), like an integrator error.
class HalvingDynamics final : public Dynamics {
 public:
  HalvingDynamics() : Dynamics(2, 1, 0.25, Box(Eigen::VectorXd::Constant(1, -1.0),
                                                Eigen::VectorXd::Constant(1, 1.0))) {}
  std::unique_ptr<Dynamics> Clone() const override {
    return std::make_unique<HalvingDynamics>(*this);
  }

 private:
  void DoStep(CRef state, CRef action, Eigen::VectorXd* next_state) const override {
    if (state(1) > 1.0) {
      next_state->setConstant(2, NAN);
      return;
    }
    *next_state = 0.5 * state + Eigen::Vector2d::Constant(action(0));
  }
};

TEST(HeldActionDynamicsTest, RepeatsTheBaseStepWithTheSameAction) {
  const HalvingDynamics base;
  const HeldActionDynamics held(base, 3);
  EXPECT_EQ(held.steps(), 3);
  EXPECT_EQ(held.state_size(), 2);
  EXPECT_EQ(held.action_size(), 1);
  EXPECT_DOUBLE_EQ(held.time_step(), 0.75);
  EXPECT_EQ(held.action_bounds().upper, base.action_bounds().upper);
  EXPECT_FALSE(held.can_step_back());
  // By hand, x = (8, -4) and u = 1: (5, -1), (3.5, 0.5), (2.75, 1.25).
  Eigen::VectorXd next;
  held.Step(Eigen::Vector2d(8.0, -4.0), Eigen::VectorXd::Constant(1, 1.0), &next);
  EXPECT_DOUBLE_EQ(next(0), 2.75);
  EXPECT_DOUBLE_EQ(next(1), 1.25);
  // StepMany: column j is Step with action j (u = -0.5: (3.5, -2.5), (1.25, -1.75),
  // (0.125, -1.375)), and the clone does the same.
  Eigen::MatrixXd actions(1, 2);
  actions << 1.0, -0.5;
  Eigen::MatrixXd many;
  held.Clone()->StepMany(Eigen::Vector2d(8.0, -4.0), actions, &many);
  ASSERT_EQ(many.cols(), 2);
  EXPECT_DOUBLE_EQ(many(0, 0), 2.75);
  EXPECT_DOUBLE_EQ(many(1, 0), 1.25);
  EXPECT_DOUBLE_EQ(many(0, 1), 0.125);
  EXPECT_DOUBLE_EQ(many(1, 1), -1.375);
  // One step is the base model itself.
  const HeldActionDynamics one(base, 1);
  Eigen::VectorXd reference;
  one.Step(Eigen::Vector2d(0.3, 0.7), Eigen::VectorXd::Constant(1, -0.2), &next);
  base.Step(Eigen::Vector2d(0.3, 0.7), Eigen::VectorXd::Constant(1, -0.2), &reference);
  EXPECT_EQ(next, reference);
}

TEST(HeldActionDynamicsTest, AFailedIntermediateStepGivesNaN) {
  const HalvingDynamics base;
  const HeldActionDynamics held(base, 3);
  // x_1 = 0.5 -> 1.25 with u = 1, and the second step (from 1.25 > 1) fails; with u = -1 none
  // does (0.5 -> -0.75 -> -1.375 -> -1.6875).
  Eigen::VectorXd next;
  const Eigen::Vector2d start(0.0, 0.5);
  EXPECT_FALSE(held.TryStep(start, Eigen::VectorXd::Constant(1, 1.0), &next).ok);
  EXPECT_FALSE(next.allFinite());
  Eigen::MatrixXd actions(1, 2);
  actions << 1.0, -1.0;
  Eigen::MatrixXd many;
  held.StepMany(start, actions, &many);
  EXPECT_FALSE(many.col(0).allFinite());
  EXPECT_DOUBLE_EQ(many(1, 1), -1.6875);
}

TEST(HeldActionDynamicsTest, FewerThanOneStepIsACallerMistake) {
  const HalvingDynamics base;
  EXPECT_THAT([&] { HeldActionDynamics(base, 0); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("HeldActionDynamics")));
}

}  // namespace
}  // namespace vfa
