#include "vfa/refined_inverse.h"

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "backward_exploration_systems.h"
#include "vfa/backward_exploration.h"

namespace vfa {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

// A nonlinear, invertible map z' = (z0 + 0.3 sin z1, z1 + 0.2 tanh z0 + a) whose "P-" is a
// one-step guess off by `bias` in every dimension (as a separately learned network would be),
// or absent. Its determinant 1 - 0.06 cos(z1) / cosh(z0)^2 stays above 0.9.
class Twist final : public Dynamics {
 public:
  explicit Twist(double bias, bool has_inverse = true)
      : Dynamics(2, 1, 1.0, Box(Eigen::VectorXd::Constant(1, -1.0), Eigen::VectorXd::Ones(1))),
        bias_(bias),
        has_inverse_(has_inverse) {}
  std::unique_ptr<Dynamics> Clone() const override { return std::make_unique<Twist>(*this); }

 private:
  void DoStep(CRef z, CRef a, Eigen::VectorXd* next) const override {
    next->resize(2);
    (*next)(0) = z(0) + 0.3 * std::sin(z(1));
    (*next)(1) = z(1) + 0.2 * std::tanh(z(0)) + a(0);
  }
  bool DoCanStepBack() const override { return has_inverse_; }
  StepBackResult DoStepBack(CRef next, CRef a, Eigen::VectorXd* z) const override {
    z->resize(2);
    (*z)(0) = next(0) - 0.3 * std::sin(next(1)) + bias_;
    (*z)(1) = next(1) - 0.2 * std::tanh(next(0)) - a(0) + bias_;
    return {true, ""};
  }
  double bias_;
  bool has_inverse_;
};

// z' = (z0 + a, 0): no z1 maps anywhere else, so the Jacobian is singular.
class Flatten final : public Dynamics {
 public:
  Flatten() : Dynamics(2, 1, 1.0, Box(Eigen::VectorXd::Constant(1, -1.0), Eigen::VectorXd::Ones(1))) {}
  std::unique_ptr<Dynamics> Clone() const override { return std::make_unique<Flatten>(); }

 private:
  void DoStep(CRef z, CRef a, Eigen::VectorXd* next) const override {
    next->resize(2);
    (*next)(0) = z(0) + a(0);
    (*next)(1) = 0.0;
  }
};

// max_d |P+(z, a) - z'|_d / scale_d, the quantity RefinedInverse drives below its tolerance.
double RoundTrip(const Dynamics& model, CRef z, CRef a, CRef next, const Eigen::VectorXd& scale) {
  Eigen::VectorXd forward;
  model.Step(z, a, &forward);
  return (forward - next).cwiseQuotient(scale).cwiseAbs().maxCoeff();
}

TEST(RefinedInverseTest, RefinesABiasedInverseUntilPPlusMapsItBack) {
  const Twist model(0.05);
  RefinedInverse::Options o;
  o.max_iterations = 4;
  o.tolerance = 1e-9;
  o.scale = Eigen::Vector2d(2.0, 0.5);
  const RefinedInverse refined(model, o);
  const Eigen::Vector2d next(0.7, -0.4);
  const Eigen::VectorXd a = Eigen::VectorXd::Constant(1, 0.3);
  Eigen::VectorXd guess, z;
  ASSERT_TRUE(model.StepBack(next, a, &guess).ok);
  EXPECT_GT(RoundTrip(model, guess, a, next, o.scale), 1e-2);  // the bias shows in the round trip
  const StepBackResult result = refined.StepBack(next, a, &z);
  ASSERT_TRUE(result.ok) << result.message;
  EXPECT_LE(RoundTrip(model, z, a, next, o.scale), 1e-9);
  EXPECT_LT((z - guess).norm(), 0.2);  // the root near P-'s guess, not another one
}

TEST(RefinedInverseTest, WithoutAModelInverseStartsFromTheSuccessor) {
  const Twist model(0.0, /*has_inverse=*/false);
  ASSERT_FALSE(model.can_step_back());
  RefinedInverse::Options o;
  o.max_iterations = 8;
  o.tolerance = 1e-10;
  const RefinedInverse refined(model, o);
  EXPECT_TRUE(refined.can_step_back());
  const Eigen::Vector2d next(-0.2, 0.9);
  const Eigen::VectorXd a = Eigen::VectorXd::Constant(1, -0.5);
  Eigen::VectorXd z;
  const StepBackResult result = refined.StepBack(next, a, &z);
  ASSERT_TRUE(result.ok) << result.message;
  EXPECT_LE(RoundTrip(model, z, a, next, Eigen::Vector2d::Ones()), 1e-10);
}

TEST(RefinedInverseTest, ExactInverseIsKeptAsItIs) {
  const testing_systems::Fall model;
  const RefinedInverse refined(model, RefinedInverse::Options{});
  const Eigen::Vector2d next(10.0, -2.0);
  const Eigen::VectorXd a = Eigen::VectorXd::Constant(1, 0.25);
  Eigen::VectorXd exact, z;
  ASSERT_TRUE(model.StepBack(next, a, &exact).ok);
  ASSERT_TRUE(refined.StepBack(next, a, &z).ok);
  EXPECT_EQ(z, exact);  // converged at the guess: no iteration moved it
}

TEST(RefinedInverseTest, ZeroIterationsIsARoundTripCheck) {
  RefinedInverse::Options o;
  o.max_iterations = 0;
  o.tolerance = 1e-3;
  const Eigen::Vector2d next(0.7, -0.4);
  const Eigen::VectorXd a = Eigen::VectorXd::Constant(1, 0.3);
  Eigen::VectorXd z;
  const StepBackResult biased = RefinedInverse(Twist(0.05), o).StepBack(next, a, &z);
  EXPECT_FALSE(biased.ok);
  EXPECT_THAT(biased.message, HasSubstr("residual"));
  EXPECT_THAT(biased.message, HasSubstr("after 0 Gauss-Newton iterations"));
  Eigen::VectorXd exact;
  ASSERT_TRUE(testing_systems::Fall().StepBack(next, a, &exact).ok);
  ASSERT_TRUE(RefinedInverse(testing_systems::Fall(), o).StepBack(next, a, &z).ok);
  EXPECT_EQ(z, exact);
}

TEST(RefinedInverseTest, TooFewIterationsReportTheResidual) {
  RefinedInverse::Options o;
  o.max_iterations = 1;
  o.tolerance = 1e-14;
  Eigen::VectorXd z;
  const StepBackResult result = RefinedInverse(Twist(0.3), o)
                                    .StepBack(Eigen::Vector2d(0.7, -0.4),
                                              Eigen::VectorXd::Constant(1, 0.3), &z);
  EXPECT_FALSE(result.ok);
  EXPECT_THAT(result.message, HasSubstr("after 1 Gauss-Newton iterations"));
}

TEST(RefinedInverseTest, SingularModelFailsAsAnOutcome) {
  RefinedInverse::Options o;
  Eigen::VectorXd z;
  const StepBackResult result = RefinedInverse(Flatten(), o)
                                    .StepBack(Eigen::Vector2d(0.5, 1.0),
                                              Eigen::VectorXd::Constant(1, 0.0), &z);
  EXPECT_FALSE(result.ok);
  EXPECT_THAT(result.message, HasSubstr("singular"));
}

TEST(RefinedInverseTest, ForwardStepsAreTheModelsAndCloneAgrees) {
  const Twist model(0.05);
  const RefinedInverse refined(model, RefinedInverse::Options{});
  const Eigen::Vector2d z(0.1, 0.2);
  Eigen::MatrixXd actions(1, 3);
  actions << -1.0, 0.0, 0.5;
  Eigen::MatrixXd many, model_many;
  refined.StepMany(z, actions, &many);
  model.StepMany(z, actions, &model_many);
  EXPECT_EQ(many, model_many);
  EXPECT_EQ(refined.has_analytic_action_jacobian(), model.has_analytic_action_jacobian());
  const std::unique_ptr<Dynamics> copy = refined.Clone();
  Eigen::VectorXd a, b;
  ASSERT_TRUE(refined.StepBack(z, actions.col(2), &a).ok);
  ASSERT_TRUE(copy->StepBack(z, actions.col(2), &b).ok);
  EXPECT_EQ(a, b);
}

// The smallest residual max_d |P+(z, a) - next|_d over the actions of `set`.
double BestRoundTrip(const Dynamics& model, CRef z, CRef next, const Eigen::MatrixXd& set) {
  double best = 1e300;
  for (Eigen::Index j = 0; j < set.cols(); ++j) {
    best = std::min(best, RoundTrip(model, z, set.col(j), next, Eigen::Vector2d::Ones()));
  }
  return best;
}

TEST(RefinedInverseTest, BackwardTrajectoriesBecomeStepsOfPPlus) {
  // Backward exploration over three actions: with the biased P- alone no action of the set
  // takes a pattern to its successor under P+; refined, one of them does, at every step.
  const Twist model(0.05);
  BackwardExploration::Options o;
  o.num_trajectories = 5;
  o.max_steps = 20;
  o.action_set = Eigen::RowVector3d(-0.5, 0.0, 0.5);
  o.seed = 3;
  RefinedInverse::Options r;
  r.tolerance = 1e-10;
  double worst[2] = {0.0, 0.0}, best_biased = 1e300;
  int pairs = 0;
  for (int refined = 0; refined < 2; ++refined) {
    LabelledPatterns p;
    if (refined == 1) {
      BackwardExploration(o).Run(RefinedInverse(model, r), testing_systems::AtOrigin(2), {}, &p);
    } else {
      BackwardExploration(o).Run(model, testing_systems::AtOrigin(2), {}, &p);
    }
    ASSERT_EQ(p.size(), 5 * 21);
    for (int j = 1; j < p.size(); ++j) {
      if (p.trajectory(j) != p.trajectory(j - 1)) continue;
      const double e = BestRoundTrip(model, p.states.col(j), p.states.col(j - 1), o.action_set);
      worst[refined] = std::max(worst[refined], e);
      if (refined == 0) best_biased = std::min(best_biased, e);
      pairs += refined;
    }
  }
  EXPECT_EQ(pairs, 5 * 20);
  EXPECT_GT(best_biased, 1e-3);  // every raw step misses P+ by 1e7 times the refined ones
  EXPECT_LE(worst[1], 1e-10);
}

TEST(RefinedInverseTest, BadOptionsAreRefusedByName) {
  const Twist model(0.0);
  RefinedInverse::Options o;
  o.max_iterations = -1;
  EXPECT_THAT([&] { RefinedInverse(model, o); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("max_iterations")));
  o = RefinedInverse::Options{};
  o.tolerance = 0.0;
  EXPECT_THAT([&] { RefinedInverse(model, o); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("tolerance")));
  o = RefinedInverse::Options{};
  o.scale = Eigen::Vector3d::Ones();
  EXPECT_THAT([&] { RefinedInverse(model, o); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("scale has 3 entries")));
  o.scale = Eigen::Vector2d(1.0, 0.0);
  EXPECT_THAT([&] { RefinedInverse(model, o); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("scale")));
  o = RefinedInverse::Options{};
  o.jacobian_step = 1.0;
  EXPECT_THAT([&] { RefinedInverse(model, o); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("jacobian_step")));
}

}  // namespace
}  // namespace vfa
