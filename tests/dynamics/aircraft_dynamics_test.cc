#include "vfa/dynamics/aircraft_dynamics.h"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "vfa/dynamics/angles.h"

namespace vfa {
namespace {

using dynamics::AircraftDynamics;
using dynamics::AircraftIntegrator;
using dynamics::DegreesToRadians;
using dynamics::LiftCurve;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

Eigen::VectorXd Vec(std::initializer_list<double> values) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(values.size()));
  int i = 0;
  for (double value : values) v[i++] = value;
  return v;
}

AircraftDynamics::Options WithIntegrator(AircraftIntegrator integrator) {
  AircraftDynamics::Options options;
  options.integrator = integrator;
  return options;
}

// A state uniformly in the default state box of the autoland task (SI units).
Eigen::VectorXd RandomBoxState(std::mt19937_64* rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  return Vec({40000.0 * unit(*rng), 12000.0 * unit(*rng), DegreesToRadians(-45.0 + 90.0 * unit(*rng)),
              350.0 * unit(*rng), -150.0 + 300.0 * unit(*rng)});
}

Eigen::VectorXd RandomAction(const AircraftDynamics& model, std::mt19937_64* rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const Box& bounds = model.action_bounds();
  return Vec({bounds.lower[0] + (bounds.upper[0] - bounds.lower[0]) * unit(*rng),
              bounds.lower[1] + (bounds.upper[1] - bounds.lower[1]) * unit(*rng)});
}

// Relative error per physical quantity: |delta position| / max(|position|, 1 m),
// |delta alpha| / max(|alpha|, 1 rad), |delta V| / max(|V|, 1 m/s). (Per component would divide a
// 1e-9 m/s error in a V_h that happens to be near 0 by 1 m/s while |V| is 100 m/s.)
double RelativeError(const Eigen::VectorXd& actual, const Eigen::VectorXd& expected) {
  const Eigen::VectorXd delta = actual - expected;
  const double position = delta.head<2>().norm() / std::max(expected.head<2>().norm(), 1.0);
  const double alpha = std::abs(delta[2]) / std::max(std::abs(expected[2]), 1.0);
  const double velocity = delta.tail<2>().norm() / std::max(expected.tail<2>().norm(), 1.0);
  return std::max({position, alpha, velocity});
}

TEST(AircraftDynamicsTest, EulerStepMatchesHandComputedCase) {
  const AircraftDynamics model;
  // Level flight at 100 m/s, alpha = 0 (c_a = 0.5), thrust 350 kN, no pitch change. By hand:
  // lift = 0.5 * 1.3 * 0.5 * 528.2 * 100^2 = 1716650 N up, drag = 0.5 * 1.3 * 2 * 10 * 100^2 =
  // 130000 N back, thrust 350000 N forward, weight 350000 * 9.81 N.
  // a_x = (350000 - 130000) / 350000 = 0.628571428571..., a_h = 4.904714285714... - 9.81.
  Eigen::VectorXd next;
  model.Step(Vec({20000.0, 5000.0, 0.0, 100.0, 0.0}), Vec({350000.0, 0.0}), &next);
  const double v_x = 100.628571428571428;
  const double v_h = -4.905285714285714;
  EXPECT_NEAR(next[0], 20000.0 - v_x, 1e-9);  // d_x decreases by V_x(t+1) (eq. 17)
  EXPECT_NEAR(next[1], 5000.0 + v_h, 1e-9);
  EXPECT_EQ(next[2], 0.0);
  EXPECT_NEAR(next[3], v_x, 1e-12);
  EXPECT_NEAR(next[4], v_h, 1e-12);
}

TEST(AircraftDynamicsTest, EulerStepUsesNextPitchForForces) {
  const AircraftDynamics model;
  // alpha 0 -> 10 degrees: c_a(10) = 1.5 and lift along (-sin 10, cos 10), p = 0.
  Eigen::VectorXd next;
  const double r = DegreesToRadians(10.0);
  model.Step(Vec({20000.0, 5000.0, 0.0, 100.0, 0.0}), Vec({0.0, r}), &next);
  const double lift = 0.5 * 1.3 * 1.5 * 528.2 * 1e4;
  EXPECT_NEAR(next[3], 100.0 + (-lift * std::sin(r) - 130000.0) / 350000.0, 1e-12);
  EXPECT_NEAR(next[4], (lift * std::cos(r)) / 350000.0 - 9.81, 1e-12);
  EXPECT_NEAR(next[2], r, 1e-15);
}

AircraftDynamics::Options FreeFall(AircraftIntegrator integrator, double drag_coefficient) {
  AircraftDynamics::Options options = WithIntegrator(integrator);
  options.model.lift_curve = LiftCurve({{-90.0, 0.0}, {90.0, 0.0}});  // no lift
  options.model.parameters.drag_coefficient = drag_coefficient;
  return options;
}

TEST(AircraftDynamicsTest, EulerFreeFallMatchesDiscreteClosedForm) {
  // No lift, thrust or drag: V_h(n) = -g n and, with eq. 17's V(t+1), h(n) = h0 - g n (n + 1) / 2.
  const AircraftDynamics model(FreeFall(AircraftIntegrator::kEuler, 0.0));
  Eigen::VectorXd z = Vec({10000.0, 8000.0, 0.0, 0.0, 0.0});
  for (int n = 1; n <= 30; ++n) {
    Eigen::VectorXd next;
    model.Step(z, Vec({0.0, 0.0}), &next);
    z = next;
    EXPECT_NEAR(z[4], -9.81 * n, 1e-10);
    EXPECT_NEAR(z[1], 8000.0 - 9.81 * n * (n + 1) / 2.0, 1e-9);
  }
  EXPECT_EQ(z[0], 10000.0);
}

TEST(AircraftDynamicsTest, CvodeFreeFallWithDragMatchesClosedForm) {
  // Vertical fall from rest with quadratic drag: v(t) = -v_T tanh(g t / v_T),
  // h(t) = h0 - v_T^2 / g ln cosh(g t / v_T), v_T = sqrt(m g / (rho c_w A / 2)).
  const AircraftDynamics model(FreeFall(AircraftIntegrator::kCvode, 2.0));
  const double g = 9.81;
  const double terminal = std::sqrt(350000.0 * g / (0.5 * 1.3 * 2.0 * 10.0));
  Eigen::VectorXd z = Vec({10000.0, 8000.0, 0.0, 0.0, 0.0});
  for (int n = 1; n <= 60; ++n) {
    Eigen::VectorXd next;
    model.Step(z, Vec({0.0, 0.0}), &next);
    z = next;
    const double x = g * n / terminal;
    // CVODE at rtol 1e-12: agreement to 1e-8 relative leaves room for accumulated error.
    EXPECT_NEAR(z[4], -terminal * std::tanh(x), 1e-8 * terminal);
    EXPECT_NEAR(z[1], 8000.0 - terminal * terminal / g * std::log(std::cosh(x)), 1e-8 * 8000.0);
  }
}

class AircraftRoundTripTest : public ::testing::TestWithParam<AircraftIntegrator> {};

TEST_P(AircraftRoundTripTest, StepBackInvertsStep) {
  AircraftDynamics::Options options = WithIntegrator(GetParam());
  if (const char* method = std::getenv("VFA_CVODE_METHOD")) {
    dynamics::FromString(method, &options.cvode.method);
  }
  if (const char* rtol = std::getenv("VFA_CVODE_RTOL")) options.cvode.relative_tolerance = std::atof(rtol);
  const AircraftDynamics model(options);
  std::mt19937_64 rng(20020101);
  int num_failed = 0;
  double worst = 0.0;
  const int num_pairs = GetParam() == AircraftIntegrator::kEuler ? 20000 : 500;
  for (int i = 0; i < num_pairs; ++i) {
    const Eigen::VectorXd z = RandomBoxState(&rng);
    const Eigen::VectorXd a = RandomAction(model, &rng);
    Eigen::VectorXd next;
    Eigen::VectorXd back;
    model.Step(z, a, &next);
    // next has a predecessor (z), so "no predecessor" is never appropriate here.
    const StepBackResult result = model.StepBack(next, a, &back);
    if (!result.ok) {
      ++num_failed;
      ADD_FAILURE() << "no predecessor found for a forward step: " << result.message;
      continue;
    }
    worst = std::max(worst, RelativeError(back, z));
    EXPECT_LE(RelativeError(back, z), 1e-9) << "z = " << z.transpose() << ", a = "
                                            << a.transpose() << ", back = " << back.transpose();
  }
  EXPECT_EQ(num_failed, 0);
  std::printf("[ finding  ] %s round trip over %d pairs: worst relative error %.3g, %d failed\n",
              dynamics::ToString(GetParam()).c_str(), num_pairs, worst, num_failed);
}

INSTANTIATE_TEST_SUITE_P(BothIntegrators, AircraftRoundTripTest,
                         ::testing::Values(AircraftIntegrator::kEuler, AircraftIntegrator::kCvode),
                         [](const ::testing::TestParamInfo<AircraftIntegrator>& param_info) {
                           return dynamics::ToString(param_info.param);
                         });

TEST(AircraftDynamicsTest, EulerStepBackReportsMissingPredecessorsAsOutcome) {
  const AircraftDynamics model;
  std::mt19937_64 rng(7);
  const int num_pairs = 20000;
  int num_missing = 0;
  for (int i = 0; i < num_pairs; ++i) {
    const Eigen::VectorXd next = RandomBoxState(&rng);
    const Eigen::VectorXd a = RandomAction(model, &rng);
    Eigen::VectorXd back;
    const StepBackResult result = model.StepBack(next, a, &back);
    if (!result.ok) {
      ++num_missing;
      EXPECT_THAT(result.message, HasSubstr("no predecessor"));
      continue;
    }
    // Whatever StepBack returns must be a true predecessor.
    Eigen::VectorXd forward;
    model.Step(back, a, &forward);
    EXPECT_LE(RelativeError(forward, next), 1e-9);
  }
  const double fraction = static_cast<double>(num_missing) / num_pairs;
  std::printf("[ finding  ] euler: %.2f%% of random (state, action) pairs in the box have no "
              "predecessor\n", 100.0 * fraction);
  // The issue reports about 15% on an independent implementation.
  EXPECT_GT(fraction, 0.05);
  EXPECT_LT(fraction, 0.30);
}

TEST(AircraftDynamicsTest, BadInputGivesClearErrors) {
  const AircraftDynamics model;
  Eigen::VectorXd next;
  const Eigen::VectorXd z = Vec({20000.0, 5000.0, 0.0, 100.0, 0.0});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT([&] { model.Step(Vec({20000.0, nan, 0.0, 100.0, 0.0}), Vec({0.0, 0.0}), &next); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("Step(): state is not finite")));
  EXPECT_THAT([&] { model.Step(z, Vec({2e6, 0.0}), &next); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("outside the action bounds")));
  EXPECT_THAT([&] { model.Step(z, Vec({0.0, DegreesToRadians(11.0)}), &next); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("outside the action bounds")));
  EXPECT_THAT([&] { model.StepBack(z, Vec({0.0}), &next); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("StepBack(): action has size 1")));
  AircraftDynamics::Options bad;
  bad.cvode.relative_tolerance = -1.0;
  EXPECT_THAT([&] { AircraftDynamics unused(bad); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("relative_tolerance")));
}

TEST(AircraftDynamicsTest, CloneAndCopiesGiveIdenticalSteps) {
  for (AircraftIntegrator integrator : {AircraftIntegrator::kEuler, AircraftIntegrator::kCvode}) {
    const AircraftDynamics model(WithIntegrator(integrator));
    const std::unique_ptr<Dynamics> clone = model.Clone();
    const Eigen::VectorXd z = Vec({25000.0, 7000.0, 0.05, 180.0, -10.0});
    const Eigen::VectorXd a = Vec({500000.0, -0.02});
    Eigen::VectorXd first;
    Eigen::VectorXd second;
    model.Step(z, a, &first);
    clone->Step(z, a, &second);
    EXPECT_EQ(first, second);
  }
}

TEST(AircraftDynamicsTest, CvodeHalvingTolerancesBarelyMovesA300StepTrajectory) {
  const AircraftDynamics::Options loose = WithIntegrator(AircraftIntegrator::kCvode);  // defaults
  AircraftDynamics::Options tight = loose;
  tight.cvode.relative_tolerance /= 2;
  tight.cvode.absolute_tolerance /= 2;
  const AircraftDynamics a(loose);
  const AircraftDynamics b(tight);
  // Open loop, constant action near level trim (141 m/s at alpha 0, thrust = drag): 300 steps.
  Eigen::VectorXd za = Vec({30000.0, 8000.0, 0.0, 141.0, 0.0});
  Eigen::VectorXd zb = za;
  const Eigen::VectorXd action = Vec({258000.0, 0.0});
  double worst_position = 0.0;
  double worst_velocity = 0.0;
  for (int t = 0; t < 300; ++t) {
    Eigen::VectorXd next;
    a.Step(za, action, &next);
    za = next;
    b.Step(zb, action, &next);
    zb = next;
    worst_position = std::max({worst_position, std::abs(za[0] - zb[0]), std::abs(za[1] - zb[1])});
    worst_velocity = std::max({worst_velocity, std::abs(za[3] - zb[3]), std::abs(za[4] - zb[4])});
  }
  std::printf("[ finding  ] cvode default tolerances vs halved over 300 steps: max |delta position| "
              "%.3g m, max |delta velocity| %.3g m/s\n", worst_position, worst_velocity);
  // Stated bound (docs/dynamics.md): 0.1 mm and 1 um/s over 300 s of flight (42 km flown).
  EXPECT_LT(worst_position, 1e-4);
  EXPECT_LT(worst_velocity, 1e-6);
}

TEST(AircraftDynamicsTest, EnumNamesRoundTrip) {
  for (AircraftIntegrator value : {AircraftIntegrator::kEuler, AircraftIntegrator::kCvode}) {
    AircraftIntegrator parsed{};
    ASSERT_TRUE(dynamics::FromString(dynamics::ToString(value), &parsed));
    EXPECT_EQ(parsed, value);
  }
  AircraftIntegrator unused{};
  EXPECT_FALSE(dynamics::FromString("rk4", &unused));
  EXPECT_THAT([] { dynamics::MakeAircraftDynamics("rk4"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("unknown integrator 'rk4'")));
  EXPECT_EQ(LiftCurve::FromString(LiftCurve::Default().ToString()).ToString(),
            LiftCurve::Default().ToString());
  EXPECT_NEAR(LiftCurve::Default().Evaluate(DegreesToRadians(10.0)), 1.5, 1e-12);
  EXPECT_NEAR(LiftCurve::Default().Evaluate(DegreesToRadians(16.0)), 2.1, 1e-12);
  EXPECT_NEAR(LiftCurve::Default().Evaluate(DegreesToRadians(23.0)), 1.65, 1e-12);
  EXPECT_THROW(LiftCurve::FromString("0:1,bad"), std::invalid_argument);
}

}  // namespace
}  // namespace vfa
