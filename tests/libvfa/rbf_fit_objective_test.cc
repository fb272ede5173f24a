#include "vfa/rbf_fit_objective.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "testing/gradient_check.h"
#include "testing/problems.h"

namespace vfa {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

class RbfFitObjectiveTest : public ::testing::TestWithParam<RbfNetwork::Shape> {};
INSTANTIATE_TEST_SUITE_P(BothShapes, RbfFitObjectiveTest,
                         ::testing::Values(RbfNetwork::Shape::kIsotropic,
                                           RbfNetwork::Shape::kDiagonal));

TEST_P(RbfFitObjectiveTest, ThetaRoundTripsThroughLogSigma) {
  const RbfNetwork network = testing::RandomNetwork(3, GetParam(), 7, 3);
  const RbfFitObjective objective(network, testing::UniformPoints(3, 10, 1), Eigen::VectorXd::Zero(10));
  const Eigen::VectorXd theta = RbfFitObjective::ThetaFromNetwork(network);
  RbfNetwork copy = network;
  ASSERT_TRUE(objective.ApplyTheta(theta + 0 * theta, &copy));
  EXPECT_LT((copy.parameters() - network.parameters()).lpNorm<Eigen::Infinity>(), 1e-15);
  // log sigma may go negative: sigma stays positive.
  Eigen::VectorXd shifted = theta;
  shifted(3) = -5.0;  // log sigma of neuron 0
  ASSERT_TRUE(objective.ApplyTheta(shifted, &copy));
  EXPECT_NEAR(copy.sigma(0)(0), std::exp(-5.0), 1e-18);
}

TEST_P(RbfFitObjectiveTest, GradientMatchesCentralDifferencesInTheta) {
  const RbfNetwork network = testing::RandomNetwork(2, GetParam(), 8, 13);
  const Eigen::MatrixXd points = testing::UniformPoints(2, 40, 2);
  const RbfFitObjective objective(network, points,
                                  testing::EvaluateTarget(&testing::BumpPlusSine, points));
  const Eigen::VectorXd theta = RbfFitObjective::ThetaFromNetwork(network);
  double cost;
  Eigen::VectorXd gradient;
  ASSERT_TRUE(objective.EvaluateCostAndGradient(theta, &cost, &gradient));
  const Eigen::VectorXd numeric = testing::CentralDifferenceGradient(
      [&](const Eigen::VectorXd& t) {
        double c;
        EXPECT_TRUE(objective.EvaluateCostAndGradient(t, &c, nullptr));
        return c;
      },
      theta);
  EXPECT_LT(testing::MaxRelativeError(gradient, numeric), 1e-7);
}

TEST_P(RbfFitObjectiveTest, FusedKernelEqualsPerSampleJacobians) {
  const RbfNetwork network = testing::RandomNetwork(3, GetParam(), 6, 23);
  const Eigen::MatrixXd points = testing::UniformPoints(3, 25, 5);
  const RbfFitObjective objective(network, points, Eigen::VectorXd::LinSpaced(25, -1, 1));
  const Eigen::VectorXd theta = RbfFitObjective::ThetaFromNetwork(network);
  double fused_cost, loop_cost;
  Eigen::VectorXd fused, loop;
  ASSERT_TRUE(objective.EvaluateCostAndGradient(theta, &fused_cost, &fused));
  // The base-class default: sum over EvaluateSample's residuals and Jacobian rows.
  ASSERT_TRUE(objective.LeastSquaresObjective::EvaluateCostAndGradient(theta, &loop_cost, &loop));
  EXPECT_NEAR(fused_cost, loop_cost, 1e-12);
  EXPECT_LT(testing::MaxRelativeError(fused, loop), 1e-12);
}

TEST_P(RbfFitObjectiveTest, BatchedResidualJacobianMatchesCentralDifferencesAndSamples) {
  using RowMajor = LeastSquaresObjective::RowMajorMatrix;
  const RbfNetwork network = testing::RandomNetwork(2, GetParam(), 5, 31);
  const Eigen::MatrixXd points = testing::UniformPoints(2, 12, 7);
  const RbfFitObjective objective(network, points,
                                  testing::EvaluateTarget(&testing::BumpPlusSine, points));
  const Eigen::VectorXd theta = RbfFitObjective::ThetaFromNetwork(network);
  const int p = objective.num_parameters();
  Eigen::VectorXd residuals(12);
  RowMajor jacobian(12, p);
  Eigen::Ref<RowMajor> jacobian_ref(jacobian);
  ASSERT_TRUE(objective.EvaluateResiduals(theta, residuals, &jacobian_ref));
  // Against the base-class loop over EvaluateSample.
  Eigen::VectorXd loop_residuals(12);
  RowMajor loop_jacobian(12, p);
  Eigen::Ref<RowMajor> loop_ref(loop_jacobian);
  ASSERT_TRUE(objective.LeastSquaresObjective::EvaluateResiduals(theta, loop_residuals, &loop_ref));
  EXPECT_LT((residuals - loop_residuals).lpNorm<Eigen::Infinity>(), 1e-13);
  EXPECT_LT((jacobian - loop_jacobian).lpNorm<Eigen::Infinity>(), 1e-13);
  // Each row against central differences of that residual.
  for (int i = 0; i < 12; ++i) {
    const Eigen::VectorXd numeric = testing::CentralDifferenceGradient(
        [&](const Eigen::VectorXd& t) {
          Eigen::VectorXd r(12);
          EXPECT_TRUE(objective.EvaluateResiduals(t, r, nullptr));
          return r(i);
        },
        theta);
    EXPECT_LT(testing::MaxRelativeError(jacobian.row(i).transpose(), numeric), 1e-7) << "row " << i;
  }
}

TEST_P(RbfFitObjectiveTest, SparseNormalEquationsEqualTheDenseProduct) {
  const RbfNetwork network = testing::RandomNetwork(3, GetParam(), 6, 37);
  const Eigen::MatrixXd points = testing::UniformPoints(3, 40, 9);
  RbfFitObjective objective(network, points, Eigen::VectorXd::LinSpaced(40, -1, 1));
  objective.set_support_cutoff(0.0);  // nothing dropped: must equal J^T J exactly
  const Eigen::VectorXd theta = RbfFitObjective::ThetaFromNetwork(network);
  double cost, dense_cost;
  Eigen::VectorXd gradient, dense_gradient;
  Eigen::MatrixXd normal, dense_normal;
  ASSERT_TRUE(objective.EvaluateNormalEquations(theta, &cost, &gradient, &normal));
  ASSERT_TRUE(objective.LeastSquaresObjective::EvaluateNormalEquations(theta, &dense_cost,
                                                                       &dense_gradient, &dense_normal));
  EXPECT_NEAR(cost, dense_cost, 1e-12);
  EXPECT_LT(testing::MaxRelativeError(gradient, dense_gradient), 1e-12);
  EXPECT_LT((normal - dense_normal).lpNorm<Eigen::Infinity>(), 1e-10 * dense_normal.lpNorm<Eigen::Infinity>());
  EXPECT_EQ(normal, normal.transpose());
  // A cutoff drops only small entries.
  objective.set_support_cutoff(1e-3);
  ASSERT_TRUE(objective.EvaluateNormalEquations(theta, &cost, &gradient, &normal));
  EXPECT_LT((normal - dense_normal).lpNorm<Eigen::Infinity>(), 1e-2 * dense_normal.lpNorm<Eigen::Infinity>());
}

// The normal equations are accumulated over chunks of nearby patterns (k-d tree leaves of at
// most 64): with several chunks, a neuron count that is not a multiple of the SIMD packet, and
// *normal holding garbage beforehand (every entry must be written), they still equal J^T J.
TEST_P(RbfFitObjectiveTest, ChunkedNormalEquationsEqualTheDenseProductAndOverwriteAll) {
  const RbfNetwork network = testing::RandomNetwork(4, GetParam(), 11, 41);
  const Eigen::MatrixXd points = testing::UniformPoints(4, 333, 12);
  Eigen::VectorXd targets(points.cols());
  for (Eigen::Index j = 0; j < points.cols(); ++j) targets(j) = std::cos(2 * points.col(j).sum());
  RbfFitObjective objective(network, points, targets);
  objective.set_support_cutoff(0.0);
  const Eigen::VectorXd theta = RbfFitObjective::ThetaFromNetwork(network);
  double cost, dense_cost;
  Eigen::VectorXd gradient, dense_gradient;
  const int p = objective.num_parameters();
  Eigen::MatrixXd normal = Eigen::MatrixXd::Constant(p, p, std::nan("")), dense_normal;
  ASSERT_TRUE(objective.EvaluateNormalEquations(theta, &cost, &gradient, &normal));
  ASSERT_TRUE(objective.LeastSquaresObjective::EvaluateNormalEquations(theta, &dense_cost,
                                                                       &dense_gradient, &dense_normal));
  EXPECT_NEAR(cost, dense_cost, 1e-12 * dense_cost);
  EXPECT_LT(testing::MaxRelativeError(gradient, dense_gradient), 1e-12);
  ASSERT_TRUE(normal.allFinite());
  EXPECT_LT((normal - dense_normal).lpNorm<Eigen::Infinity>(), 1e-12 * dense_normal.lpNorm<Eigen::Infinity>());
  EXPECT_EQ(normal, normal.transpose());
  // With a cutoff, the entries dropped are those of neurons negligible at a whole chunk.
  objective.set_support_cutoff(1e-3);
  normal.setConstant(std::nan(""));
  ASSERT_TRUE(objective.EvaluateNormalEquations(theta, &cost, &gradient, &normal));
  ASSERT_TRUE(normal.allFinite());
  EXPECT_LT((normal - dense_normal).lpNorm<Eigen::Infinity>(), 1e-2 * dense_normal.lpNorm<Eigen::Infinity>());
}

TEST(RbfFitObjectiveTest, RejectsBadPatternsAndReportsBadTheta) {
  const RbfNetwork network = testing::RandomNetwork(2, RbfNetwork::Shape::kIsotropic, 3, 1);
  EXPECT_THAT([&] { RbfFitObjective(network, Eigen::MatrixXd::Zero(3, 5), Eigen::VectorXd::Zero(5)); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("points have 3 rows")));
  EXPECT_THAT([&] { RbfFitObjective(network, Eigen::MatrixXd::Zero(2, 5), Eigen::VectorXd::Zero(4)); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("5 points but 4 targets")));
  Eigen::VectorXd targets = Eigen::VectorXd::Zero(5);
  targets(2) = std::nan("");
  EXPECT_THAT([&] { RbfFitObjective(network, Eigen::MatrixXd::Zero(2, 5), targets); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("not finite")));
  const RbfFitObjective objective(network, Eigen::MatrixXd::Zero(2, 5), Eigen::VectorXd::Zero(5));
  Eigen::VectorXd theta = RbfFitObjective::ThetaFromNetwork(network);
  theta(2) = 1e6;  // log sigma: exp overflows
  double cost;
  EXPECT_FALSE(objective.EvaluateCostAndGradient(theta, &cost, nullptr));
}

}  // namespace
}  // namespace vfa
