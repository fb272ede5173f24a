#include "vfa/structure_adaptation.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "testing/problems.h"
#include "vfa/rbf_fitter.h"
#include "vfa/solvers/rprop_trainer.h"

namespace vfa {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

Eigen::VectorXd Sigma(double s) { return Eigen::VectorXd::Constant(1, s); }

TEST(StructureAdaptationTest, PlacementPutsNeuronsOnPatterns) {
  RbfNetwork network(2);
  network.set_input_scaling(Box(Eigen::Vector2d(0, 0), Eigen::Vector2d(10, 10)));
  Eigen::MatrixXd points(2, 4);
  points << 1, 2, 3, 4, 5, 6, 7, 8;
  const Eigen::Vector4d targets(0.1, 0.2, 0.3, 0.4);
  NeuronPlacement placement;
  placement.count = 2;
  placement.selection = NeuronPlacement::Selection::kEvenlySpaced;
  PlaceNeuronsOnPatterns(placement, points, targets, &network);
  ASSERT_EQ(network.num_neurons(), 2);
  // Patterns 0 and 2; mu = u(z) (feature space), w = V, theta = 0 (section 3).
  EXPECT_TRUE(network.center(0).isApprox(Eigen::Vector2d(0.1, 0.5)));
  EXPECT_TRUE(network.center(1).isApprox(Eigen::Vector2d(0.3, 0.7)));
  EXPECT_DOUBLE_EQ(network.weight(1), 0.3);
  EXPECT_EQ(network.threshold(1), 0.0);
  placement.selection = NeuronPlacement::Selection::kRandom;
  placement.count = 10;  // more than patterns: capped
  RbfNetwork random(2);
  PlaceNeuronsOnPatterns(placement, points, targets, &random);
  EXPECT_EQ(random.num_neurons(), 4);
}

TEST(StructureAdaptationTest, CoincidentNeuronsMergeWithoutChangingV) {
  RbfNetwork network(2);
  network.AddNeuron(Eigen::Vector2d(0.5, 0.5), Sigma(0.2), 0.7, 0.1);
  network.AddNeuron(Eigen::Vector2d(0.5, 0.5), Sigma(0.2), 0.3, -0.05);
  network.AddNeuron(Eigen::Vector2d(0.9, 0.1), Sigma(0.2), 1.0, 0.0);
  const Eigen::MatrixXd probe = testing::UniformPoints(2, 30, 4);
  Eigen::VectorXd before, after;
  network.EvaluateBatch(probe, &before);
  EXPECT_EQ(MergeCloseNeurons(0.01, &network), 1);
  EXPECT_EQ(network.num_neurons(), 2);
  network.EvaluateBatch(probe, &after);
  EXPECT_LT((before - after).lpNorm<Eigen::Infinity>(), 1e-14);
}

TEST(StructureAdaptationTest, MergeUsesWeightedCentreAndLeavesDistantNeurons) {
  RbfNetwork network(1);
  network.AddNeuron(Eigen::VectorXd::Constant(1, 0.0), Sigma(0.1), 3.0, 0);
  network.AddNeuron(Eigen::VectorXd::Constant(1, 0.004), Sigma(0.3), 1.0, 0);
  network.AddNeuron(Eigen::VectorXd::Constant(1, 0.5), Sigma(0.1), 1.0, 0);
  EXPECT_EQ(MergeCloseNeurons(0.01, &network), 1);
  ASSERT_EQ(network.num_neurons(), 2);
  EXPECT_NEAR(network.center(0)(0), 0.001, 1e-15);  // (3 * 0 + 1 * 0.004) / 4
  EXPECT_NEAR(network.sigma(0)(0), 0.15, 1e-15);
  EXPECT_DOUBLE_EQ(network.weight(0), 4.0);
  EXPECT_EQ(network.center(1)(0), 0.5);
  // A chain spaced 0.004 with epsilon 0.005: 0 + 0.004 -> 0.002 and 0.008 + 0.012 -> 0.010,
  // after which 0.002, 0.010 and 0.016 are all more than epsilon apart.
  RbfNetwork chain(1);
  for (int i = 0; i < 5; ++i) chain.AddNeuron(Eigen::VectorXd::Constant(1, 0.004 * i), Sigma(0.1), 1, 0);
  EXPECT_EQ(MergeCloseNeurons(0.005, &chain), 2);
  ASSERT_EQ(chain.num_neurons(), 3);
  EXPECT_NEAR(chain.center(0)(0), 0.002, 1e-15);
  EXPECT_NEAR(chain.center(1)(0), 0.010, 1e-15);
  EXPECT_NEAR(chain.center(2)(0), 0.016, 1e-15);
  // Neurons merged into a merged neuron: three within epsilon of the first collapse in one pass.
  RbfNetwork cluster(1);
  for (double x : {0.0, 0.003, -0.003, 0.004}) cluster.AddNeuron(Eigen::VectorXd::Constant(1, x), Sigma(0.1), 1, 0);
  EXPECT_EQ(MergeCloseNeurons(0.005, &cluster), 3);
  EXPECT_EQ(cluster.num_neurons(), 1);
  EXPECT_DOUBLE_EQ(cluster.weight(0), 4.0);
}

TEST(StructureAdaptationTest, PruneRemovesSmallAndFarNeuronsKeepingTheConstant) {
  RbfNetwork network(2);
  network.AddNeuron(Eigen::Vector2d(0.5, 0.5), Sigma(0.1), 1.0, 0.2);
  network.AddNeuron(Eigen::Vector2d(0.4, 0.4), Sigma(0.1), 1e-6, 0.3);  // ineffective weight
  network.AddNeuron(Eigen::Vector2d(5.0, 5.0), Sigma(0.1), 1.0, 0.0);   // far outside the data
  network.AddNeuron(Eigen::Vector2d(0.2, 0.8), Sigma(0.1), -0.5, 0.0);
  const Box data(Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1));
  const double sum_before = network.threshold_sum();
  EXPECT_EQ(PruneNeurons(1e-4, data, 1.0, &network), 2);
  ASSERT_EQ(network.num_neurons(), 2);
  EXPECT_EQ(network.weight(0), 1.0);
  EXPECT_EQ(network.weight(1), -0.5);
  EXPECT_DOUBLE_EQ(network.threshold_sum(), sum_before);
  // The last neuron is never removed.
  RbfNetwork single(2);
  single.AddNeuron(Eigen::Vector2d(0.5, 0.5), Sigma(0.1), 0.0, 0.0);
  EXPECT_EQ(PruneNeurons(1e-4, data, 1.0, &single), 0);
}

TEST(StructureAdaptationTest, InsertionGoesToTheLargestErrors) {
  RbfNetwork network(1);
  network.AddNeuron(Eigen::VectorXd::Constant(1, 0.0), Sigma(0.1), 1.0, 0);
  Eigen::MatrixXd points(1, 5);
  points << 0.0, 0.2, 0.4, 0.41, 0.8;
  Eigen::VectorXd residuals(5);
  residuals << 5.0, 0.001, -0.9, -0.8, 0.5;
  // Pattern 0 sits on an existing neuron (too close); 0.41 is too close to the new one at 0.4.
  EXPECT_EQ(InsertNeuronsAtLargestErrors(points, residuals, 0.01, 3, 0.05, 0.05, &network), 2);
  ASSERT_EQ(network.num_neurons(), 3);
  EXPECT_EQ(network.center(1)(0), 0.4);
  EXPECT_DOUBLE_EQ(network.weight(1), 0.9);  // w = -residual
  EXPECT_EQ(network.center(2)(0), 0.8);
  EXPECT_EQ(network.sigma(2)(0), 0.05);
}

TEST(RbfFitterTest, InsertionReducesTheErrorOfTooFewNeurons) {
  // Four neurons cannot fit the bump-plus-sine; with insertion the fitter must add neurons and
  // end with a clearly lower error than without.
  const Eigen::MatrixXd points = testing::UniformPoints(2, 400, 77);
  const Eigen::VectorXd targets = testing::EvaluateTarget(&testing::BumpPlusSine, points);
  NeuronPlacement placement;
  placement.count = 4;
  placement.sigma = 0.2;
  solvers::RpropTrainer::Options rprop;
  rprop.max_iterations = 100;
  const solvers::RpropTrainer trainer(rprop);
  RbfFitter::Options options;
  options.max_rounds = 8;
  options.insert_patience = 50;
  options.max_insertions_per_round = 6;
  options.insert_sigma = 0.1;

  RbfNetwork with(2), without(2);
  PlaceNeuronsOnPatterns(placement, points, targets, &with);
  PlaceNeuronsOnPatterns(placement, points, targets, &without);
  const RbfFitter::Summary grown = RbfFitter(options).Fit(trainer, points, targets, &with);
  options.insert = false;
  const RbfFitter::Summary fixed = RbfFitter(options).Fit(trainer, points, targets, &without);
  EXPECT_TRUE(grown.IsUsable()) << grown.message;
  EXPECT_GT(grown.inserted, 0);
  EXPECT_EQ(fixed.inserted, 0);
  EXPECT_EQ(grown.final_neurons, grown.initial_neurons + grown.inserted - grown.merged - grown.pruned);
  EXPECT_LT(grown.final_rmse, 0.5 * fixed.final_rmse)
      << grown.BriefReport() << "\n" << fixed.BriefReport();
  EXPECT_EQ(grown.rmse_history.size(), static_cast<std::size_t>(grown.epochs + 1));
}

TEST(RbfFitterTest, RejectsBadOptionsAndInputs) {
  RbfFitter::Options options;
  options.max_rounds = 0;
  EXPECT_THAT([&] { RbfFitter fitter(options); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("max_rounds must be >= 1")));
  RbfNetwork empty(2);
  const solvers::RpropTrainer trainer;
  EXPECT_THAT([&] { RbfFitter().Fit(trainer, Eigen::MatrixXd::Zero(2, 3), Eigen::VectorXd::Zero(3), &empty); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("no neurons")));
}

}  // namespace
}  // namespace vfa
