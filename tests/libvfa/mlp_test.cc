#include "vfa/mlp.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "testing/gradient_check.h"
#include "testing/problems.h"
#include "vfa/mlp_fit_objective.h"
#include "vfa/random.h"
#include "vfa/solvers/rprop_trainer.h"

namespace vfa {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

// A small MLP with non-trivial normalisation and random parameters, so that every term of the
// chain rule (scales, offsets, activations) is exercised.
Mlp MakeTestMlp(Activation hidden, std::uint64_t seed,
                Activation output = Activation::kLinear) {
  Mlp::Options options;
  options.layer_sizes = {3, 5, 4, 2};
  options.hidden_activation = hidden;
  options.output_activation = output;
  Mlp mlp(options);
  Rng rng(seed);
  Eigen::VectorXd theta(mlp.num_parameters());
  for (Eigen::Index k = 0; k < theta.size(); ++k) theta(k) = Uniform(-1.0, 1.0, &rng);
  mlp.set_parameters(theta);
  mlp.set_input_normalization(Eigen::Vector3d(0.5, -1.0, 2.0), Eigen::Vector3d(2.0, 0.5, 3.0));
  mlp.set_output_normalization(Eigen::Vector2d(1.0, -3.0), Eigen::Vector2d(0.7, 4.0));
  return mlp;
}

Eigen::MatrixXd RandomMatrix(int rows, int cols, Rng* rng) {
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j) {
    for (Eigen::Index i = 0; i < rows; ++i) m(i, j) = Uniform(-2.0, 2.0, rng);
  }
  return m;
}

class MlpActivationTest : public ::testing::TestWithParam<Activation> {};

TEST_P(MlpActivationTest, ParameterGradientMatchesCentralDifferences) {
  const Mlp mlp = MakeTestMlp(GetParam(), 3);
  Rng rng(11);
  const Eigen::MatrixXd inputs = RandomMatrix(3, 7, &rng);
  const Eigen::MatrixXd targets = RandomMatrix(2, 7, &rng);
  Eigen::VectorXd gradient;
  mlp.SquaredError(inputs, targets, &gradient);
  const Eigen::VectorXd numeric = testing::CentralDifferenceGradient(
      [&](const Eigen::VectorXd& theta) {
        Mlp copy = mlp;
        copy.set_parameters(theta);
        return copy.SquaredError(inputs, targets, nullptr);
      },
      mlp.parameters());
  // Central differences with h = 1e-6 have truncation error ~h^2 |f'''| and round-off
  // ~1e-16 |f| / h = 1e-10 relative: 1e-7 leaves two orders of margin.
  EXPECT_LT(testing::MaxRelativeError(gradient, numeric), 1e-7);
}

TEST_P(MlpActivationTest, PerSampleJacobianMatchesCentralDifferencesAndTheBatchGradient) {
  const Mlp mlp = MakeTestMlp(GetParam(), 5);
  Rng rng(12);
  const Eigen::MatrixXd inputs = RandomMatrix(3, 4, &rng);
  const Eigen::MatrixXd targets = RandomMatrix(2, 4, &rng);
  const MlpFitObjective objective(mlp, inputs, targets);
  const Eigen::VectorXd theta = mlp.parameters();
  for (int i = 0; i < objective.num_samples(); ++i) {
    Eigen::VectorXd residual(2);
    Eigen::MatrixXd jacobian;
    ASSERT_TRUE(objective.EvaluateSample(i, theta, residual, &jacobian));
    ASSERT_EQ(jacobian.rows(), 2);
    ASSERT_EQ(jacobian.cols(), mlp.num_parameters());
    for (int k = 0; k < 2; ++k) {
      const Eigen::VectorXd numeric = testing::CentralDifferenceGradient(
          [&](const Eigen::VectorXd& t) {
            Eigen::VectorXd r(2);
            EXPECT_TRUE(objective.EvaluateSample(i, t, r, nullptr));
            return r(k);
          },
          theta);
      EXPECT_LT(testing::MaxRelativeError(jacobian.row(k).transpose(), numeric), 1e-7)
          << "sample " << i << " residual " << k;
    }
  }
  // The fused batch kernel must agree with the base class's loop over EvaluateSample.
  double fused_cost = 0, loop_cost = 0;
  Eigen::VectorXd fused_gradient, loop_gradient;
  ASSERT_TRUE(objective.EvaluateCostAndGradient(theta, &fused_cost, &fused_gradient));
  ASSERT_TRUE(objective.LeastSquaresObjective::EvaluateCostAndGradient(theta, &loop_cost,
                                                                       &loop_gradient));
  EXPECT_NEAR(fused_cost, loop_cost, 1e-12 * loop_cost);  // Only summation order differs.
  EXPECT_LT(testing::MaxRelativeError(fused_gradient, loop_gradient), 1e-12);
}

// The batched EvaluateResiduals (Ceres' dense-block layout) against the base class's loop over
// EvaluateSample, whose Jacobian the test above checks by central differences. The activation
// parameter is the output layer's here, so its derivative's seeding is exercised too.
TEST_P(MlpActivationTest, BatchedResidualsAndJacobianEqualThePerSampleLoop) {
  const Mlp mlp = MakeTestMlp(Activation::kTanh, 9, GetParam());
  Rng rng(13);
  const int n = 6;
  const MlpFitObjective objective(mlp, RandomMatrix(3, n, &rng), RandomMatrix(2, n, &rng));
  const Eigen::VectorXd theta = mlp.parameters();
  using RowMajor = LeastSquaresObjective::RowMajorMatrix;
  Eigen::VectorXd batched(2 * n), loop(2 * n);
  RowMajor batched_jacobian = RowMajor::Constant(2 * n, mlp.num_parameters(), 99.0);
  RowMajor loop_jacobian(2 * n, mlp.num_parameters());
  Eigen::Ref<RowMajor> batched_ref(batched_jacobian), loop_ref(loop_jacobian);
  ASSERT_TRUE(objective.EvaluateResiduals(theta, batched, &batched_ref));
  ASSERT_TRUE(objective.LeastSquaresObjective::EvaluateResiduals(theta, loop, &loop_ref));
  // The same arithmetic up to summation order in the products: a few ulps.
  EXPECT_LT(testing::MaxRelativeError(batched, loop), 1e-13);
  for (int row = 0; row < 2 * n; ++row) {
    EXPECT_LT(testing::MaxRelativeError(batched_jacobian.row(row).transpose(),
                                        loop_jacobian.row(row).transpose()),
              1e-13)
        << "row " << row;
  }
  // Without a Jacobian only the residuals are written.
  Eigen::VectorXd alone(2 * n);
  ASSERT_TRUE(objective.EvaluateResiduals(theta, alone, nullptr));
  EXPECT_LT(testing::MaxRelativeError(alone, loop), 1e-13);
  // Wrong sizes are reported, not crashed on.
  Eigen::VectorXd short_residuals(2 * n - 1);
  EXPECT_FALSE(objective.EvaluateResiduals(theta, short_residuals, nullptr));
  EXPECT_FALSE(objective.EvaluateResiduals(theta.head(3), alone, nullptr));
  EXPECT_THAT([&] { mlp.NormalizedResiduals(objective.inputs(), objective.targets(),
                                            short_residuals, nullptr); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("Mlp::NormalizedResiduals()")));
}

TEST_P(MlpActivationTest, InputJacobianMatchesCentralDifferences) {
  const Mlp mlp = MakeTestMlp(GetParam(), 7);
  const Eigen::Vector3d x(0.3, -0.8, 1.7);
  Eigen::VectorXd y;
  Eigen::MatrixXd jacobian;
  mlp.EvaluateWithInputJacobian(x, &y, &jacobian);
  EXPECT_LT(testing::MaxRelativeError(y, mlp.Evaluate(x)), 1e-15);
  ASSERT_EQ(jacobian.rows(), 2);
  ASSERT_EQ(jacobian.cols(), 3);
  for (int k = 0; k < 2; ++k) {
    const Eigen::VectorXd numeric = testing::CentralDifferenceGradient(
        [&](const Eigen::VectorXd& input) { return mlp.Evaluate(input)(k); }, x);
    EXPECT_LT(testing::MaxRelativeError(jacobian.row(k).transpose(), numeric), 1e-7);
  }
}

INSTANTIATE_TEST_SUITE_P(Activations, MlpActivationTest,
                         ::testing::Values(Activation::kTanh, Activation::kLogistic,
                                           Activation::kLinear));

TEST(MlpTest, BatchEqualsPerSampleEvaluation) {
  const Mlp mlp = MakeTestMlp(Activation::kTanh, 9);
  Rng rng(4);
  const Eigen::MatrixXd inputs = RandomMatrix(3, 9, &rng);
  Eigen::MatrixXd outputs;
  mlp.EvaluateBatch(inputs, &outputs);
  for (Eigen::Index j = 0; j < inputs.cols(); ++j) {
    EXPECT_LT(testing::MaxRelativeError(outputs.col(j), mlp.Evaluate(inputs.col(j))), 1e-14);
  }
}

TEST(MlpTest, HandComputedOneNeuronNetwork) {
  // y = 2 + 3 * (0.5 * tanh(2 * (x - 1) / 4 + 0.1) - 0.2).
  Mlp mlp(Mlp::Options{{1, 1, 1}, Activation::kTanh, Activation::kLinear});
  mlp.set_parameters(Eigen::Vector4d(2.0, 0.1, 0.5, -0.2));
  mlp.set_input_normalization(Eigen::VectorXd::Constant(1, 1.0), Eigen::VectorXd::Constant(1, 4.0));
  mlp.set_output_normalization(Eigen::VectorXd::Constant(1, 2.0), Eigen::VectorXd::Constant(1, 3.0));
  const double x = 2.2;
  const double expected = 2 + 3 * (0.5 * std::tanh(2 * (x - 1) / 4 + 0.1) - 0.2);
  EXPECT_NEAR(mlp.Evaluate(Eigen::VectorXd::Constant(1, x))(0), expected, 1e-15);
}

TEST(MlpTest, FitsRotationPlusSineToStatedError) {
  // y = R(0.5 rad) x + (0.3 sin(2 x_1), 0) on [-1, 1]^2.
  const auto target = &testing::RotationPlusSine;
  Rng rng(21);
  const Box square(Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, 1));
  const Eigen::MatrixXd train_x = UniformPoints(square, 300, &rng);
  const Eigen::MatrixXd test_x = UniformPoints(square, 300, &rng);
  Mlp mlp(Mlp::Options{{2, 20, 2}, Activation::kTanh, Activation::kLinear});
  mlp.FitNormalization(train_x, target(train_x));
  mlp.Initialize(&rng);
  const MlpFitObjective objective(mlp, train_x, target(train_x));
  solvers::RpropTrainer::Options options;
  options.max_iterations = 3000;
  Eigen::VectorXd theta = mlp.parameters();
  const TrainerSummary summary = solvers::RpropTrainer(options).Train(objective, &theta);
  ASSERT_TRUE(summary.IsUsable()) << summary.BriefReport();
  mlp.set_parameters(theta);
  Eigen::MatrixXd predicted;
  mlp.EvaluateBatch(test_x, &predicted);
  const double rmse = std::sqrt((predicted - target(test_x)).squaredNorm() / test_x.cols());
  // The outputs span about +-1.3 (range 2.6). The stated target is 1e-2, under 0.4% of that
  // range (the aircraft target is 1%); this seed measures 5.7e-3 after 3000 Rprop
  // epochs (Rprop's slow final phase, not capacity, is the limit: 12 neurons give 7.8e-3).
  // A linear fit leaves the 0.3 sin(2 x_1) term's ~0.1 RMS, so broken backprop fails here.
  EXPECT_LT(rmse, 1e-2) << summary.BriefReport();
}

TEST(MlpTest, SameSeedGivesSameInitialisation) {
  Mlp a(Mlp::Options{{3, 8, 2}}), b(Mlp::Options{{3, 8, 2}}), c(Mlp::Options{{3, 8, 2}});
  Rng rng_a(5), rng_b(5), rng_c(6);
  a.Initialize(&rng_a);
  b.Initialize(&rng_b);
  c.Initialize(&rng_c);
  EXPECT_EQ(a.parameters(), b.parameters());
  EXPECT_NE(a.parameters(), c.parameters());
  // Glorot bound for the 3 -> 8 layer: sqrt(6 / 11).
  EXPECT_LE(a.parameters().head(24).cwiseAbs().maxCoeff(), std::sqrt(6.0 / 11.0));
}

TEST(MlpTest, SaveLoadRoundTripIsBitwiseExact) {
  const Mlp mlp = MakeTestMlp(Activation::kLogistic, 13);
  const std::string path = ::testing::TempDir() + "/mlp_roundtrip.txt";
  mlp.Save(path);
  const Mlp loaded = Mlp::Load(path);
  EXPECT_EQ(loaded.parameters(), mlp.parameters());  // Bitwise: Eigen compares with ==.
  EXPECT_EQ(loaded.input_scale(), mlp.input_scale());
  EXPECT_EQ(loaded.output_offset(), mlp.output_offset());
  EXPECT_EQ(loaded.options().hidden_activation, Activation::kLogistic);
  EXPECT_EQ(loaded.ToText(), mlp.ToText());
  const Eigen::Vector3d x(0.1, 0.2, 0.3);
  EXPECT_EQ(loaded.Evaluate(x), mlp.Evaluate(x));
}

TEST(MlpTest, CorruptFilesGiveClearErrors) {
  const Mlp mlp = MakeTestMlp(Activation::kTanh, 1);
  std::string text = mlp.ToText();
  // A changed digit in a weight passes parsing but not the checksum.
  const std::size_t pos = text.find("layer ") + 8;
  text[pos] = text[pos] == '1' ? '2' : '1';
  EXPECT_THAT([&] { Mlp::FromText(text, "bad.txt"); },
              ThrowsMessage<std::runtime_error>(HasSubstr("checksum mismatch")));
  EXPECT_THAT([&] { Mlp::FromText(mlp.ToText().substr(0, 100), "short.txt"); },
              ThrowsMessage<std::runtime_error>(HasSubstr("short.txt: line")));
  EXPECT_THAT([&] { Mlp::FromText("vfa-mlp 9\n", "v9.txt"); },
              ThrowsMessage<std::runtime_error>(HasSubstr("version 9 is not supported")));
  EXPECT_THAT([&] { Mlp::Load("/nonexistent/dir/mlp.txt"); },
              ThrowsMessage<std::runtime_error>(HasSubstr("Mlp::Load()")));
}

TEST(MlpTest, CallerMistakesThrowNamingTheMethod) {
  EXPECT_THAT([] { Mlp(Mlp::Options{{3}}); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("Mlp::Mlp()")));
  Mlp mlp(Mlp::Options{{3, 4, 2}});
  EXPECT_THAT([&] { mlp.Evaluate(Eigen::Vector2d(1, 2)); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("Mlp::Evaluate()")));
  EXPECT_THAT([&] { mlp.set_parameters(Eigen::VectorXd::Zero(3)); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("Mlp::set_parameters()")));
  EXPECT_THAT([&] {
    mlp.set_input_normalization(Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 0, 1));
  }, ThrowsMessage<std::invalid_argument>(HasSubstr("scales finite and > 0")));
  EXPECT_EQ(ActivationFromString("logistic"), Activation::kLogistic);
  EXPECT_THAT([] { ActivationFromString("relu"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("unknown activation 'relu'")));
}

}  // namespace
}  // namespace vfa
