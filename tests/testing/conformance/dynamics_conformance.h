#pragma once

// The vfa::Dynamics conformance suite (STYLE.md 1.5, after Drake's typed integrator tests): a
// value-parameterised GoogleTest suite that any Dynamics must pass. A model is "done" when it
// passes.
//
// To use it for a new model, include this header in exactly one test .cc and instantiate:
//
//   #include "testing/conformance/dynamics_conformance.h"
//   namespace vfa::testing {
//   DynamicsConformanceCase MyCase() {
//     DynamicsConformanceCase c;
//     c.name = "my_model";
//     c.make = [] { return std::make_unique<MyModel>(...); };
//     c.states = {...};                // sample states where the model is meant to be used
//     c.state_scale = ...;             // typical magnitude per state component (optional)
//     return c;
//   }
//   INSTANTIATE_TEST_SUITE_P(MyModel, DynamicsConformanceTest,
//                            ::testing::Values(MyCase()), DynamicsConformanceCaseName);
//   }  // namespace vfa::testing
//
// Errors are measured per component against max(|reference_i|, state_scale_i), so a velocity that
// happens to be near zero is judged against its typical size, not against 0.

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "vfa/dynamics.h"

namespace vfa::testing {

/// One model under test: a factory and where to probe it.
struct DynamicsConformanceCase {
  /// Test-name suffix (letters, digits and underscores only).
  std::string name;
  /// Makes a fresh model. Called several times; each result must behave identically.
  std::function<std::unique_ptr<Dynamics>()> make;
  /// Sample states (size state_size()) at which every property is checked.
  std::vector<Eigen::VectorXd> states;
  /// Sample actions inside action_bounds(). If empty, num_random_actions actions are drawn
  /// uniformly from the inner 90% of the bounds with a fixed seed.
  std::vector<Eigen::VectorXd> actions;
  int num_random_actions = 5;
  /// Typical magnitude of each state component (size state_size(), or empty for all ones).
  Eigen::VectorXd state_scale;
  /// StepBack(Step(z, a), a) must return z to this relative accuracy (where can_step_back()).
  double round_trip_tolerance = 1e-9;
  /// StepMany against a loop of Step. 0 demands bit equality; a batched implementation that
  /// reorders floating-point operations may need a little more.
  double step_many_tolerance = 0.0;
  /// The test's own central differences use this fraction of each action bound's width.
  double jacobian_difference_step = 1e-5;
  /// StepWithActionJacobian against those central differences, relative to the larger of the
  /// column's norm and state_scale / action width (covers differencing noise of the model).
  double jacobian_tolerance = 1e-4;
};

/// Readable test names: the case's name.
inline std::string DynamicsConformanceCaseName(
    const ::testing::TestParamInfo<DynamicsConformanceCase>& info) {
  return info.param.name;
}

class DynamicsConformanceTest : public ::testing::TestWithParam<DynamicsConformanceCase> {
 protected:
  void SetUp() override {
    const DynamicsConformanceCase& c = GetParam();
    ASSERT_TRUE(c.make) << "the case has no factory";
    model_ = c.make();
    ASSERT_NE(model_, nullptr);
    ASSERT_FALSE(c.states.empty()) << "the case has no sample states";
    scale_ = c.state_scale.size() == 0 ? Eigen::VectorXd::Ones(model_->state_size())
                                       : c.state_scale;
    ASSERT_EQ(scale_.size(), model_->state_size());
    actions_ = c.actions;
    if (actions_.empty()) {
      std::mt19937_64 rng(20020101);
      std::uniform_real_distribution<double> unit(0.05, 0.95);
      const Box& bounds = model_->action_bounds();
      for (int k = 0; k < c.num_random_actions; ++k) {
        Eigen::VectorXd a(model_->action_size());
        for (int i = 0; i < a.size(); ++i) {
          a[i] = bounds.lower[i] + (bounds.upper[i] - bounds.lower[i]) * unit(rng);
        }
        actions_.push_back(a);
      }
    }
  }

  // Max over components of |actual - expected| / max(|expected|, scale).
  double RelativeError(const Eigen::VectorXd& actual, const Eigen::VectorXd& expected) const {
    if (actual.size() != expected.size()) return std::numeric_limits<double>::infinity();
    double worst = 0.0;
    for (Eigen::Index i = 0; i < actual.size(); ++i) {
      const double error =
          std::abs(actual[i] - expected[i]) / std::max(std::abs(expected[i]), scale_[i]);
      if (!(error <= worst)) worst = error;  // NaN counts as worst
    }
    return worst;
  }

  // Every (state, action) sample pair.
  template <typename F>
  void ForEachSample(F f) const {
    for (size_t i = 0; i < GetParam().states.size(); ++i) {
      for (size_t j = 0; j < actions_.size(); ++j) {
        SCOPED_TRACE(::testing::Message() << "state " << i << " (" << GetParam().states[i].transpose()
                                          << "), action " << j << " ("
                                          << actions_[j].transpose() << ")");
        f(GetParam().states[i], actions_[j]);
      }
    }
  }

  std::unique_ptr<Dynamics> model_;
  Eigen::VectorXd scale_;
  std::vector<Eigen::VectorXd> actions_;
};

TEST_P(DynamicsConformanceTest, SizesAndBoundsAreConsistent) {
  EXPECT_GE(model_->state_size(), 1);
  EXPECT_GE(model_->action_size(), 1);
  EXPECT_GT(model_->time_step(), 0.0);
  EXPECT_EQ(model_->action_bounds().dim(), model_->action_size());
  for (const Eigen::VectorXd& z : GetParam().states) ASSERT_EQ(z.size(), model_->state_size());
  for (const Eigen::VectorXd& a : actions_) ASSERT_TRUE(model_->action_bounds().Contains(a));
  ForEachSample([&](const Eigen::VectorXd& z, const Eigen::VectorXd& a) {
    Eigen::VectorXd next;
    model_->Step(z, a, &next);
    EXPECT_EQ(next.size(), model_->state_size());
    EXPECT_TRUE(next.allFinite()) << "a sample step failed: choose states where the model works";
  });
}

// Wrong sizes, out-of-bounds and non-finite inputs throw std::invalid_argument naming the method.
TEST_P(DynamicsConformanceTest, BadArgumentsThrowNamingTheMethod) {
  using ::testing::HasSubstr;
  using ::testing::ThrowsMessage;
  const Eigen::VectorXd z = GetParam().states.front();
  const Eigen::VectorXd a = actions_.front();
  const Eigen::VectorXd long_state = Eigen::VectorXd::Zero(model_->state_size() + 1);
  const Eigen::VectorXd long_action = Eigen::VectorXd::Zero(model_->action_size() + 1);
  Eigen::VectorXd outside = a;
  const Box& bounds = model_->action_bounds();
  outside[0] = bounds.upper[0] + 1.0 + std::abs(bounds.upper[0] - bounds.lower[0]);
  Eigen::VectorXd nan_state = z;
  nan_state[0] = std::numeric_limits<double>::quiet_NaN();
  Eigen::VectorXd inf_action = a;
  inf_action[0] = std::numeric_limits<double>::infinity();
  Eigen::VectorXd out;
  Eigen::MatrixXd matrix;

  EXPECT_THAT([&] { model_->Step(long_state, a, &out); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("Step(): state has size")));
  EXPECT_THAT([&] { model_->Step(z, long_action, &out); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("Step(): action has size")));
  EXPECT_THAT([&] { model_->Step(z, outside, &out); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("Step(): action is outside")));
  EXPECT_THAT([&] { model_->Step(nan_state, a, &out); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("Step(): state is not finite")));
  EXPECT_THAT([&] { model_->Step(z, inf_action, &out); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("Step(): action is not finite")));
  EXPECT_THAT([&] { model_->Step(z, a, nullptr); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("Step(): output is null")));
  EXPECT_THAT([&] { model_->TryStep(nan_state, a, &out); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("TryStep(): state is not finite")));
  EXPECT_THAT([&] { model_->TryStep(z, outside, &out); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("TryStep(): action is outside")));

  Eigen::MatrixXd actions(model_->action_size(), 2);
  actions.col(0) = a;
  actions.col(1) = outside;
  EXPECT_THAT([&] { model_->StepMany(z, actions, &matrix); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("StepMany(): action is outside")));
  EXPECT_THAT([&] { model_->StepMany(nan_state, actions.leftCols(1), &matrix); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("StepMany(): state is not finite")));
  EXPECT_THAT([&] { model_->StepMany(z, Eigen::MatrixXd::Zero(model_->action_size() + 1, 1),
                                     &matrix); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("StepMany(): actions have")));
  EXPECT_THAT([&] { model_->StepMany(z, actions.leftCols(1), nullptr); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("StepMany(): output is null")));
  EXPECT_THAT([&] { model_->StepMany(z, Eigen::MatrixXd(model_->action_size(), 0), nullptr); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("StepMany(): output is null")));

  EXPECT_THAT([&] { model_->StepWithActionJacobian(z, outside, &out, &matrix); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("StepWithActionJacobian(): action is outside")));
  EXPECT_THAT([&] { model_->StepWithActionJacobian(nan_state, a, &out, &matrix); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("StepWithActionJacobian(): state is not finite")));
  EXPECT_THAT([&] { model_->StepWithActionJacobian(z, a, &out, nullptr); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("StepWithActionJacobian(): jacobian is null")));

  if (model_->can_step_back()) {
    EXPECT_THAT([&] { model_->StepBack(long_state, a, &out); },
                ThrowsMessage<std::invalid_argument>(HasSubstr("StepBack(): state has size")));
    EXPECT_THAT([&] { model_->StepBack(z, outside, &out); },
                ThrowsMessage<std::invalid_argument>(HasSubstr("StepBack(): action is outside")));
    EXPECT_THAT([&] { model_->StepBack(nan_state, a, &out); },
                ThrowsMessage<std::invalid_argument>(HasSubstr("StepBack(): state is not finite")));
  } else {
    EXPECT_THAT([&] { model_->StepBack(z, a, &out); },
                ThrowsMessage<std::logic_error>(HasSubstr("StepBack()")));
  }
}

TEST_P(DynamicsConformanceTest, TryStepAgreesWithStep) {
  ForEachSample([&](const Eigen::VectorXd& z, const Eigen::VectorXd& a) {
    Eigen::VectorXd stepped, tried;
    model_->Step(z, a, &stepped);
    const StepStatus status = model_->TryStep(z, a, &tried);
    ASSERT_TRUE(status.ok) << status.message;
    EXPECT_EQ(tried, stepped);
  });
}

// Same inputs, same outputs: repeated calls, calls after other work (a solver's history must not
// leak into the next step), and fresh instances from the factory.
TEST_P(DynamicsConformanceTest, IsDeterministic) {
  const std::unique_ptr<Dynamics> other = GetParam().make();
  ForEachSample([&](const Eigen::VectorXd& z, const Eigen::VectorXd& a) {
    Eigen::VectorXd first, second, third, unused;
    model_->Step(z, a, &first);
    // Unrelated work in between: another state, and the inverse where there is one.
    model_->Step(GetParam().states.back(), actions_.back(), &unused);
    if (model_->can_step_back()) model_->StepBack(first, a, &unused);
    model_->Step(z, a, &second);
    other->Step(z, a, &third);
    EXPECT_EQ(first, second);
    EXPECT_EQ(first, third);
  });
}

TEST_P(DynamicsConformanceTest, CloneGivesTheSameResults) {
  const std::unique_ptr<Dynamics> clone = model_->Clone();
  ASSERT_NE(clone, nullptr);
  EXPECT_EQ(clone->state_size(), model_->state_size());
  EXPECT_EQ(clone->action_size(), model_->action_size());
  EXPECT_EQ(clone->time_step(), model_->time_step());
  EXPECT_EQ(clone->action_bounds().lower, model_->action_bounds().lower);
  EXPECT_EQ(clone->action_bounds().upper, model_->action_bounds().upper);
  EXPECT_EQ(clone->can_step_back(), model_->can_step_back());
  ForEachSample([&](const Eigen::VectorXd& z, const Eigen::VectorXd& a) {
    Eigen::VectorXd original, cloned;
    model_->Step(z, a, &original);
    clone->Step(z, a, &cloned);
    EXPECT_EQ(original, cloned);
    if (model_->can_step_back()) {
      Eigen::VectorXd back_original, back_cloned;
      const StepBackResult r1 = model_->StepBack(original, a, &back_original);
      const StepBackResult r2 = clone->StepBack(original, a, &back_cloned);
      EXPECT_EQ(r1.ok, r2.ok);
      if (r1.ok && r2.ok) {
        EXPECT_EQ(back_original, back_cloned);
      }
    }
  });
  // The clone is independent: destroying the original leaves it working.
  const Eigen::VectorXd z = GetParam().states.front();
  Eigen::VectorXd before, after;
  clone->Step(z, actions_.front(), &before);
  model_.reset();
  clone->Step(z, actions_.front(), &after);
  EXPECT_EQ(before, after);
}

TEST_P(DynamicsConformanceTest, StepManyEqualsALoopOfSteps) {
  Eigen::MatrixXd actions(model_->action_size(), static_cast<Eigen::Index>(actions_.size()));
  for (size_t j = 0; j < actions_.size(); ++j) actions.col(static_cast<Eigen::Index>(j)) = actions_[j];
  for (const Eigen::VectorXd& z : GetParam().states) {
    Eigen::MatrixXd many;
    model_->StepMany(z, actions, &many);
    ASSERT_EQ(many.rows(), model_->state_size());
    ASSERT_EQ(many.cols(), actions.cols());
    for (Eigen::Index j = 0; j < actions.cols(); ++j) {
      Eigen::VectorXd one;
      model_->Step(z, actions.col(j), &one);
      const Eigen::VectorXd column = many.col(j);
      if (GetParam().step_many_tolerance == 0.0) {
        EXPECT_EQ(column, one) << "column " << j;
      } else {
        EXPECT_LE(RelativeError(column, one), GetParam().step_many_tolerance) << "column " << j;
      }
    }
    // No actions: an empty result, not an error.
    model_->StepMany(z, Eigen::MatrixXd(model_->action_size(), 0), &many);
    EXPECT_EQ(many.cols(), 0);
  }
}

TEST_P(DynamicsConformanceTest, StepWithActionJacobianAgreesWithCentralDifferences) {
  const DynamicsConformanceCase& c = GetParam();
  const Box& bounds = model_->action_bounds();
  ForEachSample([&](const Eigen::VectorXd& z, const Eigen::VectorXd& a) {
    Eigen::VectorXd next, stepped;
    Eigen::MatrixXd jacobian;
    const StepStatus status = model_->StepWithActionJacobian(z, a, &next, &jacobian);
    ASSERT_TRUE(status.ok) << status.message;
    model_->Step(z, a, &stepped);
    EXPECT_EQ(next, stepped) << "StepWithActionJacobian's successor differs from Step's";
    ASSERT_EQ(jacobian.rows(), model_->state_size());
    ASSERT_EQ(jacobian.cols(), model_->action_size());
    for (int k = 0; k < model_->action_size(); ++k) {
      const double width = bounds.upper[k] - bounds.lower[k];
      if (width == 0.0) continue;
      // Central differences of our own, with a different step than the default hook's, shrunk
      // symmetrically to stay inside the bounds.
      const double h = std::min({c.jacobian_difference_step * width, a[k] - bounds.lower[k],
                                 bounds.upper[k] - a[k]});
      ASSERT_GT(h, 0.0) << "sample action on the bound; choose interior actions";
      Eigen::VectorXd plus_action = a, minus_action = a, plus, minus;
      plus_action[k] += h;
      minus_action[k] -= h;
      model_->Step(z, plus_action, &plus);
      model_->Step(z, minus_action, &minus);
      const Eigen::VectorXd expected = (plus - minus) / (2.0 * h);
      for (int i = 0; i < model_->state_size(); ++i) {
        // Relative to the column's size, or to one typical state unit per action width.
        const double reference = std::max(expected.lpNorm<Eigen::Infinity>(), scale_[i] / width);
        EXPECT_LE(std::abs(jacobian(i, k) - expected[i]), c.jacobian_tolerance * reference)
            << "d state[" << i << "] / d action[" << k << "]: " << jacobian(i, k) << " vs "
            << expected[i];
      }
    }
  });
}

TEST_P(DynamicsConformanceTest, StepBackInvertsStep) {
  if (!model_->can_step_back()) GTEST_SKIP() << "no inverse state projection";
  ForEachSample([&](const Eigen::VectorXd& z, const Eigen::VectorXd& a) {
    Eigen::VectorXd next, back;
    model_->Step(z, a, &next);
    const StepBackResult result = model_->StepBack(next, a, &back);
    // next has a predecessor (z), so "no predecessor" is wrong here.
    ASSERT_TRUE(result.ok) << result.message;
    EXPECT_LE(RelativeError(back, z), GetParam().round_trip_tolerance)
        << "back " << back.transpose();
  });
}

}  // namespace vfa::testing
