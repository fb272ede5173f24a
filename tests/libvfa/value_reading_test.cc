#include "vfa/value_reading.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "vfa/pattern_value_iteration.h"

namespace vfa {
namespace {

ValueReading Reading(ValueReading::Kind kind) {
  ValueReading reading;
  reading.kind = kind;
  reading.density_floor = 1.5;
  reading.density_exponent = 0.6;
  return reading;
}

// Three 1-D neurons with weights from the reading's Weights of values gamma^k.
RbfNetwork ThreeNeurons(const ValueReading& reading, Eigen::VectorXd* steps) {
  RbfNetwork network(1);
  const double centers[] = {0.0, 0.3, 0.5};
  for (double c : centers) {
    network.AddNeuron(Eigen::VectorXd::Constant(1, c), Eigen::VectorXd::Constant(1, 0.2), 0.0, 0.0);
  }
  *steps = Eigen::Vector3d(10.0, 14.0, 20.0);
  Eigen::VectorXd values(3);
  for (int i = 0; i < 3; ++i) values(i) = std::pow(0.98, (*steps)(i));
  Eigen::MatrixXd at(1, 3);
  at << 0.0, 0.3, 0.5;
  network.set_weights(reading.Weights(values, NeuronDensity(network, at)));
  return network;
}

TEST(ValueReadingTest, GeometricWithoutDensityIsGammaToTheWeightedMeanOfTheSteps) {
  ValueReading reading = Reading(ValueReading::Kind::kGeometric);
  reading.density_exponent = 0.0;
  Eigen::VectorXd steps;
  const RbfNetwork network = ThreeNeurons(reading, &steps);
  for (double x : {-0.4, 0.1, 0.35, 0.9}) {
    double mass = 0.0, weighted = 0.0;
    for (int i = 0; i < 3; ++i) {
      const double c = network.center(i)(0);
      const double g = std::exp(-(x - c) * (x - c) / (2 * 0.2 * 0.2));
      mass += g;
      weighted += g * steps(i);
    }
    Eigen::VectorXd v;
    reading.EvaluateBatch(network, Eigen::MatrixXd::Constant(1, 1, x), &v);
    EXPECT_NEAR(v(0), std::pow(0.98, weighted / mass), 1e-12) << "x = " << x;
  }
}

TEST(ValueReadingTest, GeometricKeepsTheRelativeDensityToItsExponent) {
  // Two copies of a neuron of value 0.5 at one place: D_i = 2 there. Read at a point where D is
  // d, V = 0.5 (d / 2)^beta.
  ValueReading reading = Reading(ValueReading::Kind::kGeometric);
  RbfNetwork network(1);
  for (int k = 0; k < 2; ++k) {
    network.AddNeuron(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Constant(1, 0.1), 0.0, 0.0);
  }
  network.set_weights(reading.Weights(Eigen::Vector2d(0.5, 0.5), Eigen::Vector2d(2.0, 2.0)));
  for (double x : {0.0, 0.05, 0.2}) {
    const double d = 2.0 * std::exp(-x * x / (2 * 0.01));
    Eigen::VectorXd v;
    reading.EvaluateBatch(network, Eigen::MatrixXd::Constant(1, 1, x), &v);
    EXPECT_NEAR(v(0), 0.5 * std::pow(d / 2.0, 0.6), 1e-12) << "x = " << x;
  }
  // Far away the density underflows and V is 0, not a ratio of underflows.
  EXPECT_EQ(reading.Value(-1e-250, 1e-250), 0.0);
}

TEST(ValueReadingTest, SumAndNormalizedAreTheirFormulas) {
  EXPECT_EQ(Reading(ValueReading::Kind::kSum).Value(0.3, 7.0), 0.3);
  EXPECT_NEAR(Reading(ValueReading::Kind::kNormalized).Value(0.3, 1.0), 0.3 / 1.5, 1e-15);
  EXPECT_NEAR(Reading(ValueReading::Kind::kNormalized).Value(0.3, 3.0), 0.1, 1e-15);
  const Eigen::Vector2d values(0.4, 1.7), density(2.0, 4.0);
  EXPECT_TRUE(Reading(ValueReading::Kind::kSum).Weights(values, density)
                  .isApprox(Eigen::Vector2d(0.2, 0.25)));  // clamped to 1, over D
  EXPECT_TRUE(Reading(ValueReading::Kind::kNormalized).Weights(values, density)
                  .isApprox(Eigen::Vector2d(0.4, 1.0)));
  EXPECT_NEAR(Reading(ValueReading::Kind::kGeometric).Weights(values, density)(1),
              -0.6 * std::log(4.0), 1e-15);
}

TEST(ValueReadingTest, GradientsMatchFiniteDifferences) {
  // N and D as smooth functions of a 2-D parameter t, the reading's chain rule against central
  // differences; the normalised reading on both sides of its floor.
  auto numerator = [](const Eigen::Vector2d& t) { return -1.3 + 0.4 * t(0) - 0.2 * t(1) * t(1); };
  auto density = [](const Eigen::Vector2d& t) { return 1.2 + 0.5 * std::sin(t(0)) + 0.3 * t(1); };
  for (const auto kind : {ValueReading::Kind::kSum, ValueReading::Kind::kNormalized,
                          ValueReading::Kind::kGeometric}) {
    const ValueReading reading = Reading(kind);
    for (const Eigen::Vector2d& t : {Eigen::Vector2d(0.2, -0.5), Eigen::Vector2d(1.0, 0.8)}) {
      const Eigen::Vector2d gn(0.4, -0.4 * t(1)), gd(0.5 * std::cos(t(0)), 0.3);
      double value = 0.0;
      Eigen::VectorXd gradient;
      reading.ValueAndGradient(numerator(t), density(t), gn, gd, &value, &gradient);
      EXPECT_EQ(value, reading.Value(numerator(t), density(t)));
      for (int k = 0; k < 2; ++k) {
        const double h = 1e-6;
        Eigen::Vector2d up = t, down = t;
        up(k) += h;
        down(k) -= h;
        const double fd = (reading.Value(numerator(up), density(up)) -
                           reading.Value(numerator(down), density(down))) / (2 * h);
        EXPECT_NEAR(gradient(k), fd, 1e-7) << "kind " << static_cast<int>(kind) << ", k " << k;
      }
    }
  }
}

TEST(ValueReadingTest, BadOptionsAndNamesAreRefused) {
  std::string error;
  ValueReading reading;
  reading.density_exponent = -0.1;
  EXPECT_FALSE(reading.IsValid(&error));
  EXPECT_NE(error.find("density_exponent"), std::string::npos);
  reading = ValueReading();
  reading.log_floor = 0.0;
  EXPECT_FALSE(reading.IsValid(&error));
  EXPECT_NE(error.find("log_floor"), std::string::npos);
  reading = ValueReading();
  reading.density_floor = std::nan("");
  EXPECT_FALSE(reading.IsValid(&error));
  EXPECT_TRUE(ValueReading().IsValid(&error));
  EXPECT_EQ(ValueReadingKind("geometric"), ValueReading::Kind::kGeometric);
  EXPECT_THROW(ValueReadingKind("mean"), std::invalid_argument);
  reading = Reading(ValueReading::Kind::kGeometric);
  EXPECT_THROW(reading.Weights(Eigen::Vector2d(0.5, 0.5), Eigen::Vector2d(1.0, 0.0)),
               std::invalid_argument);
  EXPECT_THROW(reading.Weights(Eigen::Vector2d(0.5, 0.5), Eigen::VectorXd::Ones(3)),
               std::invalid_argument);
}

}  // namespace
}  // namespace vfa
