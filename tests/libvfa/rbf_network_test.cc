#include "vfa/rbf_network.h"

#include <cmath>
#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "testing/gradient_check.h"
#include "testing/problems.h"

namespace vfa {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;
using Shape = RbfNetwork::Shape;

class RbfNetworkShapeTest : public ::testing::TestWithParam<Shape> {};

INSTANTIATE_TEST_SUITE_P(BothShapes, RbfNetworkShapeTest,
                         ::testing::Values(Shape::kIsotropic, Shape::kDiagonal),
                         [](const auto& param_info) { return std::string(ToString(param_info.param)); });

TEST(RbfNetworkTest, SingleNeuronMatchesFormula) {
  RbfNetwork network(2);
  network.AddNeuron(Eigen::Vector2d(0.5, -1.0), Eigen::VectorXd::Constant(1, 0.7), 2.0, 0.25);
  const Eigen::Vector2d z(1.0, 0.5);
  const double r2 = 0.25 + 2.25;
  EXPECT_NEAR(network.Evaluate(Eigen::VectorXd(z)), 2.0 * std::exp(-r2 / (2 * 0.49)) - 0.25, 1e-15);
}

TEST(RbfNetworkTest, DiagonalNeuronMatchesFormula) {
  RbfNetwork network(2, Shape::kDiagonal);
  network.AddNeuron(Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.5, 2.0), 1.5, -0.5);
  const Eigen::VectorXd z = Eigen::Vector2d(1.0, 1.0);
  const double expected = 1.5 * std::exp(-(1.0 / (2 * 0.25) + 1.0 / (2 * 4.0))) + 0.5;
  EXPECT_NEAR(network.Evaluate(z), expected, 1e-15);
}

TEST(RbfNetworkTest, SetWeightsReplacesOnlyTheWeights) {
  RbfNetwork net(2);
  net.AddNeuron(Eigen::Vector2d(0.0, 0.0), Eigen::VectorXd::Constant(1, 0.5), 1.0, 0.25);
  net.AddNeuron(Eigen::Vector2d(1.0, 0.5), Eigen::VectorXd::Constant(1, 0.3), -2.0, 0.0);
  const Eigen::Vector2d z(0.4, 0.2);
  const Eigen::VectorXd g = net.GaussianFactors(z);
  net.set_weights(Eigen::Vector2d(3.0, 0.5));
  EXPECT_NEAR(net.Evaluate(z), 3.0 * g(0) + 0.5 * g(1) - 0.25, 1e-14);
  EXPECT_EQ(net.weight(0), 3.0);
  EXPECT_EQ(net.threshold(0), 0.25);
  EXPECT_EQ(net.center(1), Eigen::Vector2d(1.0, 0.5));
  EXPECT_THROW(net.set_weights(Eigen::Vector3d::Ones()), std::invalid_argument);
  EXPECT_THROW(net.set_weights(Eigen::Vector2d(1.0, std::nan(""))), std::invalid_argument);
  EXPECT_EQ(net.weight(1), 0.5);  // a refused call changes nothing
}

TEST(RbfNetworkTest, CountsParameters) {
  RbfNetwork iso(5), diag(5, Shape::kDiagonal);
  for (int i = 0; i < 3; ++i) {
    iso.AddNeuron(Eigen::VectorXd::Zero(5), Eigen::VectorXd::Ones(1), 1, 0);
    diag.AddNeuron(Eigen::VectorXd::Zero(5), Eigen::VectorXd::Ones(5), 1, 0);
  }
  EXPECT_EQ(iso.num_parameters(), 3 * (5 + 3));   // d + 3 per neuron, as in the paper
  EXPECT_EQ(diag.num_parameters(), 3 * (2 * 5 + 2));
}

TEST_P(RbfNetworkShapeTest, BatchEqualsPointwise) {
  // 37 neurons: not a multiple of the SIMD packet, so the padding path is exercised; 600 more
  // cross the kernel's block boundary.
  for (int neurons : {1, 37, 637}) {
    const RbfNetwork network = testing::RandomNetwork(5, GetParam(), neurons, 11 + neurons);
    const Eigen::MatrixXd points = testing::UniformPoints(5, 50, 3);
    Eigen::VectorXd values;
    network.EvaluateBatch(points, &values);
    ASSERT_EQ(values.size(), 50);
    for (int j = 0; j < 50; ++j) {
      // Same kernel both ways, so agreement is to rounding.
      EXPECT_NEAR(values(j), network.Evaluate(Eigen::VectorXd(points.col(j))), 1e-12);
      EXPECT_NEAR(values(j), network.Evaluate(points.col(j)), 1e-12);
    }
  }
}

TEST_P(RbfNetworkShapeTest, BatchOnThreadsIsTheOneThreadBatchBitForBit) {
  const RbfNetwork network = testing::RandomNetwork(5, GetParam(), 637, 5);
  // 1000 points: fifteen whole blocks of 64 and a partial one.
  const Eigen::MatrixXd points = testing::UniformPoints(5, 1000, 8);
  Eigen::VectorXd one;
  network.EvaluateBatch(points, &one);
  for (int threads : {1, 2, 3, 7}) {
    Eigen::VectorXd shared;
    network.EvaluateBatch(points, &shared, threads);
    ASSERT_EQ(shared.size(), one.size());
    for (Eigen::Index j = 0; j < one.size(); ++j) {
      ASSERT_EQ(shared(j), one(j)) << "point " << j << ", " << threads << " threads";
    }
  }
  Eigen::VectorXd none;
  network.EvaluateBatch(Eigen::MatrixXd(5, 0), &none, 2);
  EXPECT_EQ(none.size(), 0);
  EXPECT_THAT([&] { network.EvaluateBatch(points, &none, 0); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("RbfNetwork::EvaluateBatch(): threads is 0, expected >= 1")));
}

TEST_P(RbfNetworkShapeTest, BatchMatchesScalarReference) {
  const RbfNetwork network = testing::RandomNetwork(3, GetParam(), 50, 5);
  const Eigen::MatrixXd points = testing::UniformPoints(3, 20, 9);
  Eigen::VectorXd values;
  network.EvaluateBatch(points, &values);
  for (int j = 0; j < 20; ++j) {
    double reference = 0;
    for (int i = 0; i < network.num_neurons(); ++i) {
      const Eigen::VectorXd diff = points.col(j) - network.center(i);
      const Eigen::VectorXd sigma = network.sigma(i);
      double q = 0;
      for (int k = 0; k < 3; ++k) {
        const double s = sigma(sigma.size() == 1 ? 0 : k);
        q += diff(k) * diff(k) / (2 * s * s);
      }
      reference += network.weight(i) * std::exp(-q) - network.threshold(i);
    }
    // Eigen's vectorised exp is accurate to a few ulp; 50 terms of size <= 1.
    EXPECT_NEAR(values(j), reference, 1e-13);
  }
}

TEST(RbfNetworkTest, DiagonalWithEqualSigmasEqualsIsotropic) {
  const RbfNetwork iso = testing::RandomNetwork(4, Shape::kIsotropic, 30, 21);
  RbfNetwork diag(4, Shape::kDiagonal);
  for (int i = 0; i < iso.num_neurons(); ++i) {
    diag.AddNeuron(iso.center(i), Eigen::VectorXd::Constant(4, iso.sigma(i)(0)), iso.weight(i),
                   iso.threshold(i));
  }
  const Eigen::MatrixXd points = testing::UniformPoints(4, 40, 8);
  Eigen::VectorXd a, b;
  iso.EvaluateBatch(points, &a);
  diag.EvaluateBatch(points, &b);
  EXPECT_LT((a - b).lpNorm<Eigen::Infinity>(), 1e-13);
  const Eigen::VectorXd z = points.col(0);
  EXPECT_LT((iso.Gradient(z) - diag.Gradient(z)).lpNorm<Eigen::Infinity>(), 1e-13);
}

TEST_P(RbfNetworkShapeTest, InputGradientMatchesCentralDifferences) {
  RbfNetwork network = testing::RandomNetwork(5, GetParam(), 40, 31);
  // A non-trivial scaling, so the chain rule through it is checked too.
  network.set_input_scaling(Eigen::VectorXd::Constant(5, -0.5), Eigen::VectorXd::LinSpaced(5, 0.5, 2));
  // Points whose feature coordinates lie in the neurons' [0, 1]^5 cloud, where the gradient is
  // O(1e-2..1) and a relative comparison is meaningful (far away it is below the noise of the
  // central difference itself).
  const Eigen::MatrixXd features = testing::UniformPoints(5, 10, 4);
  for (int j = 0; j < features.cols(); ++j) {
    const Eigen::VectorXd z =
        (features.col(j).array() / network.input_scale().array() + network.input_offset().array())
            .matrix();
    EXPECT_GT(network.Gradient(z).norm(), 1e-3);
    const Eigen::VectorXd numeric = testing::CentralDifferenceGradient(
        [&](const Eigen::VectorXd& x) { return network.Evaluate(x); }, z);
    // Central differences with h = 1e-6 on O(1) smooth functions are good to ~1e-9.
    EXPECT_LT(testing::MaxRelativeError(network.Gradient(z), numeric), 1e-7) << "point " << j;
  }
}

TEST_P(RbfNetworkShapeTest, ParameterGradientMatchesCentralDifferences) {
  RbfNetwork network = testing::RandomNetwork(3, GetParam(), 12, 41);
  network.set_input_scaling(Eigen::Vector3d(0.1, 0.2, -0.3), Eigen::Vector3d(1.5, 0.8, 1.2));
  const Eigen::VectorXd theta = network.parameters();
  const Eigen::MatrixXd points = testing::UniformPoints(3, 6, 17);
  for (int j = 0; j < points.cols(); ++j) {
    const Eigen::VectorXd z = points.col(j);
    const Eigen::VectorXd numeric = testing::CentralDifferenceGradient(
        [&](const Eigen::VectorXd& params) {
          RbfNetwork copy = network;
          copy.set_parameters(params);
          return copy.Evaluate(z);
        },
        theta);
    // Covers every block (mu, sigma, w, theta) of every neuron.
    EXPECT_LT(testing::MaxRelativeError(network.ParameterGradient(z), numeric), 1e-7);
  }
}

TEST_P(RbfNetworkShapeTest, ParameterJacobianRowsEqualParameterGradients) {
  RbfNetwork network = testing::RandomNetwork(3, GetParam(), 12, 43);
  network.set_input_scaling(Eigen::Vector3d(0.1, 0.2, -0.3), Eigen::Vector3d(1.5, 0.8, 1.2));
  const Eigen::MatrixXd points = testing::UniformPoints(3, 9, 19);
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> jacobian(
      9, network.num_parameters());
  network.ParameterJacobian(points, jacobian);
  for (int j = 0; j < points.cols(); ++j) {
    // ParameterGradient is checked against central differences above.
    EXPECT_LT(testing::MaxRelativeError(jacobian.row(j).transpose(),
                                        network.ParameterGradient(points.col(j))),
              1e-14)
        << "point " << j;
  }
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> wrong(9, 3);
  EXPECT_THROW(network.ParameterJacobian(points, wrong), std::invalid_argument);
}

TEST_P(RbfNetworkShapeTest, SquaredErrorGradientMatchesCentralDifferences) {
  const RbfNetwork network = testing::RandomNetwork(2, GetParam(), 9, 51);
  const Eigen::MatrixXd points = testing::UniformPoints(2, 30, 6);
  const Eigen::VectorXd targets = testing::EvaluateTarget(&testing::BumpPlusSine, points);
  Eigen::VectorXd analytic;
  const double cost = network.SquaredError(points, targets, &analytic);
  Eigen::VectorXd values;
  network.EvaluateBatch(points, &values);
  EXPECT_NEAR(cost, 0.5 * (values - targets).squaredNorm(), 1e-12);  // eq. 7
  const Eigen::VectorXd numeric = testing::CentralDifferenceGradient(
      [&](const Eigen::VectorXd& params) {
        RbfNetwork copy = network;
        copy.set_parameters(params);
        return copy.SquaredError(points, targets);
      },
      network.parameters());
  EXPECT_LT(testing::MaxRelativeError(analytic, numeric), 1e-7);
  // And it is the sum of residual-weighted single-point gradients (eq. 19-22).
  Eigen::VectorXd summed = Eigen::VectorXd::Zero(network.num_parameters());
  for (int j = 0; j < points.cols(); ++j) {
    summed += (values(j) - targets(j)) * network.ParameterGradient(points.col(j));
  }
  EXPECT_LT(testing::MaxRelativeError(analytic, summed), 1e-12);
}

// SquaredError has a fixed-dimension kernel for 1 to 8 inputs and a generic one beyond, and
// pads neuron counts to SIMD packets: check both kernels, with a count that is not a multiple
// of the packet, against the per-point gradients and finite differences.
TEST_P(RbfNetworkShapeTest, SquaredErrorMatchesPointwiseSumsInEveryKernel) {
  for (int dim : {1, 5, 9}) {
    const RbfNetwork network = testing::RandomNetwork(dim, GetParam(), 13, 70 + dim);
    const Eigen::MatrixXd points = testing::UniformPoints(dim, 25, 80 + dim);
    Eigen::VectorXd targets(points.cols());
    for (Eigen::Index j = 0; j < points.cols(); ++j) targets(j) = std::sin(3 * points.col(j).sum());
    Eigen::VectorXd analytic;
    const double cost = network.SquaredError(points, targets, &analytic);
    EXPECT_DOUBLE_EQ(cost, network.SquaredError(points, targets)) << "dim " << dim;
    Eigen::VectorXd values;
    network.EvaluateBatch(points, &values);
    EXPECT_NEAR(cost, 0.5 * (values - targets).squaredNorm(), 1e-12) << "dim " << dim;
    Eigen::VectorXd summed = Eigen::VectorXd::Zero(network.num_parameters());
    for (int j = 0; j < points.cols(); ++j) {
      summed += (values(j) - targets(j)) * network.ParameterGradient(points.col(j));
    }
    EXPECT_LT(testing::MaxRelativeError(analytic, summed), 1e-12) << "dim " << dim;
    const Eigen::VectorXd numeric = testing::CentralDifferenceGradient(
        [&](const Eigen::VectorXd& params) {
          RbfNetwork copy = network;
          copy.set_parameters(params);
          return copy.SquaredError(points, targets);
        },
        network.parameters());
    EXPECT_LT(testing::MaxRelativeError(analytic, numeric), 1e-7) << "dim " << dim;
  }
}

// A neuron far from every point (Gaussian factor below exp(-700)) contributes exactly 0 to the
// cost and its gradient entries (except the threshold's, -sum r), and leaves the others as they
// were without it: its factors are flushed to 0 rather than carried as subnormal numbers.
TEST_P(RbfNetworkShapeTest, SquaredErrorIgnoresAFarNeuronExactly) {
  for (int dim : {2, 9}) {
    RbfNetwork network = testing::RandomNetwork(dim, GetParam(), 6, 90 + dim);
    const Eigen::MatrixXd points = testing::UniformPoints(dim, 20, 95 + dim);
    const Eigen::VectorXd targets = Eigen::VectorXd::Constant(points.cols(), 0.3);
    Eigen::VectorXd without;
    const double cost_without = network.SquaredError(points, targets, &without);
    // q >= 30^2 / (2 * 0.2^2) = 11250 at every point in [0, 1]^dim.
    network.AddNeuron(Eigen::VectorXd::Constant(dim, -30.0),
                      Eigen::VectorXd::Constant(network.sigma_size(), 0.2), 0.7, 0.0);
    Eigen::VectorXd with;
    EXPECT_EQ(network.SquaredError(points, targets, &with), cost_without) << "dim " << dim;
    const int block = network.parameters_per_neuron();
    EXPECT_EQ(with.head(without.size()), without) << "dim " << dim;
    EXPECT_TRUE(with.segment(without.size(), block - 1).isZero(0.0)) << "dim " << dim;
    EXPECT_EQ(with(with.size() - 1), without(without.size() - 1)) << "dim " << dim;
  }
}

TEST(RbfNetworkTest, SigmaDerivativeIsRSquaredOverSigmaCubed) {
  // The paper's eq. 20 prints an extra factor 1/2; the true derivative has none.
  RbfNetwork network(1);
  network.AddNeuron(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Constant(1, 0.5), 1.0, 0.0);
  const Eigen::VectorXd z = Eigen::VectorXd::Constant(1, 0.4);
  const double g = std::exp(-0.16 / 0.5);
  EXPECT_NEAR(network.ParameterGradient(z)(1), g * 0.16 / 0.125, 1e-14);
}

TEST(RbfNetworkTest, ParametersRoundTripAndOrder) {
  RbfNetwork network(2);
  network.AddNeuron(Eigen::Vector2d(1, 2), Eigen::VectorXd::Constant(1, 3), 4, 5);
  network.AddNeuron(Eigen::Vector2d(6, 7), Eigen::VectorXd::Constant(1, 8), 9, 10);
  Eigen::VectorXd expected(10);
  expected << 1, 2, 3, 4, 5, 6, 7, 8, 9, 10;
  EXPECT_EQ(network.parameters(), expected);
  RbfNetwork other(2);
  other.AddNeuron(Eigen::Vector2d(0, 0), Eigen::VectorXd::Ones(1), 0, 0);
  other.AddNeuron(Eigen::Vector2d(0, 0), Eigen::VectorXd::Ones(1), 0, 0);
  other.set_parameters(expected);
  EXPECT_EQ(other.parameters(), expected);
  EXPECT_DOUBLE_EQ(other.threshold_sum(), 15);
}

TEST(RbfNetworkTest, RemoveNeuronShiftsLaterNeurons) {
  RbfNetwork network = testing::RandomNetwork(2, Shape::kIsotropic, 6, 61);
  const RbfNetwork original = network;
  network.RemoveNeuron(2);
  ASSERT_EQ(network.num_neurons(), 5);
  EXPECT_EQ(network.center(2), original.center(3));
  EXPECT_EQ(network.weight(4), original.weight(5));
  // V loses exactly neuron 2's contribution.
  const Eigen::VectorXd z = Eigen::Vector2d(0.3, 0.7);
  const double phi2 = original.weight(2) *
                          std::exp(-(z - original.center(2)).squaredNorm() /
                                   (2 * std::pow(original.sigma(2)(0), 2))) -
                      original.threshold(2);
  EXPECT_NEAR(network.Evaluate(z), original.Evaluate(z) - phi2, 1e-13);
}

TEST(RbfNetworkTest, InputScalingMapsBoxToUnitCube) {
  RbfNetwork network(2);
  network.set_input_scaling(Box(Eigen::Vector2d(10, -4), Eigen::Vector2d(20, 4)));
  EXPECT_TRUE(network.ToFeatureSpace(Eigen::Vector2d(15, 0)).isApprox(Eigen::Vector2d(0.5, 0.5)));
  network.AddNeuron(Eigen::Vector2d(0.5, 0.5), Eigen::VectorXd::Constant(1, 0.1), 1, 0);
  EXPECT_NEAR(network.Evaluate(Eigen::VectorXd(Eigen::Vector2d(15, 0))), 1.0, 1e-15);
}

TEST(RbfNetworkTest, ValueDoesNotDependOnHowTheNetworkWasBuilt) {
  // Neuron by neuron, by set_parameters into another network, and by parsing: bit-identical V.
  const RbfNetwork built = testing::RandomNetwork(3, Shape::kIsotropic, 37, 5);
  RbfNetwork reparameterised = testing::RandomNetwork(3, Shape::kIsotropic, 37, 99);
  reparameterised.set_parameters(built.parameters());
  const RbfNetwork parsed = RbfNetwork::FromText(built.ToText(), "inline");
  const Eigen::MatrixXd points = testing::UniformPoints(3, 200, 8);
  Eigen::VectorXd a, b, c;
  built.EvaluateBatch(points, &a);
  reparameterised.EvaluateBatch(points, &b);
  parsed.EvaluateBatch(points, &c);
  EXPECT_EQ(a, b);
  EXPECT_EQ(a, c);
}

TEST(RbfNetworkTest, EmptyNetworkIsZero) {
  const RbfNetwork network(3);
  EXPECT_EQ(network.Evaluate(Eigen::VectorXd(Eigen::Vector3d(1, 2, 3))), 0.0);
}

TEST(RbfNetworkTest, InvalidInputThrowsWithMethodName) {
  RbfNetwork network(3);
  const Eigen::VectorXd one = Eigen::VectorXd::Ones(1);
  EXPECT_THAT([] { RbfNetwork bad(0); }, ThrowsMessage<std::invalid_argument>(HasSubstr("dim is 0")));
  EXPECT_THAT([&] { network.AddNeuron(Eigen::VectorXd::Zero(2), one, 1, 0); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("AddNeuron(): mu has size 2, expected 3")));
  EXPECT_THAT([&] { network.AddNeuron(Eigen::VectorXd::Zero(3), Eigen::VectorXd::Ones(3), 1, 0); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("AddNeuron(): sigma has size 3")));
  EXPECT_THAT([&] { network.AddNeuron(Eigen::VectorXd::Zero(3), -one, 1, 0); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("sigma must be > 0")));
  EXPECT_THAT([&] { network.AddNeuron(Eigen::VectorXd::Zero(3), 0 * one, 1, 0); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("sigma must be > 0")));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT([&] { network.AddNeuron(Eigen::VectorXd::Zero(3), one, nan, 0); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("must be finite")));
  network.AddNeuron(Eigen::VectorXd::Zero(3), one, 1, 0);
  EXPECT_THAT([&] { network.Evaluate(Eigen::VectorXd(Eigen::Vector2d(1, 1))); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("Evaluate(): z has size 2, expected 3")));
  EXPECT_THAT([&] { network.Evaluate(Eigen::VectorXd(Eigen::Vector3d(1, nan, 1))); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("Evaluate(): z is not finite")));
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::MatrixXd points = Eigen::MatrixXd::Zero(3, 4);
  points(1, 2) = inf;
  Eigen::VectorXd values;
  EXPECT_THAT([&] { network.EvaluateBatch(points, &values); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("EvaluateBatch(): points are not finite")));
  EXPECT_THAT([&] { network.EvaluateBatch(Eigen::MatrixXd::Zero(2, 4), &values); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("EvaluateBatch(): points have 2 rows")));
  EXPECT_THAT([&] { network.EvaluateBatch(Eigen::MatrixXd::Zero(3, 4), nullptr); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("values is null")));
  EXPECT_THAT([&] { network.Gradient(Eigen::VectorXd::Zero(4)); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("Gradient(): z has size 4")));
  EXPECT_THAT([&] { network.ParameterGradient(Eigen::VectorXd::Constant(3, nan)); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("ParameterGradient(): z is not finite")));
  EXPECT_THAT([&] { network.RemoveNeuron(5); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("RemoveNeuron(): index 5 out of range")));
  Eigen::VectorXd params = network.parameters();
  params(3) = -1;  // sigma of neuron 0
  EXPECT_THAT([&] { network.set_parameters(params); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("set_parameters(): sigma of neuron 0")));
  EXPECT_EQ(network.sigma(0)(0), 1.0);  // unchanged after the failed call
  EXPECT_THAT([&] { network.set_parameters(Eigen::VectorXd::Zero(2)); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("set_parameters(): size 2, expected 6")));
  EXPECT_THAT([&] { network.set_input_scaling(Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(3)); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("scale has a zero entry")));
}

}  // namespace
}  // namespace vfa
