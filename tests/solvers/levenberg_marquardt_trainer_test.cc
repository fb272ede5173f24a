#include "vfa/solvers/levenberg_marquardt_trainer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "testing/problems.h"
#include "vfa/rbf_fit_objective.h"
#include "vfa/solvers/make_trainer.h"

namespace vfa::solvers {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;
using LinearSolver = LevenbergMarquardtTrainer::LinearSolver;

class LmSolverTest : public ::testing::TestWithParam<LinearSolver> {};
INSTANTIATE_TEST_SUITE_P(BothSolvers, LmSolverTest,
                         ::testing::Values(LinearSolver::kCholesky, LinearSolver::kConjugateGradient));

TEST_P(LmSolverTest, SolvesLinearLeastSquares) {
  const testing::LinearLeastSquares problem = testing::MakeLinearProblem();
  LevenbergMarquardtTrainer::Options options;
  options.linear_solver = GetParam();
  options.cg_tolerance = 1e-12;
  options.max_iterations = 200;
  Eigen::VectorXd theta = Eigen::VectorXd::Zero(4);
  const TrainerSummary summary = LevenbergMarquardtTrainer(options).Train(problem, &theta);
  ASSERT_TRUE(summary.IsUsable()) << summary.BriefReport();
  EXPECT_LT((theta - problem.Minimizer()).lpNorm<Eigen::Infinity>(), 1e-7) << summary.BriefReport();
  EXPECT_EQ(summary.trainer, "lm");
  EXPECT_EQ(summary.termination, TerminationType::kConvergence);
}

TEST_P(LmSolverTest, ReachesTheKnownOptimumOfAnRbfFitWithSparseNormalEquations) {
  const testing::KnownOptimumFit fit;
  const RbfFitObjective objective(fit.truth, fit.points, fit.Targets(fit.points));
  LevenbergMarquardtTrainer::Options options;
  options.linear_solver = GetParam();
  options.max_iterations = 300;
  Eigen::VectorXd theta = fit.Start();
  const TrainerSummary summary = LevenbergMarquardtTrainer(options).Train(objective, &theta);
  ASSERT_TRUE(summary.IsUsable()) << summary.BriefReport();
  EXPECT_LT(summary.final_cost, 1e-14 * summary.initial_cost) << summary.BriefReport();
  for (size_t k = 1; k < summary.records.size(); ++k) {
    EXPECT_LE(summary.records[k].cost, summary.records[k - 1].cost) << "record " << k;
  }
  RbfNetwork fitted = fit.truth;
  ASSERT_TRUE(objective.ApplyTheta(theta, &fitted));
  Eigen::VectorXd predicted;
  fitted.EvaluateBatch(fit.held_out, &predicted);
  EXPECT_LT((predicted - fit.Targets(fit.held_out)).lpNorm<Eigen::Infinity>(), 1e-6);
}

TEST(LevenbergMarquardtTrainerTest, CallbacksAndFailuresAreSummaryStates) {
  const testing::KnownOptimumFit fit;
  const RbfFitObjective objective(fit.truth, fit.points, fit.Targets(fit.points));
  LevenbergMarquardtTrainer::Options options;
  options.callbacks.push_back([](const IterationRecord& r) {
    return r.iteration >= 3 ? CallbackResult::kStop : CallbackResult::kContinue;
  });
  Eigen::VectorXd theta = fit.Start();
  const TrainerSummary stopped = LevenbergMarquardtTrainer(options).Train(objective, &theta);
  EXPECT_EQ(stopped.termination, TerminationType::kUserStop);
  EXPECT_EQ(stopped.iterations, 3);
  // Non-finite theta cannot be applied: the objective fails at the start.
  Eigen::VectorXd bad = fit.Start();
  bad(2) = 800.0;  // log sigma of neuron 0: exp overflows
  const TrainerSummary failed = LevenbergMarquardtTrainer().Train(objective, &bad);
  EXPECT_EQ(failed.termination, TerminationType::kFailure);
  EXPECT_FALSE(failed.IsUsable());
}

TEST(LevenbergMarquardtTrainerTest, RejectsBadOptionsAndIsBuiltByName) {
  LevenbergMarquardtTrainer::Options options;
  options.cg_tolerance = 1.5;
  EXPECT_THAT([&] { LevenbergMarquardtTrainer{options}; },
              ThrowsMessage<std::invalid_argument>(HasSubstr("cg_tolerance must be in (0, 1)")));
  EXPECT_EQ(MakeTrainer("lm", {})->name(), "lm");
}

}  // namespace
}  // namespace vfa::solvers
