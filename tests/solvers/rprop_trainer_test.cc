#include "vfa/solvers/rprop_trainer.h"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "testing/problems.h"
#include "vfa/rbf_fit_objective.h"
#include "vfa/rbf_fitter.h"
#include "vfa/structure_adaptation.h"

namespace vfa::solvers {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;
using Variant = RpropTrainer::Variant;

class RpropVariantTest : public ::testing::TestWithParam<Variant> {};
INSTANTIATE_TEST_SUITE_P(AllVariants, RpropVariantTest,
                         ::testing::Values(Variant::kRpropPlus, Variant::kRpropMinus,
                                           Variant::kIRpropPlus, Variant::kIRpropMinus),
                         [](const auto& param_info) {
                           std::string name = ToString(param_info.param);
                           for (char& c : name) c = c == '+' ? 'P' : (c == '-' ? 'M' : c);
                           return name;
                         });

TEST_P(RpropVariantTest, FindsTheLinearLeastSquaresMinimum) {
  Eigen::MatrixXd a(30, 4);
  for (int i = 0; i < 30; ++i) {
    for (int j = 0; j < 4; ++j) a(i, j) = std::sin(1.0 + i * (j + 1) * 0.37);
  }
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(30, -1, 2);
  const testing::LinearLeastSquares problem(a, b);
  RpropTrainer::Options options;
  options.variant = GetParam();
  options.max_iterations = 3000;
  options.gradient_tolerance = 1e-10;
  Eigen::VectorXd theta = Eigen::VectorXd::Zero(4);
  const TrainerSummary summary = RpropTrainer(options).Train(problem, &theta);
  EXPECT_TRUE(summary.IsUsable());
  // Rprop's last steps are Delta_min = 1e-6 at the finest, so theta is good to about that.
  EXPECT_LT((theta - problem.Minimizer()).lpNorm<Eigen::Infinity>(), 1e-5) << summary.BriefReport();
  EXPECT_LT(summary.final_cost, summary.initial_cost);
  EXPECT_EQ(summary.trainer, ToString(GetParam()));
}

TEST_P(RpropVariantTest, FitsBumpPlusSineOnHeldOutPoints) {
  // The foundation issue's smooth target: 100 neurons on 1000 patterns, 800 epochs of full-batch
  // Rprop, error measured on 1000 fresh points.
  const Eigen::MatrixXd train = testing::UniformPoints(2, 1000, 1);
  const Eigen::MatrixXd test = testing::UniformPoints(2, 1000, 2);
  const Eigen::VectorXd train_v = testing::EvaluateTarget(&testing::BumpPlusSine, train);
  const Eigen::VectorXd test_v = testing::EvaluateTarget(&testing::BumpPlusSine, test);
  RbfNetwork network(2);
  NeuronPlacement placement;
  placement.count = 100;
  placement.sigma = 0.1;
  PlaceNeuronsOnPatterns(placement, train, train_v, &network);
  const double initial = std::sqrt(2 * network.SquaredError(test, test_v) / 1000);
  RpropTrainer::Options options;
  options.variant = GetParam();
  options.max_iterations = 800;
  const RbfFitObjective objective(network, train, train_v);
  Eigen::VectorXd theta = RbfFitObjective::ThetaFromNetwork(network);
  const TrainerSummary summary = RpropTrainer(options).Train(objective, &theta);
  ASSERT_TRUE(summary.IsUsable()) << summary.BriefReport();
  ASSERT_TRUE(objective.ApplyTheta(theta, &network));
  const double rmse = std::sqrt(2 * network.SquaredError(test, test_v) / 1000);
  // Stated target: held-out RMSE below 0.02 (the target's range is about 1.6), from an initial
  // RMSE above 0.5 for neurons placed with w = V.
  EXPECT_GT(initial, 0.2);
  EXPECT_LT(rmse, 0.02) << ToString(GetParam()) << ": " << summary.BriefReport();
  // Training reduced the cost monotonically overall (records[0] is the start).
  EXPECT_LT(summary.records.back().cost, summary.records.front().cost);
}

TEST(RpropTrainerTest, CallbacksStopAndAbort) {
  const testing::LinearLeastSquares problem(Eigen::MatrixXd::Identity(3, 3), Eigen::Vector3d(1, 2, 3));
  RpropTrainer::Options options;
  int calls = 0;
  options.callbacks.push_back([&calls](const IterationRecord& record) {
    ++calls;
    return record.iteration >= 5 ? CallbackResult::kStop : CallbackResult::kContinue;
  });
  Eigen::VectorXd theta = Eigen::VectorXd::Zero(3);
  TrainerSummary summary = RpropTrainer(options).Train(problem, &theta);
  EXPECT_EQ(summary.termination, TerminationType::kUserStop);
  EXPECT_EQ(summary.iterations, 5);
  EXPECT_EQ(calls, 5);
  EXPECT_EQ(summary.records.size(), 6u);
  EXPECT_TRUE(summary.IsUsable());
  options.callbacks = {[](const IterationRecord&) { return CallbackResult::kAbort; }};
  theta.setZero();
  summary = RpropTrainer(options).Train(problem, &theta);
  EXPECT_EQ(summary.termination, TerminationType::kUserAbort);
  EXPECT_FALSE(summary.IsUsable());
  options.callbacks = {StopAtCost(1e-3)};
  theta.setZero();
  summary = RpropTrainer(options).Train(problem, &theta);
  EXPECT_EQ(summary.termination, TerminationType::kUserStop);
  EXPECT_LE(summary.final_cost, 1e-3);
}

TEST(RpropTrainerTest, SummaryDefaultsAreSentinels) {
  const TrainerSummary summary;
  EXPECT_EQ(summary.message, "Train() was not called.");
  EXPECT_EQ(summary.initial_cost, -1.0);
  EXPECT_FALSE(summary.IsUsable());
}

TEST(RpropTrainerTest, ReportsObjectiveFailureInTheSummary) {
  // An objective whose cost is NaN beyond theta = 0.5: training must stop with kFailure and
  // return the best finite iterate, not throw.
  class Cliff final : public LeastSquaresObjective {
   public:
    int num_parameters() const override { return 1; }
    int num_samples() const override { return 1; }
    int residual_size() const override { return 1; }
    bool EvaluateSample(int, CRef theta, Eigen::Ref<Eigen::VectorXd> r,
                        Eigen::MatrixXd* jacobian) const override {
      if (theta(0) > 0.5) return false;
      r(0) = theta(0) - 2.0;
      if (jacobian != nullptr) *jacobian = Eigen::MatrixXd::Ones(1, 1);
      return true;
    }
  } cliff;
  Eigen::VectorXd theta = Eigen::VectorXd::Zero(1);
  const TrainerSummary summary = RpropTrainer().Train(cliff, &theta);
  EXPECT_EQ(summary.termination, TerminationType::kFailure);
  EXPECT_THAT(summary.message, HasSubstr("could not be evaluated at iteration"));
  EXPECT_LE(theta(0), 0.5);
}

TEST(RpropTrainerTest, InvalidOptionsAndArgumentsThrow) {
  RpropTrainer::Options options;
  options.decrease = 1.5;
  EXPECT_THAT([&] { RpropTrainer trainer(options); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("decrease (eta-) must be in (0, 1)")));
  options = {};
  options.initial_step = 100;
  EXPECT_THAT([&] { RpropTrainer trainer(options); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("initial_step")));
  const testing::LinearLeastSquares problem(Eigen::MatrixXd::Identity(2, 2), Eigen::Vector2d(1, 2));
  Eigen::VectorXd wrong = Eigen::VectorXd::Zero(3);
  EXPECT_THAT([&] { RpropTrainer().Train(problem, &wrong); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("Train(): theta has size 3")));
  Eigen::VectorXd nan = Eigen::VectorXd::Constant(2, std::nan(""));
  EXPECT_THAT([&] { RpropTrainer().Train(problem, &nan); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("theta is not finite")));
  EXPECT_EQ(RpropVariantFromString("irprop-"), Variant::kIRpropMinus);
  EXPECT_THAT([] { RpropVariantFromString("adam"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("unknown name 'adam'")));
}

}  // namespace
}  // namespace vfa::solvers
