#include "vfa/solvers/sequence_trainer.h"

#include <memory>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "testing/problems.h"
#include "vfa/rbf_fit_objective.h"
#include "vfa/solvers/levenberg_marquardt_trainer.h"
#include "vfa/solvers/make_trainer.h"
#include "vfa/solvers/rprop_trainer.h"

namespace vfa::solvers {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

std::shared_ptr<const Trainer> Rprop(int epochs, std::vector<IterationCallback> callbacks = {}) {
  RpropTrainer::Options options;
  options.max_iterations = epochs;
  options.callbacks = std::move(callbacks);
  return std::make_shared<RpropTrainer>(options);
}

std::shared_ptr<const Trainer> Lm(int steps) {
  LevenbergMarquardtTrainer::Options options;
  options.max_iterations = steps;
  return std::make_shared<LevenbergMarquardtTrainer>(options);
}

SequenceTrainer::Options Stages(std::vector<std::shared_ptr<const Trainer>> stages,
                                std::string name = "") {
  SequenceTrainer::Options options;
  options.stages = std::move(stages);
  options.name = std::move(name);
  return options;
}

TEST(SequenceTrainerTest, RpropThenLmReachesTheKnownOptimumAndFillsTheSummary) {
  const testing::KnownOptimumFit fit;
  const RbfFitObjective objective(fit.truth, fit.points, fit.Targets(fit.points));
  const SequenceTrainer trainer(Stages({Rprop(50), Lm(200)}));
  EXPECT_EQ(trainer.name(), "irprop+>lm");
  EXPECT_EQ(SequenceTrainer(Stages({Rprop(50), Lm(200)}, "mine")).name(), "mine");
  Eigen::VectorXd theta = fit.Start();
  const TrainerSummary summary = trainer.Train(objective, &theta);
  ASSERT_TRUE(summary.IsUsable()) << summary.BriefReport();
  EXPECT_EQ(summary.trainer, "irprop+>lm");
  EXPECT_LT(summary.final_cost, 1e-14 * summary.initial_cost) << summary.BriefReport();
  // The first stage ran its 50 epochs from the start; the second finished the fit.
  Eigen::VectorXd start = fit.Start();
  const TrainerSummary first = Rprop(50)->Train(objective, &start);
  EXPECT_EQ(summary.initial_cost, first.initial_cost);
  EXPECT_EQ(summary.records[50].cost, first.records[50].cost);
  EXPECT_GT(summary.iterations, 50);
  EXPECT_THAT(summary.message, HasSubstr("irprop+: reached max_iterations; lm: "));
  // Records: one start record, then iterations numbered on through the stages, time ascending.
  ASSERT_EQ(summary.records.size(), static_cast<size_t>(summary.iterations) + 1);
  for (size_t k = 0; k < summary.records.size(); ++k) {
    EXPECT_EQ(summary.records[k].iteration, static_cast<int>(k));
    if (k > 0) {
      EXPECT_GE(summary.records[k].elapsed_seconds, summary.records[k - 1].elapsed_seconds);
    }
  }
  double cost = 0;
  ASSERT_TRUE(objective.EvaluateCostAndGradient(theta, &cost, nullptr));
  EXPECT_EQ(summary.final_cost, cost);
  RbfNetwork fitted = fit.truth;
  ASSERT_TRUE(objective.ApplyTheta(theta, &fitted));
  Eigen::VectorXd predicted;
  fitted.EvaluateBatch(fit.held_out, &predicted);
  EXPECT_LT((predicted - fit.Targets(fit.held_out)).lpNorm<Eigen::Infinity>(), 1e-6);
}

TEST(SequenceTrainerTest, AStageStoppedByACallbackEndsTheSequence) {
  const testing::KnownOptimumFit fit;
  const RbfFitObjective objective(fit.truth, fit.points, fit.Targets(fit.points));
  const IterationCallback abort_at_7 = [](const IterationRecord& r) {
    return r.iteration >= 7 ? CallbackResult::kAbort : CallbackResult::kContinue;
  };
  const SequenceTrainer trainer(Stages({Rprop(50, {abort_at_7}), Lm(200)}));
  Eigen::VectorXd theta = fit.Start();
  const TrainerSummary summary = trainer.Train(objective, &theta);
  EXPECT_EQ(summary.termination, TerminationType::kUserAbort);
  EXPECT_EQ(summary.iterations, 7);
  EXPECT_EQ(summary.records.size(), 8u);
  EXPECT_THAT(summary.message, ::testing::Not(HasSubstr("lm:")));
}

TEST(SequenceTrainerTest, RejectsBadOptionsAndBadNames) {
  EXPECT_THAT([] { SequenceTrainer(Stages({})); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("stages is empty")));
  EXPECT_THAT([] { SequenceTrainer(Stages({Rprop(1), nullptr})); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("stage 1 is null")));
  EXPECT_THAT([] { MakeTrainer("irprop+@x>lm", {}); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("'x' in 'irprop+@x>lm' is not an iteration count")));
  EXPECT_THAT([] { MakeTrainer("irprop+@-3>lm", {}); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("is not an iteration count")));
  EXPECT_THAT([] { MakeTrainer("irprop+>>lm", {}); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("an empty stage in 'irprop+>>lm'")));
  EXPECT_THAT([] { MakeTrainer("rprop-lm>lm", {}); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("rprop-lm cannot be a stage")));
  EXPECT_THAT([] { MakeTrainer("irprop+>bogus", {}); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("unknown trainer 'bogus'")));
}

TEST(SequenceTrainerTest, IsBuiltByNameWithPerStageBudgets) {
  const testing::KnownOptimumFit fit;
  const RbfFitObjective objective(fit.truth, fit.points, fit.Targets(fit.points));
  const auto trainer = MakeTrainer("rprop+@3>lm@2", {});
  EXPECT_EQ(trainer->name(), "rprop+>lm");
  Eigen::VectorXd theta = fit.Start();
  const TrainerSummary summary = trainer->Train(objective, &theta);
  EXPECT_EQ(summary.iterations, 5) << summary.BriefReport();
  EXPECT_EQ(MakeTrainer("ceres-lm:cgnr@4", {})->name(), "ceres-lm");
  // The 2 s configuration: its own budgets, whatever max_iterations says.
  TrainerSettings settings;
  settings.max_iterations = 1;
  const auto rprop_lm = MakeTrainer("rprop-lm", settings);
  EXPECT_EQ(rprop_lm->name(), "rprop-lm");
  const auto& stages = dynamic_cast<const SequenceTrainer&>(*rprop_lm).options().stages;
  ASSERT_EQ(stages.size(), 2u);
  EXPECT_EQ(dynamic_cast<const RpropTrainer&>(*stages[0]).options().max_iterations, kRpropLmEpochs);
  const auto& lm = dynamic_cast<const LevenbergMarquardtTrainer&>(*stages[1]).options();
  EXPECT_EQ(lm.max_iterations, kRpropLmSteps);
  EXPECT_EQ(lm.initial_lambda, kRpropLmInitialLambda);
}

}  // namespace
}  // namespace vfa::solvers
