// CvodeIntegrator: closed-form answers forwards and backwards for both methods, and solver
// failures that come back as a StepStatus with CVODE's flag name (never an abort).
#include "vfa/dynamics/cvode_integrator.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "vfa/dynamics/aircraft_dynamics.h"
#include "vfa/dynamics/autoland_episodes.h"

namespace vfa {
namespace {

using dynamics::AircraftDynamics;
using dynamics::AircraftIntegrator;
using dynamics::ContinuousDynamics;
using dynamics::CvodeIntegrator;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

// dx/dt = u * x (scalar), x(t) = x0 exp(u t).
class Exponential final : public ContinuousDynamics {
 public:
  int state_size() const override { return 1; }
  int input_size() const override { return 1; }
  bool CalcDerivatives(CRef x, CRef u, Eigen::Ref<Eigen::VectorXd> derivatives) const override {
    derivatives[0] = u[0] * x[0];
    return true;
  }
};

// A right-hand side that fails in a chosen way once x exceeds a threshold (or always).
class Failing final : public ContinuousDynamics {
 public:
  enum class Mode { kReturnFalse, kNonFinite, kThrow };
  Failing(Mode mode, double threshold) : mode_(mode), threshold_(threshold) {}
  int state_size() const override { return 1; }
  int input_size() const override { return 1; }
  bool CalcDerivatives(CRef x, CRef u, Eigen::Ref<Eigen::VectorXd> derivatives) const override {
    derivatives[0] = u[0];
    if (x[0] < threshold_) return true;
    switch (mode_) {
      case Mode::kReturnFalse:
        return false;
      case Mode::kNonFinite:
        derivatives[0] = std::numeric_limits<double>::quiet_NaN();
        return true;
      case Mode::kThrow:
        throw std::runtime_error("model exploded");
    }
    return true;
  }

 private:
  Mode mode_;
  double threshold_;
};

Eigen::VectorXd Scalar(double value) { return Eigen::VectorXd::Constant(1, value); }

class CvodeMethodTest : public ::testing::TestWithParam<CvodeIntegrator::Method> {};

TEST_P(CvodeMethodTest, ForwardAndBackwardMatchTheClosedForm) {
  CvodeIntegrator::Options options;
  options.method = GetParam();
  CvodeIntegrator integrator(1, options);
  const Exponential model;
  Eigen::VectorXd x = Scalar(2.0);
  ASSERT_TRUE(integrator.Integrate(model, Scalar(-0.7), 1.0, &x).ok);
  // CVODE controls the local error (rtol 1e-12), not the global one; over a 1 s solve BDF's
  // global error reaches about 8e-10 relative on the growing (backward) direction, Adams' less.
  // 1e-8 relative: two orders above rtol times the step count, far below any physical effect.
  const double tolerance = 1e-8;
  EXPECT_NEAR(x[0], 2.0 * std::exp(-0.7), tolerance * x[0]);
  // Backwards in time (duration < 0): x(-1) = x(0) exp(0.7).
  Eigen::VectorXd y = Scalar(2.0);
  ASSERT_TRUE(integrator.Integrate(model, Scalar(-0.7), -1.0, &y).ok);
  EXPECT_NEAR(y[0], 2.0 * std::exp(0.7), tolerance * y[0]);
  // There and back.
  ASSERT_TRUE(integrator.Integrate(model, Scalar(-0.7), 1.0, &y).ok);
  EXPECT_NEAR(y[0], 2.0, tolerance * 2.0);
  // A wrong sign of the backward direction would be off by a factor exp(1.4): not close.
  EXPECT_GT(std::abs(y[0] - 2.0 * std::exp(-1.4)), 1.0);
  EXPECT_GT(integrator.last_num_internal_steps(), 0);
}

INSTANTIATE_TEST_SUITE_P(BothMethods, CvodeMethodTest,
                         ::testing::Values(CvodeIntegrator::Method::kBdf,
                                           CvodeIntegrator::Method::kAdams),
                         [](const ::testing::TestParamInfo<CvodeIntegrator::Method>& method_info) {
                           return dynamics::ToString(method_info.param);
                         });

TEST(CvodeIntegratorTest, TooFewInternalStepsIsReportedWithTheFlagName) {
  CvodeIntegrator::Options options;
  options.max_internal_steps = 2;  // far too few for rtol 1e-12 over a second
  CvodeIntegrator integrator(1, options);
  Eigen::VectorXd x = Scalar(1.0);
  const StepStatus status = integrator.Integrate(Exponential(), Scalar(-3.0), 1.0, &x);
  EXPECT_FALSE(status.ok);
  EXPECT_THAT(status.message, HasSubstr("CV_TOO_MUCH_WORK"));
}

TEST(CvodeIntegratorTest, AbsurdToleranceIsReportedWithTheFlagName) {
  CvodeIntegrator::Options options;
  options.relative_tolerance = 1e-300;  // below round-off: CVODE refuses
  options.absolute_tolerance = 1e-300;
  CvodeIntegrator integrator(1, options);
  Eigen::VectorXd x = Scalar(1.0);
  const StepStatus status = integrator.Integrate(Exponential(), Scalar(-3.0), 1.0, &x);
  EXPECT_FALSE(status.ok);
  EXPECT_THAT(status.message, HasSubstr("CV_TOO_MUCH_ACC"));
}

TEST(CvodeIntegratorTest, FailingRightHandSidesAreReportedNotAborted) {
  CvodeIntegrator integrator(1);
  for (Failing::Mode mode : {Failing::Mode::kReturnFalse, Failing::Mode::kNonFinite}) {
    // Fails from the first evaluation.
    Eigen::VectorXd x = Scalar(1.0);
    StepStatus status = integrator.Integrate(Failing(mode, 0.0), Scalar(1.0), 1.0, &x);
    EXPECT_FALSE(status.ok);
    EXPECT_THAT(status.message, HasSubstr("CV_FIRST_RHSFUNC_ERR"));
    // Fails mid-way, repeatedly (CVODE retries smaller steps, then gives up). Inside BDF's
    // Newton iteration a recoverable RHS error counts as a corrector convergence failure.
    x = Scalar(0.0);
    status = integrator.Integrate(Failing(mode, 0.5), Scalar(1.0), 1.0, &x);
    EXPECT_FALSE(status.ok);
    EXPECT_THAT(status.message, ::testing::AnyOf(HasSubstr("CV_REPTD_RHSFUNC_ERR"),
                                                 HasSubstr("CV_RHSFUNC_FAIL"),
                                                 HasSubstr("CV_CONV_FAILURE")));
    EXPECT_THAT(status.message, HasSubstr("at t = 0.5"));
  }
}

TEST(CvodeIntegratorTest, ExceptionInTheRightHandSideIsRethrownAfterCvodeReturns) {
  CvodeIntegrator integrator(1);
  Eigen::VectorXd x = Scalar(0.0);
  EXPECT_THAT([&] { integrator.Integrate(Failing(Failing::Mode::kThrow, 0.5), Scalar(1.0), 1.0, &x); },
              ThrowsMessage<std::runtime_error>(HasSubstr("model exploded")));
}

TEST(CvodeIntegratorTest, RecoversAfterAFailure) {
  CvodeIntegrator integrator(1);
  Eigen::VectorXd x = Scalar(1.0);
  ASSERT_FALSE(integrator.Integrate(Failing(Failing::Mode::kReturnFalse, 0.0), Scalar(1.0), 1.0,
                                    &x).ok);
  EXPECT_THROW(integrator.Integrate(Failing(Failing::Mode::kThrow, 0.0), Scalar(1.0), 1.0, &x),
               std::runtime_error);
  // Reinitialised, not poisoned: the next solve equals a fresh integrator's, bit for bit.
  Eigen::VectorXd after = Scalar(2.0);
  ASSERT_TRUE(integrator.Integrate(Exponential(), Scalar(-0.7), 1.0, &after).ok);
  CvodeIntegrator fresh(1);
  Eigen::VectorXd expected = Scalar(2.0);
  ASSERT_TRUE(fresh.Integrate(Exponential(), Scalar(-0.7), 1.0, &expected).ok);
  EXPECT_EQ(after, expected);
}

TEST(CvodeIntegratorTest, BadArgumentsThrow) {
  CvodeIntegrator integrator(1);
  Eigen::VectorXd x = Scalar(1.0);
  EXPECT_THAT([&] { integrator.Integrate(Exponential(), Scalar(1.0), std::nan(""), &x); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("Integrate(): duration")));
  EXPECT_THAT([&] { integrator.Integrate(Exponential(), Scalar(1.0), 1.0, nullptr); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("Integrate(): x is null")));
  Eigen::VectorXd two = Eigen::VectorXd::Zero(2);
  EXPECT_THAT([&] { integrator.Integrate(Exponential(), Scalar(1.0), 1.0, &two); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("Integrate(): x has size 2")));
  CvodeIntegrator::Options bad;
  bad.max_internal_steps = 0;
  EXPECT_THAT([&] { CvodeIntegrator unused(1, bad); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("max_internal_steps")));
  CvodeIntegrator::Method method{};
  EXPECT_FALSE(dynamics::FromString("rk45", &method));
}

// Through the aircraft: the failure is a StepStatus from TryStep, NaN from Step, and an episode
// that ends as step-failed with the flag in its message.
TEST(CvodeIntegratorTest, AircraftStepFailureIsAnOutcome) {
  AircraftDynamics::Options options;
  options.integrator = AircraftIntegrator::kCvode;
  options.cvode.max_internal_steps = 3;
  const AircraftDynamics aircraft(options);
  const Eigen::VectorXd z = (Eigen::VectorXd(5) << 25000.0, 7000.0, 0.0, 180.0, -10.0).finished();
  const Eigen::VectorXd a = (Eigen::VectorXd(2) << 500000.0, 0.01).finished();
  Eigen::VectorXd next;
  const StepStatus status = aircraft.TryStep(z, a, &next);
  EXPECT_FALSE(status.ok);
  EXPECT_THAT(status.message, HasSubstr("CV_TOO_MUCH_WORK"));
  aircraft.Step(z, a, &next);
  EXPECT_EQ(next.size(), 5);
  EXPECT_TRUE(next.array().isNaN().all());
  const StepBackResult back = aircraft.StepBack(z, a, &next);
  EXPECT_FALSE(back.ok);
  EXPECT_THAT(back.message, HasSubstr("CV_TOO_MUCH_WORK"));

  // A finite state whose forces overflow (|V|^2 = inf): a non-finite right-hand side.
  const AircraftDynamics default_cvode([] {
    AircraftDynamics::Options o;
    o.integrator = AircraftIntegrator::kCvode;
    return o;
  }());
  const Eigen::VectorXd fast = (Eigen::VectorXd(5) << 25000.0, 7000.0, 0.0, 1e160, 0.0).finished();
  const StepStatus overflow = default_cvode.TryStep(fast, a, &next);
  EXPECT_FALSE(overflow.ok);
  EXPECT_THAT(overflow.message, HasSubstr("CV_FIRST_RHSFUNC_ERR"));

  dynamics::AutolandRunOptions run;
  run.integrator = "cvode";
  run.dynamics.cvode.max_internal_steps = 3;
  run.runs = 2;
  const dynamics::AutolandSummary summary = dynamics::RunAutolandEpisodes(run);
  EXPECT_EQ(summary.outcomes.at("step-failed"), 2);
  ASSERT_FALSE(summary.traces.empty());
  EXPECT_THAT(summary.traces[0].message, HasSubstr("CV_TOO_MUCH_WORK"));
}

}  // namespace
}  // namespace vfa
