#include "vfa/solvers/ceres_trainer.h"

#include <cmath>
#include <stdexcept>
#include <tuple>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "testing/problems.h"
#include "vfa/mlp.h"
#include "vfa/mlp_fit_objective.h"
#include "vfa/random.h"
#include "vfa/rbf_fit_objective.h"
#include "vfa/solvers/make_trainer.h"
#include "vfa/solvers/rprop_trainer.h"

namespace vfa::solvers {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;
using Strategy = CeresTrainer::Strategy;
using LinearSolver = CeresTrainer::LinearSolver;
using Layout = CeresTrainer::Layout;

using testing::KnownOptimumFit;
using testing::MakeLinearProblem;

using Config = std::tuple<Strategy, LinearSolver, Layout>;
class CeresConfigTest : public ::testing::TestWithParam<Config> {
 protected:
  CeresTrainer::Options MakeOptions() const {
    CeresTrainer::Options options;
    std::tie(options.strategy, options.linear_solver, options.layout) = GetParam();
    return options;
  }
};
INSTANTIATE_TEST_SUITE_P(
    StrategiesSolversLayouts, CeresConfigTest,
    ::testing::Values(Config{Strategy::kLevenbergMarquardt, LinearSolver::kDenseQr, Layout::kDenseBlock},
                      Config{Strategy::kLevenbergMarquardt, LinearSolver::kDenseNormalCholesky,
                             Layout::kDenseBlock},
                      Config{Strategy::kLevenbergMarquardt, LinearSolver::kSparseNormalCholesky,
                             Layout::kPerSample},
                      Config{Strategy::kLevenbergMarquardt, LinearSolver::kCgnr, Layout::kDenseBlock},
                      Config{Strategy::kLevenbergMarquardt, LinearSolver::kCgnr, Layout::kPerSample},
                      Config{Strategy::kLevenbergMarquardt, LinearSolver::kSparseNormalCholesky,
                             Layout::kSparse},
                      Config{Strategy::kLevenbergMarquardt, LinearSolver::kCgnr, Layout::kSparse},
                      Config{Strategy::kDogleg, LinearSolver::kDenseQr, Layout::kDenseBlock},
                      Config{Strategy::kDogleg, LinearSolver::kDenseNormalCholesky, Layout::kPerSample}),
    [](const auto& param_info) {
      std::string name = std::string(ToString(std::get<0>(param_info.param))) + "_" +
                         ToString(std::get<1>(param_info.param)) + "_" + ToString(std::get<2>(param_info.param));
      for (char& c : name) c = c == '-' ? '_' : c;
      return name;
    });

TEST_P(CeresConfigTest, SolvesLinearLeastSquaresAndFillsTheSummary) {
  const testing::LinearLeastSquares problem = MakeLinearProblem();
  Eigen::VectorXd theta = Eigen::VectorXd::Zero(4);
  const CeresTrainer trainer(MakeOptions());
  const TrainerSummary summary = trainer.Train(problem, &theta);
  ASSERT_TRUE(summary.IsUsable()) << summary.BriefReport();
  EXPECT_LT((theta - problem.Minimizer()).lpNorm<Eigen::Infinity>(), 1e-8);
  EXPECT_EQ(summary.trainer, trainer.name());
  EXPECT_EQ(summary.termination, TerminationType::kConvergence) << summary.message;
  EXPECT_GT(summary.iterations, 0);
  EXPECT_GT(summary.initial_cost, summary.final_cost);
  double cost;
  ASSERT_TRUE(problem.EvaluateCostAndGradient(theta, &cost, nullptr));
  EXPECT_NEAR(summary.final_cost, cost, 1e-12);
  ASSERT_FALSE(summary.records.empty());
  EXPECT_EQ(summary.records.front().iteration, 0);
  EXPECT_DOUBLE_EQ(summary.records.front().cost, summary.initial_cost);
  EXPECT_GT(summary.total_seconds, 0.0);
}

TEST_P(CeresConfigTest, ReachesTheKnownOptimumOfAnRbfFit) {
  const KnownOptimumFit fit;
  RbfFitObjective objective(fit.truth, fit.points, fit.Targets(fit.points));
  CeresTrainer::Options options = MakeOptions();
  // The sparse layout exploits supports only with the thresholds in a block of their own.
  objective.set_separate_thresholds(options.layout == Layout::kSparse);
  Eigen::VectorXd theta = fit.Start();
  options.max_iterations = 200;
  const TrainerSummary summary = CeresTrainer(options).Train(objective, &theta);
  ASSERT_TRUE(summary.IsUsable()) << summary.BriefReport();
  EXPECT_LT(summary.final_cost, 1e-16 * summary.initial_cost + 1e-20) << summary.BriefReport();
  // Records hold the iterate's cost, which a trust-region method never increases.
  for (size_t k = 1; k < summary.records.size(); ++k) {
    EXPECT_LE(summary.records[k].cost, summary.records[k - 1].cost) << "record " << k;
  }
  RbfNetwork fitted = fit.truth;
  ASSERT_TRUE(objective.ApplyTheta(theta, &fitted));
  Eigen::VectorXd predicted;
  fitted.EvaluateBatch(fit.held_out, &predicted);
  EXPECT_LT((predicted - fit.Targets(fit.held_out)).lpNorm<Eigen::Infinity>(), 1e-7);
}

TEST(CeresTrainerTest, ReachesTheSameMinimumAsRprop) {
  const KnownOptimumFit fit;
  const RbfFitObjective objective(fit.truth, fit.points, fit.Targets(fit.points));
  Eigen::VectorXd ceres_theta = fit.Start(), rprop_theta = fit.Start();
  const TrainerSummary ceres_summary = CeresTrainer().Train(objective, &ceres_theta);
  RpropTrainer::Options rprop_options;
  rprop_options.max_iterations = 5000;
  const TrainerSummary rprop_summary = RpropTrainer(rprop_options).Train(objective, &rprop_theta);
  ASSERT_TRUE(ceres_summary.IsUsable() && rprop_summary.IsUsable());
  // Only the sum of the thresholds is identified, so compare the networks' values, and the
  // identified parameters (centres, widths, weights) directly.
  RbfNetwork by_ceres = fit.truth, by_rprop = fit.truth;
  ASSERT_TRUE(objective.ApplyTheta(ceres_theta, &by_ceres));
  ASSERT_TRUE(objective.ApplyTheta(rprop_theta, &by_rprop));
  Eigen::VectorXd v_ceres, v_rprop;
  by_ceres.EvaluateBatch(fit.held_out, &v_ceres);
  by_rprop.EvaluateBatch(fit.held_out, &v_rprop);
  EXPECT_LT((v_ceres - v_rprop).lpNorm<Eigen::Infinity>(), 1e-3);
  for (int i = 0; i < fit.truth.num_neurons(); ++i) {
    EXPECT_LT((by_ceres.center(i) - by_rprop.center(i)).norm(), 1e-2) << "neuron " << i;
    EXPECT_NEAR(by_ceres.weight(i), by_rprop.weight(i), 1e-2) << "neuron " << i;
  }
  EXPECT_LE(ceres_summary.final_cost, rprop_summary.final_cost);
}

TEST(CeresTrainerTest, TrainsTheProjectionMlp) {
  // The MLP test's rotation-plus-sine map (tests/libvfa/mlp_test.cc), two outputs per sample, so
  // residual blocks have two rows; Ceres on the MLP's analytic per-sample Jacobians.
  const auto target = &testing::RotationPlusSine;
  Rng rng(21);
  const Box square(Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, 1));
  const Eigen::MatrixXd train_x = UniformPoints(square, 300, &rng);
  const Eigen::MatrixXd test_x = UniformPoints(square, 300, &rng);
  Mlp mlp(Mlp::Options{{2, 20, 2}, Activation::kTanh, Activation::kLinear});
  mlp.FitNormalization(train_x, target(train_x));
  mlp.Initialize(&rng);
  const MlpFitObjective objective(mlp, train_x, target(train_x));
  for (Layout layout : {Layout::kDenseBlock, Layout::kPerSample}) {
    CeresTrainer::Options options;
    options.layout = layout;
    options.max_iterations = 100;
    Eigen::VectorXd theta = mlp.parameters();
    const TrainerSummary summary = CeresTrainer(options).Train(objective, &theta);
    ASSERT_TRUE(summary.IsUsable()) << summary.BriefReport();
    Mlp fitted = mlp;
    fitted.set_parameters(theta);
    Eigen::MatrixXd predicted;
    fitted.EvaluateBatch(test_x, &predicted);
    const double rmse = std::sqrt((predicted - target(test_x)).squaredNorm() / test_x.cols());
    // The MLP test asks 1e-2 of 3000 Rprop epochs; LM gets there in 100 iterations.
    EXPECT_LT(rmse, 1e-2) << ToString(layout) << ": " << summary.BriefReport();
  }
}

TEST(CeresTrainerTest, LayoutsGiveTheSameIterates) {
  const KnownOptimumFit fit;
  const RbfFitObjective objective(fit.truth, fit.points, fit.Targets(fit.points));
  CeresTrainer::Options options;
  options.max_iterations = 5;
  options.function_tolerance = 0;
  options.parameter_tolerance = 0;
  options.gradient_tolerance = 0;
  Eigen::VectorXd dense = fit.Start(), per_sample = fit.Start();
  options.layout = Layout::kDenseBlock;
  const TrainerSummary a = CeresTrainer(options).Train(objective, &dense);
  options.layout = Layout::kPerSample;
  const TrainerSummary b = CeresTrainer(options).Train(objective, &per_sample);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_LT((dense - per_sample).lpNorm<Eigen::Infinity>(), 1e-9);
  EXPECT_NEAR(a.final_cost, b.final_cost, 1e-12 * a.initial_cost);
}

TEST(CeresTrainerTest, SparseSupportDropsFarNeuronsAndKeepsTheThresholds) {
  const KnownOptimumFit fit;
  RbfFitObjective objective(fit.truth, fit.points, fit.Targets(fit.points));
  const Eigen::VectorXd theta = RbfFitObjective::ThetaFromNetwork(fit.truth);
  // By default each neuron is one contiguous block and every sample touches all of them.
  ASSERT_EQ(objective.ParameterBlocks().size(), 4u);
  EXPECT_EQ(objective.ParameterBlocks()[1], (std::vector<int>{5, 6, 7, 8, 9}));
  EXPECT_EQ(objective.SampleSupport(0, theta), (std::vector<int>{0, 1, 2, 3}));
  objective.set_separate_thresholds(true);
  const auto blocks = objective.ParameterBlocks();
  ASSERT_EQ(blocks.size(), 5u);  // 4 neurons + thresholds
  EXPECT_EQ(blocks.back(), (std::vector<int>{4, 9, 14, 19}));  // theta_i of each 5-entry neuron
  objective.set_support_cutoff(0.3);
  // Pattern 0 against each neuron's Gaussian factor.
  const Eigen::VectorXd g = fit.truth.GaussianFactors(fit.points.col(0));
  std::vector<int> expected;
  for (int k = 0; k < 4; ++k) {
    if (g(k) >= 0.3) expected.push_back(k);
  }
  expected.push_back(4);
  EXPECT_EQ(objective.SampleSupport(0, theta), expected);
  EXPECT_LT(expected.size(), 5u) << "the test wants a pattern some neuron does not reach";
}

TEST(CeresTrainerTest, MakeTrainerBuildsEveryNamedTrainer) {
  for (const std::string& name : TrainerNames()) {
    EXPECT_EQ(MakeTrainer(name, {})->name(), name);
  }
  const auto sparse = MakeTrainer("ceres-lm:cgnr:sparse", {});
  const auto* ceres = dynamic_cast<const CeresTrainer*>(sparse.get());
  ASSERT_NE(ceres, nullptr);
  EXPECT_EQ(ceres->options().linear_solver, LinearSolver::kCgnr);
  EXPECT_EQ(ceres->options().layout, Layout::kSparse);
  EXPECT_THAT([] { MakeTrainer("adam", {}); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("unknown trainer 'adam', expected one of "
                                                             "rprop+, rprop-, irprop+")));
  EXPECT_THAT([] { MakeTrainer("irprop+:cgnr", {}); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("only the ceres trainers")));
  EXPECT_THAT([] { MakeTrainer("ceres-dogleg:cgnr", {}); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("dogleg needs a factorising")));
}

TEST(CeresTrainerTest, CallbacksStopAbortAndThrowingAreReported) {
  const KnownOptimumFit fit;
  const RbfFitObjective objective(fit.truth, fit.points, fit.Targets(fit.points));
  auto run = [&](IterationCallback callback) {
    CeresTrainer::Options options;
    options.callbacks.push_back(std::move(callback));
    Eigen::VectorXd theta = fit.Start();
    return CeresTrainer(options).Train(objective, &theta);
  };
  const TrainerSummary stopped =
      run([](const IterationRecord& r) { return r.iteration >= 2 ? CallbackResult::kStop : CallbackResult::kContinue; });
  EXPECT_EQ(stopped.termination, TerminationType::kUserStop);
  EXPECT_TRUE(stopped.IsUsable());
  EXPECT_EQ(stopped.records.back().iteration, 2);
  const TrainerSummary aborted = run([](const IterationRecord&) { return CallbackResult::kAbort; });
  EXPECT_EQ(aborted.termination, TerminationType::kUserAbort);
  EXPECT_FALSE(aborted.IsUsable());
  const TrainerSummary threw = run([](const IterationRecord&) -> CallbackResult {
    throw std::runtime_error("disk full");
  });
  EXPECT_EQ(threw.termination, TerminationType::kUserAbort);
  EXPECT_THAT(threw.message, HasSubstr("disk full"));
}

TEST(CeresTrainerTest, CostToleranceStopsAsConvergence) {
  const KnownOptimumFit fit;
  const RbfFitObjective objective(fit.truth, fit.points, fit.Targets(fit.points));
  CeresTrainer::Options options;
  Eigen::VectorXd theta = fit.Start();
  double start_cost;
  ASSERT_TRUE(objective.EvaluateCostAndGradient(theta, &start_cost, nullptr));
  options.cost_tolerance = 1e-3 * start_cost;
  const TrainerSummary summary = CeresTrainer(options).Train(objective, &theta);
  EXPECT_EQ(summary.termination, TerminationType::kConvergence);
  EXPECT_EQ(summary.message, "cost below cost_tolerance");
  EXPECT_LE(summary.final_cost, options.cost_tolerance);
  EXPECT_GT(summary.final_cost, 1e-12 * start_cost);  // It stopped early, not at the optimum.
}

// An objective that cannot be evaluated anywhere.
class BrokenObjective final : public LeastSquaresObjective {
 public:
  int num_parameters() const override { return 2; }
  int num_samples() const override { return 3; }
  int residual_size() const override { return 1; }
  bool EvaluateSample(int, CRef, Eigen::Ref<Eigen::VectorXd>, Eigen::MatrixXd*) const override {
    return false;
  }
};

TEST(CeresTrainerTest, AnObjectiveFailureIsASummaryStateNotAnException) {
  Eigen::VectorXd theta = Eigen::VectorXd::Zero(2);
  const TrainerSummary summary = CeresTrainer().Train(BrokenObjective(), &theta);
  EXPECT_EQ(summary.termination, TerminationType::kFailure);
  EXPECT_FALSE(summary.IsUsable());
  EXPECT_FALSE(summary.message.empty());
  EXPECT_EQ(theta, Eigen::VectorXd::Zero(2));
}

TEST(CeresTrainerTest, RejectsBadOptionsAndNames) {
  CeresTrainer::Options options;
  options.strategy = Strategy::kDogleg;
  options.linear_solver = LinearSolver::kCgnr;
  EXPECT_THAT([&] { CeresTrainer{options}; },
              ThrowsMessage<std::invalid_argument>(HasSubstr("CeresTrainer::CeresTrainer(): "
                                                             "CeresTrainer::Options: dogleg")));
  options = {};
  options.num_threads = 0;
  EXPECT_THAT([&] { CeresTrainer{options}; },
              ThrowsMessage<std::invalid_argument>(HasSubstr("num_threads")));
  EXPECT_EQ(CeresStrategyFromString("dogleg"), Strategy::kDogleg);
  EXPECT_EQ(CeresLinearSolverFromString("cgnr"), LinearSolver::kCgnr);
  EXPECT_EQ(CeresLayoutFromString("per-sample"), Layout::kPerSample);
  EXPECT_THAT([] { CeresLinearSolverFromString("magic"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("unknown name 'magic', expected one of "
                                                             "dense-qr, dense-normal-cholesky")));
  Eigen::VectorXd wrong_size = Eigen::VectorXd::Zero(3);
  EXPECT_THROW(CeresTrainer().Train(MakeLinearProblem(), &wrong_size), std::invalid_argument);
}

}  // namespace
}  // namespace vfa::solvers
