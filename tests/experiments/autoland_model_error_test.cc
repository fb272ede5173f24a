// ModelErrorAlongFlights: the one-step errors of P+ and P- along traced evaluation episodes,
// against models whose errors are known exactly.

#include <cmath>
#include <memory>
#include <stdexcept>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "autoland/autoland_model_error.h"
#include "vfa/dynamics/aircraft_dynamics.h"
#include "vfa/dynamics/autoland.h"

namespace vfa::experiments {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

// The simulator with a constant offset (SI units) added to every successor and predecessor.
class OffsetModel final : public Dynamics {
 public:
  OffsetModel(std::shared_ptr<const Dynamics> truth, Eigen::VectorXd forward_offset,
              Eigen::VectorXd inverse_offset)
      : Dynamics(truth->state_size(), truth->action_size(), truth->time_step(),
                 truth->action_bounds()),
        truth_(std::move(truth)),
        forward_offset_(std::move(forward_offset)),
        inverse_offset_(std::move(inverse_offset)) {}
  std::unique_ptr<Dynamics> Clone() const override {
    return std::make_unique<OffsetModel>(*this);
  }

 private:
  void DoStep(CRef state, CRef action, Eigen::VectorXd* next) const override {
    truth_->Step(state, action, next);
    *next += forward_offset_;
  }
  bool DoCanStepBack() const override { return true; }
  StepBackResult DoStepBack(CRef next, CRef action, Eigen::VectorXd* state) const override {
    const StepBackResult r = truth_->StepBack(next, action, state);
    *state += inverse_offset_;
    return r;
  }
  std::shared_ptr<const Dynamics> truth_;
  Eigen::VectorXd forward_offset_, inverse_offset_;
};

// A traced episode of `steps` true steps from `start` under a fixed gentle action.
dynamics::AutolandEpisode TracedEpisode(const Dynamics& truth, const Eigen::VectorXd& start,
                                        int steps, dynamics::AutolandOutcome outcome) {
  dynamics::AutolandEpisode e;
  e.outcome = outcome;
  e.steps = steps;
  e.states.resize(5, steps + 1);
  e.actions.resize(2, steps);
  e.states.col(0) = start;
  const Eigen::Vector2d action(0.3 * truth.action_bounds().upper[0], 0.0);
  Eigen::VectorXd next(5);
  for (int t = 0; t < steps; ++t) {
    e.actions.col(t) = action;
    truth.Step(e.states.col(t), action, &next);
    e.states.col(t + 1) = next;
  }
  return e;
}

Eigen::VectorXd State(double d_x_km, double d_h_m, double v_x_kmh, double v_h_kmh) {
  Eigen::VectorXd z(5);
  z << d_x_km * 1000.0, d_h_m, 0.0, v_x_kmh / 3.6, v_h_kmh / 3.6;
  return z;
}

TEST(AutolandModelErrorTest, ConstantOffsetsComeOutAsTheMeanAndMedianInPaperUnits) {
  const std::shared_ptr<const Dynamics> truth(dynamics::MakeAircraftDynamics("euler"));
  Eigen::VectorXd forward_offset = Eigen::VectorXd::Zero(5), inverse_offset = forward_offset;
  forward_offset[4] = 1.0;    // V_h +1 m/s = +3.6 km/h
  inverse_offset[1] = -20.0;  // d_h -20 m = -0.02 km
  const OffsetModel model(truth, forward_offset, inverse_offset);
  std::vector<dynamics::AutolandEpisode> episodes = {
      TracedEpisode(*truth, State(25.0, 6000.0, 600.0, 0.0), 6, dynamics::AutolandOutcome::kLanded),
      TracedEpisode(*truth, State(10.0, 3500.0, 500.0, -50.0), 4,
                    dynamics::AutolandOutcome::kOvershoot),
      dynamics::AutolandEpisode{}};  // untraced: skipped
  episodes.back().steps = 300;
  const nlohmann::json out = ModelErrorAlongFlights(model, &model, episodes);
  EXPECT_EQ(out["traced_episodes"], 2);
  EXPECT_EQ(out["steps"], 10);
  EXPECT_EQ(out["p_minus_no_predecessor"], 0);
  for (const char* outcome : {"landed", "overshoot"}) {
    SCOPED_TRACE(outcome);
    ASSERT_EQ(out["p_plus"][outcome].size(), 1u);  // every step above 3000 m
    const nlohmann::json& plus = out["p_plus"][outcome][0];
    const nlohmann::json& minus = out["p_minus"][outcome][0];
    EXPECT_EQ(plus["d_h_low_m"], 3000.0);
    EXPECT_FALSE(plus.contains("d_h_high_m"));
    for (int d = 0; d < 5; ++d) {
      const double expected_plus = d == 4 ? 3.6 : 0.0, expected_minus = d == 1 ? -0.02 : 0.0;
      EXPECT_NEAR(plus["mean"][d].get<double>(), expected_plus, 1e-9) << d;
      EXPECT_NEAR(plus["median_abs"][d].get<double>(), std::abs(expected_plus), 1e-9) << d;
      EXPECT_NEAR(minus["mean"][d].get<double>(), expected_minus, 1e-9) << d;
      EXPECT_NEAR(minus["median_abs"][d].get<double>(), std::abs(expected_minus), 1e-9) << d;
    }
  }
  EXPECT_EQ(out["p_plus"]["landed"][0]["steps"], 6);
  EXPECT_EQ(out["p_plus"]["overshoot"][0]["steps"], 4);
  // Without an inverse only P+ is measured.
  EXPECT_TRUE(ModelErrorAlongFlights(model, nullptr, episodes)["p_minus"].is_null());
}

TEST(AutolandModelErrorTest, StepsGoToTheHeightBandOfTheirStateAndTheTruthHasNoError) {
  const std::shared_ptr<const Dynamics> truth(dynamics::MakeAircraftDynamics("euler"));
  // Sinking at 900 km/h (250 m per step) from 1100 m: states at 1100, 850, 600, 350, 100 m
  // and below, so bands [250, 1000) and [1000, 3000) and lower ones all get steps.
  const dynamics::AutolandEpisode e =
      TracedEpisode(*truth, State(20.0, 1100.0, 600.0, -900.0), 5,
                    dynamics::AutolandOutcome::kCrashed);
  int expected[5] = {0, 0, 0, 0, 0};
  for (int t = 0; t < 5; ++t) {
    const double h = e.states(1, t);
    int band = 0;
    while (band + 1 < 5 && h >= kModelErrorBandsM[band + 1]) ++band;
    ++expected[band];
  }
  ASSERT_GE(expected[2] + expected[1] + expected[0], 2);  // the climb-free descent crosses bands
  const nlohmann::json out = ModelErrorAlongFlights(*truth, truth.get(), {e});
  int total = 0;
  for (const nlohmann::json& band : out["p_plus"]["crashed"]) {
    int b = 0;
    while (kModelErrorBandsM[b] != band["d_h_low_m"].get<double>()) ++b;
    EXPECT_EQ(band["steps"].get<int>(), expected[b]) << b;
    total += band["steps"].get<int>();
    for (int d = 0; d < 5; ++d) EXPECT_NEAR(band["mean"][d].get<double>(), 0.0, 1e-9);
  }
  EXPECT_EQ(total, 5);
}

TEST(AutolandModelErrorTest, ATraceWhoseStatesAndActionsDisagreeIsRefused) {
  const std::shared_ptr<const Dynamics> truth(dynamics::MakeAircraftDynamics("euler"));
  dynamics::AutolandEpisode e = TracedEpisode(*truth, State(25.0, 6000.0, 600.0, 0.0), 3,
                                              dynamics::AutolandOutcome::kLanded);
  e.actions.conservativeResize(2, 2);
  EXPECT_THAT([&] { ModelErrorAlongFlights(*truth, nullptr, {e}); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("ModelErrorAlongFlights()")));
}

}  // namespace
}  // namespace vfa::experiments
