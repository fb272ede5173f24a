#include "vfa/projected_value.h"

#include <cmath>
#include <memory>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "testing/gradient_check.h"
#include "vfa/dynamics/aircraft_dynamics.h"
#include "vfa/dynamics/autoland.h"
#include "vfa/random.h"
#include "vfa/solvers/make_action_maximizer.h"

namespace vfa {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

// x+ = A x + B u + c on a 3-D state with a 2-D action in [-1, 1] x [0, 2], with the base
// class's finite-difference action Jacobian. With `fail_above` finite, a step with
// u_0 > fail_above fails (NaN successor), like an integrator error.
class LinearDynamics : public Dynamics {
 public:
  explicit LinearDynamics(double fail_above = INFINITY)
      : Dynamics(3, 2, 1.0, Box(Eigen::Vector2d(-1, 0), Eigen::Vector2d(1, 2))),
        fail_above_(fail_above) {
    a_ << 0.9, 0.1, 0.0,  //
        -0.2, 1.0, 0.3,   //
        0.0, 0.05, 0.8;
    b_ << 0.5, -0.1,  //
        0.2, 0.4,     //
        -0.3, 0.25;
    c_ << 0.01, -0.02, 0.03;
  }
  const Eigen::Matrix3d& a() const { return a_; }
  const Eigen::MatrixXd& b() const { return b_; }
  const Eigen::Vector3d& c() const { return c_; }
  std::unique_ptr<Dynamics> Clone() const override {
    return std::make_unique<LinearDynamics>(*this);
  }

 protected:
  void DoStep(CRef state, CRef action, Eigen::VectorXd* next_state) const override {
    if (action(0) > fail_above_) {
      next_state->setConstant(3, NAN);
      return;
    }
    *next_state = a_ * state + b_ * action + c_;
  }

 private:
  double fail_above_;
  Eigen::Matrix3d a_;
  Eigen::MatrixXd b_ = Eigen::MatrixXd(3, 2);
  Eigen::Vector3d c_;
};

// The same model reporting B as its exact action Jacobian.
class AnalyticLinearDynamics final : public LinearDynamics {
 public:
  using LinearDynamics::LinearDynamics;
  std::unique_ptr<Dynamics> Clone() const override {
    return std::make_unique<AnalyticLinearDynamics>(*this);
  }

 private:
  StepStatus DoStepWithActionJacobian(CRef state, CRef action, Eigen::VectorXd* next_state,
                                      Eigen::MatrixXd* jacobian) const override {
    DoStep(state, action, next_state);
    if (!next_state->allFinite()) return {false, "step failed"};
    *jacobian = b();
    return {true, ""};
  }
  bool DoHasAnalyticActionJacobian() const override { return true; }
};

// A small network with diagonal neurons and a non-trivial input scaling, so the chain rule goes
// through the scaling and several neurons.
RbfNetwork MakeNetwork() {
  RbfNetwork v(3, RbfNetwork::Shape::kDiagonal);
  v.set_input_scaling(Box(Eigen::Vector3d(-2, -2, -2), Eigen::Vector3d(2, 2, 2)));
  v.AddNeuron(Eigen::Vector3d(0.55, 0.5, 0.6), Eigen::Vector3d(0.1, 0.2, 0.15), 1.0, 0.05);
  v.AddNeuron(Eigen::Vector3d(0.4, 0.7, 0.5), Eigen::Vector3d(0.3, 0.1, 0.2), -0.4, 0.0);
  v.AddNeuron(Eigen::Vector3d(0.6, 0.45, 0.3), Eigen::Vector3d(0.2, 0.25, 0.3), 0.7, -0.1);
  return v;
}

const Eigen::VectorXd kState = Eigen::Vector3d(0.1, -0.2, 0.3);

TEST(ProjectedValueTest, ValuesAreTheNetworkAtTheSuccessors) {
  const AnalyticLinearDynamics model;
  const RbfNetwork v = MakeNetwork();
  const ProjectedValue q(model, v, kState);
  Eigen::MatrixXd actions(2, 3);
  actions << -1, 0.3, 1,  //
      0, 1.1, 2;
  Eigen::VectorXd values;
  q.Values(actions, &values);
  ASSERT_EQ(values.size(), 3);
  for (int j = 0; j < 3; ++j) {
    const Eigen::VectorXd successor = model.a() * kState + model.b() * actions.col(j) + model.c();
    EXPECT_DOUBLE_EQ(values(j), v.Evaluate(successor)) << j;
  }
  EXPECT_EQ(q.action_bounds().lower, model.action_bounds().lower);
}

TEST(ProjectedValueTest, GradientMatchesCentralDifferences) {
  const RbfNetwork v = MakeNetwork();
  const AnalyticLinearDynamics analytic_model;
  const LinearDynamics difference_model;
  for (bool analytic : {true, false}) {
    const Dynamics& model = analytic ? static_cast<const Dynamics&>(analytic_model)
                                     : static_cast<const Dynamics&>(difference_model);
    const ProjectedValue q(model, v, kState);
    EXPECT_EQ(q.has_gradient(), analytic);
    auto value = [&q](const Eigen::VectorXd& a) {
      Eigen::VectorXd values;
      q.Values(a, &values);
      return values(0);
    };
    for (const Eigen::Vector2d& a :
         {Eigen::Vector2d(0.2, 0.7), Eigen::Vector2d(-0.6, 1.5), Eigen::Vector2d(0.9, 0.1)}) {
      double q_value = 0;
      Eigen::VectorXd gradient;
      ASSERT_TRUE(q.ValueAndGradient(a, &q_value, &gradient));
      EXPECT_DOUBLE_EQ(q_value, value(a));
      const Eigen::VectorXd reference = testing::CentralDifferenceGradient(value, a);
      // Central differences with h = 1e-6 are good to ~1e-9 relative on this smooth q; the exact
      // chain rule must agree to 1e-7. The finite-difference Jacobian (step 2e-6 of the bound
      // width, i.e. an O(h^2) = 1e-12 truncation error plus round-off ~1e-10) to 1e-6.
      EXPECT_LT(testing::MaxRelativeError(gradient, reference), analytic ? 1e-7 : 1e-6)
          << "analytic=" << analytic << " a=" << a.transpose() << "\n"
          << gradient.transpose() << "\n"
          << reference.transpose();
    }
  }
}

TEST(ProjectedValueTest, AFailedStepIsUndefinedNotAnException) {
  const AnalyticLinearDynamics model(/*fail_above=*/0.5);
  const RbfNetwork v = MakeNetwork();
  const ProjectedValue q(model, v, kState);
  Eigen::MatrixXd actions(2, 3);
  actions << 0.0, 0.8, 0.4,  //
      1.0, 1.0, 1.0;
  Eigen::VectorXd values;
  ASSERT_NO_THROW(q.Values(actions, &values));
  EXPECT_TRUE(std::isfinite(values(0)));
  EXPECT_EQ(values(1), ActionValue::kUndefined);
  EXPECT_TRUE(std::isfinite(values(2)));
  double value = 0;
  Eigen::VectorXd gradient;
  EXPECT_FALSE(q.ValueAndGradient(Eigen::Vector2d(0.8, 1.0), &value, &gradient));
  EXPECT_EQ(value, ActionValue::kUndefined);
  // Inadmissible actions are screened by ActionValue, before the model could throw.
  actions.col(0) << 3.0, 1.0;
  actions.col(2) << NAN, 1.0;
  ASSERT_NO_THROW(q.Values(actions, &values));
  EXPECT_EQ(values(0), ActionValue::kUndefined);
  EXPECT_EQ(values(2), ActionValue::kUndefined);
  EXPECT_FALSE(q.ValueAndGradient(Eigen::Vector2d(-5, 1.0), &value, &gradient));
}

// The successor's first coordinate decides: above 0.2 the episode ends with reward 0.75, below
// -0.2 with reward 0, in between it goes on and q is gamma V.
TEST(ProjectedValueTest, TerminalTestGivesTheBellmanBackup) {
  const AnalyticLinearDynamics model(/*fail_above=*/0.95);
  const RbfNetwork v = MakeNetwork();
  ProjectedValue q(model, v, kState);
  int calls = 0;
  q.set_terminal(
      [&calls](CRef z, double* reward) {
        ++calls;
        if (z(0) > 0.2) *reward = 0.75;
        if (z(0) < -0.2) *reward = 0.0;
        return std::abs(z(0)) > 0.2;
      },
      0.9);
  // u_0 = -1, 0, 0.6 and 1: successor x_0 = 0.08 + 0.5 u_0 - 0.1 u_1 (u_1 = 0.5) is -0.47
  // (ends, 0), 0.03 (goes on), 0.33 (ends, 0.75); u_0 = 1 fails.
  Eigen::MatrixXd actions(2, 4);
  actions << -1, 0, 0.6, 1,  //
      0.5, 0.5, 0.5, 0.5;
  Eigen::VectorXd values;
  q.Values(actions, &values);
  const Eigen::VectorXd going_on = model.a() * kState + model.b() * actions.col(1) + model.c();
  ASSERT_NEAR(going_on(0), 0.03, 1e-12);
  EXPECT_EQ(values(0), 0.0);
  EXPECT_DOUBLE_EQ(values(1), 0.9 * v.Evaluate(going_on));
  EXPECT_EQ(values(2), 0.75);
  EXPECT_EQ(values(3), ActionValue::kUndefined);
  EXPECT_EQ(calls, 3);  // never on a failed step
  // The gradient: zero at an ending, gamma (dP+/da)^T dV/dz otherwise.
  double value = 0;
  Eigen::VectorXd gradient;
  ASSERT_TRUE(q.ValueAndGradient(actions.col(2), &value, &gradient));
  EXPECT_EQ(value, 0.75);
  EXPECT_EQ(gradient, Eigen::Vector2d::Zero());
  ASSERT_TRUE(q.ValueAndGradient(actions.col(1), &value, &gradient));
  EXPECT_DOUBLE_EQ(value, values(1));
  const Eigen::VectorXd expected = 0.9 * (model.b().transpose() * v.Gradient(going_on));
  EXPECT_LT((gradient - expected).norm(), 1e-12 * (1 + expected.norm()));
  // An empty test restores V(P+(z, a)) on both paths, whatever gamma is passed with it; gamma
  // outside (0, 1] is a caller mistake.
  q.set_terminal(nullptr, 0.9);
  q.Values(actions, &values);
  EXPECT_DOUBLE_EQ(values(1), v.Evaluate(going_on));
  ASSERT_TRUE(q.ValueAndGradient(actions.col(1), &value, &gradient));
  EXPECT_DOUBLE_EQ(value, v.Evaluate(going_on));
  EXPECT_THAT([&] { q.set_terminal(nullptr, 0.0); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("ProjectedValue::set_terminal()")));
  EXPECT_THAT([&] { q.set_terminal(nullptr, 1.5); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("ProjectedValue::set_terminal()")));
}

TEST(ProjectedValueTest, CallerMistakesThrowNamingTheMethod) {
  const AnalyticLinearDynamics model;
  const RbfNetwork v = MakeNetwork();
  const RbfNetwork wrong(2);
  EXPECT_THAT([&] { ProjectedValue(model, wrong, kState); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("ProjectedValue::ProjectedValue()")));
  EXPECT_THAT([&] { ProjectedValue(model, v, Eigen::Vector2d(0, 0)); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("ProjectedValue::set_state()")));
  const ProjectedValue q(model, v, kState);
  Eigen::VectorXd values;
  EXPECT_THAT([&] { q.Values(Eigen::MatrixXd::Zero(3, 2), &values); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("ActionValue::Values()")));
  EXPECT_THAT([&] { q.Values(Eigen::MatrixXd::Zero(2, 2), nullptr); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("ActionValue::Values()")));
}

TEST(ProjectedValueTest, MaximisersSteerTheSuccessorOntoTheValuePeak) {
  // One neuron at feature point mu: V peaks at the successor z* = offset + mu / scale. Choose mu
  // so that z* = A z + B a* + c for a known a* inside the bounds; then argmax q = a*.
  const AnalyticLinearDynamics model;
  const Eigen::Vector2d target_action(0.3, 1.2);
  const Eigen::VectorXd peak = model.a() * kState + model.b() * target_action + model.c();
  RbfNetwork v(3);
  v.set_input_scaling(Box(Eigen::Vector3d(-2, -2, -2), Eigen::Vector3d(2, 2, 2)));
  v.AddNeuron(v.ToFeatureSpace(peak), Eigen::VectorXd::Constant(1, 0.1), 1.0, 0.0);
  const ProjectedValue q(model, v, kState);
  for (const char* name : {"nlopt:LD_SLSQP", "nlopt:LN_BOBYQA", "nlopt:GN_DIRECT_L"}) {
    const ActionChoice choice = solvers::MakeActionMaximizer(name)->Maximize(q);
    ASSERT_TRUE(choice.ok) << name << ": " << choice.message;
    EXPECT_LT((choice.action - target_action).lpNorm<Eigen::Infinity>(), 1e-4)
        << name << ": " << choice.message;
    EXPECT_NEAR(choice.value, 1.0, 1e-8) << name;
  }
  const ActionChoice grid = solvers::MakeActionMaximizer("grid-40")->Maximize(q);
  ASSERT_TRUE(grid.ok);
  EXPECT_LT(grid.value, 1.0);
  EXPECT_LE((grid.action - target_action).lpNorm<Eigen::Infinity>(), 0.2 + 1e-12);  // half-spacing
}

TEST(ProjectedValueTest, AircraftChainRuleThroughTheFiniteDifferenceJacobian) {
  // The real model: Euler aircraft, no analytic action Jacobian, so has_gradient() is false but
  // the estimate must still agree with differences of q itself.
  const dynamics::AircraftDynamics model;
  Eigen::VectorXd state(5);
  state << 25000.0, 7000.0, 0.05, 180.0, -20.0;
  RbfNetwork v(5);
  v.set_input_scaling(dynamics::AutolandTask::DefaultStateBox());
  Rng rng(3);
  const Eigen::MatrixXd actions = UniformPoints(model.action_bounds(), 8, &rng);
  Eigen::MatrixXd successors;
  model.StepMany(state, actions, &successors);
  for (Eigen::Index j = 0; j < actions.cols(); ++j) {
    v.AddNeuron(v.ToFeatureSpace(successors.col(j)), Eigen::VectorXd::Constant(1, 0.05),
                Uniform(0.2, 1.0, &rng), 0.0);
  }
  const ProjectedValue q(model, v, state);
  EXPECT_FALSE(q.has_gradient());
  const Box& bounds = q.action_bounds();
  // Differences of q with a step of 1e-5 of each action's range (thrust ~1e6 N, pitch rate
  // ~0.35 rad).
  auto reference_gradient = [&](const Eigen::VectorXd& a) {
    Eigen::VectorXd g(2);
    for (int k = 0; k < 2; ++k) {
      const double h = 1e-5 * (bounds.upper(k) - bounds.lower(k));
      Eigen::MatrixXd pm(2, 2);
      pm.col(0) = a;
      pm.col(1) = a;
      pm(k, 0) += h;
      pm(k, 1) -= h;
      Eigen::VectorXd values;
      q.Values(pm, &values);
      g(k) = (values(0) - values(1)) / (2 * h);
    }
    return g;
  };
  for (Eigen::Index j = 0; j < 3; ++j) {
    const Eigen::VectorXd a =
        bounds.Clamp(0.8 * actions.col(j) + 0.1 * (bounds.lower + bounds.upper));
    double value = 0;
    Eigen::VectorXd gradient;
    ASSERT_TRUE(q.ValueAndGradient(a, &value, &gradient));
    // Componentwise, because dq/dthrust (per N) is ~1e-9 and dq/dpitch_rate (per rad) ~10: a
    // norm-relative check would not see the thrust component. Both sides are central
    // differences (steps 1e-6 and 1e-5 of the range) of a smooth q, with truncation and
    // round-off errors near 1e-8 relative; 1e-4 per component leaves a wide margin.
    const Eigen::VectorXd reference = reference_gradient(a);
    for (int k = 0; k < 2; ++k) {
      ASSERT_NE(reference(k), 0.0);
      EXPECT_LT(std::abs(gradient(k) - reference(k)) / std::abs(reference(k)), 1e-4)
          << "component " << k << ": " << gradient(k) << " vs " << reference(k);
    }
  }
  const ActionChoice grid = solvers::MakeActionMaximizer("grid-40")->Maximize(q);
  const ActionChoice refined =
      solvers::MakeActionMaximizer("nlopt:LD_SLSQP,gradient=inexact")->Maximize(q);
  ASSERT_TRUE(grid.ok && refined.ok) << refined.message;
  EXPECT_TRUE(bounds.Contains(refined.action));
  EXPECT_GE(refined.value, grid.value);
  EXPECT_THROW(solvers::MakeActionMaximizer("nlopt:LD_SLSQP")->Maximize(q), std::invalid_argument);
}

}  // namespace
}  // namespace vfa
