#include "vfa/learned_projection.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "testing/gradient_check.h"
#include "vfa/atomic_file.h"
#include "vfa/forward_exploration.h"
#include "vfa/projection_ensemble.h"
#include "vfa/solvers/rprop_trainer.h"
#include "vfa/transition_dataset.h"

namespace vfa {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;
using Direction = ProjectionNetwork::Direction;

// z' = A z + B a on R^2 with a in [-1, 1]; fails (as an integrator might) when z_0 > fail_above.
class LinearDynamics final : public Dynamics {
 public:
  explicit LinearDynamics(double fail_above = 1e300)
      : Dynamics(2, 1, 0.5, Box(Eigen::VectorXd::Constant(1, -1), Eigen::VectorXd::Constant(1, 1))),
        fail_above_(fail_above) {
    a_ << 0.9, 0.2, -0.1, 0.95;
    b_ << 0.0, 0.5;
  }
  const Eigen::Matrix2d& a() const { return a_; }
  const Eigen::Vector2d& b() const { return b_; }
  std::unique_ptr<Dynamics> Clone() const override { return std::make_unique<LinearDynamics>(*this); }

 private:
  void DoStep(CRef state, CRef action, Eigen::VectorXd* next) const override {
    *next = a_ * state + b_ * action(0);
  }
  StepStatus DoTryStep(CRef state, CRef action, Eigen::VectorXd* next) const override {
    if (state(0) > fail_above_) return {false, "test failure"};
    DoStep(state, action, next);
    return {true, ""};
  }
  Eigen::Matrix2d a_;
  Eigen::Vector2d b_;
  double fail_above_;
};

const Box kUnitSquare(Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, 1));

TransitionDataset Explore(const Dynamics& dynamics, int count, std::uint64_t seed) {
  TransitionDataset data(dynamics.state_size(), dynamics.action_size(), dynamics.time_step(),
                         dynamics.action_bounds());
  ForwardExplorationOptions options;
  options.num_transitions = count;
  options.seed = seed;
  const ForwardExplorationSummary summary = ExploreBox(dynamics, kUnitSquare, options, &data);
  EXPECT_TRUE(summary.complete) << summary.message;
  return data;
}

solvers::RpropTrainer Rprop(int epochs) {
  solvers::RpropTrainer::Options options;
  options.max_iterations = epochs;
  return solvers::RpropTrainer(options);
}

ProjectionNetwork TrainSmall(const TransitionDataset& data, Direction direction, int epochs = 1500,
                             std::uint64_t seed = 3) {
  ProjectionNetwork::TrainingOptions options;
  options.hidden_layers = {8};
  options.seed = seed;
  TrainerSummary summary;
  ProjectionNetwork net =
      ProjectionNetwork::Train(data, direction, options, Rprop(epochs), &summary);
  EXPECT_TRUE(summary.IsUsable()) << summary.BriefReport();
  return net;
}

class LinearProjectionTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const LinearDynamics dynamics;
    train_ = new TransitionDataset(Explore(dynamics, 400, 1));
    test_ = new TransitionDataset(Explore(dynamics, 200, 2));
    model_ = new LearnedProjection(TrainSmall(*train_, Direction::kForward),
                                   TrainSmall(*train_, Direction::kInverse));
    // A second training from another initialisation, for the ensemble tests.
    other_ = new LearnedProjection(TrainSmall(*train_, Direction::kForward, 1500, 11),
                                   TrainSmall(*train_, Direction::kInverse, 1500, 11));
  }
  static void TearDownTestSuite() {
    delete other_;
    delete model_;
    delete test_;
    delete train_;
  }
  static TransitionDataset* train_;
  static TransitionDataset* test_;
  static LearnedProjection* model_;
  static LearnedProjection* other_;
};
TransitionDataset* LinearProjectionTest::train_ = nullptr;
TransitionDataset* LinearProjectionTest::test_ = nullptr;
LearnedProjection* LinearProjectionTest::model_ = nullptr;
LearnedProjection* LinearProjectionTest::other_ = nullptr;

TEST_F(LinearProjectionTest, RecoversTheLinearSystem) {
  const LinearDynamics truth;
  ASSERT_TRUE(model_->can_step_back());
  EXPECT_EQ(model_->time_step(), truth.time_step());
  double forward_sq = 0, inverse_sq = 0, round_trip_sq = 0;
  Eigen::VectorXd next, back, round_trip;
  for (int i = 0; i < test_->size(); ++i) {
    model_->Step(test_->states().col(i), test_->actions().col(i), &next);
    forward_sq += (next - test_->next_states().col(i)).squaredNorm();
    ASSERT_TRUE(model_->StepBack(test_->next_states().col(i), test_->actions().col(i), &back).ok);
    inverse_sq += (back - test_->states().col(i)).squaredNorm();
    ASSERT_TRUE(model_->StepBack(next, test_->actions().col(i), &round_trip).ok);
    round_trip_sq += (round_trip - test_->states().col(i)).squaredNorm();
  }
  const double n = test_->size();
  // The state change (A - I) z + B a spans about +-0.6 per dimension on the unit square; the
  // stated target is an RMSE below 1% of that (6e-3) on held-out transitions.
  EXPECT_LT(std::sqrt(forward_sq / n), 6e-3);
  EXPECT_LT(std::sqrt(inverse_sq / n), 6e-3);
  EXPECT_LT(std::sqrt(round_trip_sq / n), 1.2e-2);  // Two 1% errors in sequence.
  // The learned action Jacobian is B (the model is linear in a). A fitted network's derivative
  // is less accurate than its values (1% above): the stated target is an RMS error over the
  // held-out states below 5% of |B| = 0.5.
  Eigen::VectorXd successor;
  Eigen::MatrixXd jacobian;
  double jacobian_sq = 0;
  for (int i = 0; i < test_->size(); ++i) {
    ASSERT_TRUE(model_->StepWithActionJacobian(test_->states().col(i), test_->actions().col(i),
                                               &successor, &jacobian).ok);
    jacobian_sq += (jacobian - truth.b()).squaredNorm();
  }
  EXPECT_LT(std::sqrt(jacobian_sq / n), 0.05 * truth.b().norm());
}

TEST_F(LinearProjectionTest, ActionJacobianMatchesCentralDifferencesOfStep) {
  const Eigen::Vector2d state(0.4, 0.7);
  const Eigen::VectorXd action = Eigen::VectorXd::Constant(1, -0.2);
  Eigen::VectorXd next;
  Eigen::MatrixXd jacobian;
  ASSERT_TRUE(model_->StepWithActionJacobian(state, action, &next, &jacobian).ok);
  EXPECT_TRUE(model_->has_analytic_action_jacobian());  // so ProjectedValue offers the gradient
  EXPECT_EQ(jacobian.rows(), 2);
  EXPECT_EQ(jacobian.cols(), 1);
  for (int k = 0; k < 2; ++k) {
    const Eigen::VectorXd numeric = testing::CentralDifferenceGradient(
        [&](const Eigen::VectorXd& a) {
          Eigen::VectorXd out;
          model_->Step(state, a, &out);
          return out(k);
        },
        action);
    EXPECT_LT(testing::MaxRelativeError(jacobian.row(k).transpose(), numeric), 1e-7);
  }
  Eigen::VectorXd stepped;
  model_->Step(state, action, &stepped);
  EXPECT_LT((next - stepped).norm(), 1e-15);
}

TEST_F(LinearProjectionTest, StepManyEqualsStepPerColumn) {
  const Eigen::Vector2d state(-0.5, 0.1);
  Eigen::MatrixXd actions(1, 40);
  for (int j = 0; j < 40; ++j) actions(0, j) = -1.0 + 2.0 * j / 39.0;
  Eigen::MatrixXd many;
  model_->StepMany(state, actions, &many);
  ASSERT_EQ(many.cols(), 40);
  Eigen::VectorXd one;
  for (int j = 0; j < 40; ++j) {
    model_->Step(state, actions.col(j), &one);
    // Only the vectorised vs scalar tail of exp() may differ: a few ulps.
    EXPECT_LT((many.col(j) - one).norm(), 1e-14) << j;
  }
}

TEST_F(LinearProjectionTest, EnsembleIsTheMeanOfItsMembersInEveryStep) {
  const auto a = std::make_shared<const LearnedProjection>(*model_);
  const auto b = std::make_shared<const LearnedProjection>(*other_);
  const ProjectionEnsemble ensemble({a, b});
  ASSERT_EQ(ensemble.size(), 2);
  EXPECT_TRUE(ensemble.can_step_back());
  EXPECT_TRUE(ensemble.has_analytic_action_jacobian());
  const Eigen::Vector2d state(0.4, -0.3);
  const Eigen::VectorXd action = Eigen::VectorXd::Constant(1, 0.6);
  Eigen::VectorXd mean, next_a, next_b;
  ensemble.Step(state, action, &mean);
  a->Step(state, action, &next_a);
  b->Step(state, action, &next_b);
  EXPECT_NE(next_a, next_b);  // two trainings, two models
  EXPECT_LT((mean - 0.5 * (next_a + next_b)).norm(), 1e-15);
  Eigen::VectorXd back, back_a, back_b;
  ASSERT_TRUE(ensemble.StepBack(state, action, &back).ok);
  ASSERT_TRUE(a->StepBack(state, action, &back_a).ok);
  ASSERT_TRUE(b->StepBack(state, action, &back_b).ok);
  EXPECT_LT((back - 0.5 * (back_a + back_b)).norm(), 1e-15);
  Eigen::MatrixXd actions(1, 7);
  for (int j = 0; j < 7; ++j) actions(0, j) = -1.0 + j / 3.0;
  Eigen::MatrixXd many;
  ensemble.StepMany(state, actions, &many);
  Eigen::VectorXd one;
  for (int j = 0; j < 7; ++j) {
    ensemble.Step(state, actions.col(j), &one);
    EXPECT_LT((many.col(j) - one).norm(), 1e-14) << j;
  }
  Eigen::VectorXd successor;
  Eigen::MatrixXd jacobian;
  ASSERT_TRUE(ensemble.StepWithActionJacobian(state, action, &successor, &jacobian).ok);
  EXPECT_LT((successor - mean).norm(), 1e-15);
  for (int k = 0; k < 2; ++k) {
    const Eigen::VectorXd numeric = testing::CentralDifferenceGradient(
        [&](const Eigen::VectorXd& u) {
          Eigen::VectorXd out;
          ensemble.Step(state, u, &out);
          return out(k);
        },
        action);
    EXPECT_LT(testing::MaxRelativeError(jacobian.row(k).transpose(), numeric), 1e-7) << k;
  }
  // One member is that member exactly; a copy flies the same.
  const ProjectionEnsemble single({a});
  Eigen::VectorXd alone;
  single.Step(state, action, &alone);
  EXPECT_EQ(alone, next_a);
  const std::unique_ptr<Dynamics> copy = ensemble.Clone();
  copy->Step(state, action, &one);
  EXPECT_EQ(one, mean);
}

TEST_F(LinearProjectionTest, EnsembleErrorIsAtMostTheMembersMeanError) {
  // The squared error is convex, so the mean prediction's error on held-out transitions is never
  // above the members' average error (and is below it where the members disagree).
  const auto a = std::make_shared<const LearnedProjection>(*model_);
  const auto b = std::make_shared<const LearnedProjection>(*other_);
  const ProjectionEnsemble ensemble({a, b});
  double sq_ensemble = 0, sq_a = 0, sq_b = 0;
  Eigen::VectorXd next;
  for (int i = 0; i < test_->size(); ++i) {
    const Eigen::VectorXd truth = test_->next_states().col(i);  // a copy: the Ref is a temporary
    ensemble.Step(test_->states().col(i), test_->actions().col(i), &next);
    sq_ensemble += (next - truth).squaredNorm();
    a->Step(test_->states().col(i), test_->actions().col(i), &next);
    sq_a += (next - truth).squaredNorm();
    b->Step(test_->states().col(i), test_->actions().col(i), &next);
    sq_b += (next - truth).squaredNorm();
  }
  EXPECT_LT(sq_ensemble, 0.5 * (sq_a + sq_b));
}

TEST_F(LinearProjectionTest, EnsembleRejectsBadMembersAndStepsBackOnlyWithEveryInverse) {
  const auto a = std::make_shared<const LearnedProjection>(*model_);
  EXPECT_THAT([] { ProjectionEnsemble({}); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("no members")));
  EXPECT_THAT([&] { ProjectionEnsemble({a, nullptr}); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("member 1 is null")));
  // A member of another system (3 states) cannot be averaged with a 2-state one.
  TransitionDataset wide(3, 1, 0.5, model_->action_bounds());
  Eigen::VectorXd z = Eigen::VectorXd::Zero(3), u = Eigen::VectorXd::Zero(1);
  for (int i = 0; i < 30; ++i) {
    z(0) = 0.03 * i;
    wide.Add(z, u, z);
  }
  const auto other_size =
      std::make_shared<const LearnedProjection>(TrainSmall(wide, Direction::kForward, 5));
  EXPECT_THAT([&] { ProjectionEnsemble({a, other_size}); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("member 1 differs from member 0")));
  const auto forward_only = std::make_shared<const LearnedProjection>(model_->forward());
  const ProjectionEnsemble no_inverse({a, forward_only});
  EXPECT_FALSE(no_inverse.can_step_back());
  Eigen::VectorXd back;
  EXPECT_THROW(no_inverse.StepBack(Eigen::Vector2d(0.1, 0.2), Eigen::VectorXd::Zero(1), &back),
               std::logic_error);
  EXPECT_THAT([&] { no_inverse.member(2); },
              ThrowsMessage<std::out_of_range>(HasSubstr("index 2 of 2 members")));
}

TEST_F(LinearProjectionTest, SaveLoadRoundTripIsExactAndCorruptionIsReported) {
  const std::string dir = ::testing::TempDir();
  model_->forward().Save(dir + "/p_plus.txt");
  model_->inverse().Save(dir + "/p_minus.txt");
  const LearnedProjection loaded = LearnedProjection::Load(dir + "/p_plus.txt", dir + "/p_minus.txt");
  EXPECT_EQ(loaded.forward().ToText(), model_->forward().ToText());
  EXPECT_EQ(loaded.inverse().mlp().parameters(), model_->inverse().mlp().parameters());
  EXPECT_EQ(loaded.forward().domain().lower, model_->forward().domain().lower);
  Eigen::VectorXd a, b;
  model_->Step(Eigen::Vector2d(0.1, 0.2), Eigen::VectorXd::Constant(1, 0.3), &a);
  loaded.Step(Eigen::Vector2d(0.1, 0.2), Eigen::VectorXd::Constant(1, 0.3), &b);
  EXPECT_EQ(a, b);  // Bitwise.
  EXPECT_FALSE(LearnedProjection::Load(dir + "/p_plus.txt").can_step_back());

  std::string text = ReadFile(dir + "/p_plus.txt");
  const std::size_t pos = text.find("layer ") + 7;
  text[pos] = text[pos] == '3' ? '4' : '3';
  WriteFileAtomically(dir + "/corrupt.txt", text);
  EXPECT_THAT([&] { ProjectionNetwork::Load(dir + "/corrupt.txt"); },
              ThrowsMessage<std::runtime_error>(HasSubstr("checksum mismatch")));
  WriteFileAtomically(dir + "/truncated.txt", ReadFile(dir + "/p_plus.txt").substr(0, 200));
  EXPECT_THAT([&] { ProjectionNetwork::Load(dir + "/truncated.txt"); },
              ThrowsMessage<std::runtime_error>(HasSubstr("truncated.txt: line")));
  EXPECT_THAT([&] { LearnedProjection::Load(dir + "/p_minus.txt"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("not a forward projection")));
}

// z0' = z0 + 0.3 tanh(z1), z1' = z1 + a: the second dimension is a known increment, like the
// aircraft's alpha_{i+1} = alpha_i + r_i (eq. 18).
class IncrementDynamics final : public Dynamics {
 public:
  IncrementDynamics()
      : Dynamics(2, 1, 1.0, Box(Eigen::VectorXd::Constant(1, -0.2), Eigen::VectorXd::Constant(1, 0.2))) {}
  std::unique_ptr<Dynamics> Clone() const override {
    return std::make_unique<IncrementDynamics>(*this);
  }

 private:
  void DoStep(CRef z, CRef a, Eigen::VectorXd* next) const override {
    *next = Eigen::Vector2d(z(0) + 0.3 * std::tanh(z(1)), z(1) + a(0));
  }
};

TEST(ProjectionNetworkTest, KnownActionCouplingIsExactAndSaved) {
  const IncrementDynamics dynamics;
  const TransitionDataset train = Explore(dynamics, 300, 5);
  const TransitionDataset test = Explore(dynamics, 100, 6);
  ProjectionNetwork::TrainingOptions options;
  options.hidden_layers = {6};
  options.known_action_coupling = Eigen::Vector2d(0.0, 1.0);
  // Deliberately undertrained (20 epochs): the known dimension must be exact regardless, the
  // other one is not (checked below, so the test sees the difference).
  const ProjectionNetwork forward =
      ProjectionNetwork::Train(train, Direction::kForward, options, Rprop(20), nullptr);
  const ProjectionNetwork inverse =
      ProjectionNetwork::Train(train, Direction::kInverse, options, Rprop(20), nullptr);
  EXPECT_EQ(forward.action_coupling(), Eigen::MatrixXd(Eigen::Vector2d(0.0, 1.0)));
  EXPECT_EQ(inverse.action_coupling(), Eigen::MatrixXd(Eigen::Vector2d(0.0, -1.0)));
  Eigen::MatrixXd next, previous;
  forward.PredictBatch(test.states(), test.actions(), &next);
  inverse.PredictBatch(test.next_states(), test.actions(), &previous);
  const Eigen::MatrixXd forward_error = next - test.next_states();
  const Eigen::MatrixXd inverse_error = previous - test.states();
  // The known dimension's targets are zero up to rounding, so its output scale is floored at
  // 1e-9 of the other's: what the network adds there is below ~1e-9 of the state change.
  EXPECT_LT(forward_error.row(1).lpNorm<Eigen::Infinity>(), 1e-9);
  EXPECT_LT(inverse_error.row(1).lpNorm<Eigen::Infinity>(), 1e-9);
  EXPECT_GT(forward_error.row(0).lpNorm<Eigen::Infinity>(), 1e-6);  // the learned part is not
  // The analytic action Jacobian includes the coupling: central differences of Predict.
  const Eigen::Vector2d z(0.3, -0.4);
  const Eigen::VectorXd a = Eigen::VectorXd::Constant(1, 0.1);
  for (const ProjectionNetwork* net : {&forward, &inverse}) {
    Eigen::VectorXd to;
    Eigen::MatrixXd jacobian;
    net->PredictWithActionJacobian(z, a, &to, &jacobian);
    EXPECT_LT((to - net->Predict(z, a)).norm(), 1e-15);
    for (int k = 0; k < 2; ++k) {
      const Eigen::VectorXd numeric = testing::CentralDifferenceGradient(
          [&](const Eigen::VectorXd& x) { return net->Predict(z, x)(k); }, a);
      EXPECT_LT(testing::MaxRelativeError(jacobian.row(k).transpose(), numeric), 1e-7);
    }
    EXPECT_NEAR(jacobian(1, 0), net->action_coupling()(1, 0), 1e-8);
  }
  // Save/Load: version 2 with the coupling line, bitwise round trip.
  const std::string path = ::testing::TempDir() + "/coupled.txt";
  forward.Save(path);
  const std::string text = ReadFile(path);
  EXPECT_EQ(text.rfind("vfa-projection 2\n", 0), 0u);
  EXPECT_THAT(text, HasSubstr("\naction_coupling 0 1\n"));
  const ProjectionNetwork loaded = ProjectionNetwork::Load(path);
  EXPECT_EQ(loaded.ToText(), text);
  EXPECT_EQ(loaded.Predict(z, a), forward.Predict(z, a));
  // A wrong-sized coupling is a caller mistake.
  options.known_action_coupling = Eigen::Vector3d(0, 1, 0);
  EXPECT_THAT([&] { ProjectionNetwork::Train(train, Direction::kForward, options, Rprop(1), nullptr); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("ProjectionNetwork::Train()")));
}

TEST(ProjectionNetworkTest, UncoupledNetworksStillWriteVersionOne) {
  const TransitionDataset data = Explore(LinearDynamics(), 50, 7);
  const ProjectionNetwork net = TrainSmall(data, Direction::kForward, 5);
  EXPECT_TRUE(net.action_coupling().isZero(0.0));
  EXPECT_EQ(net.ToText().rfind("vfa-projection 1\n", 0), 0u);
}

TEST(ProjectionNetworkTest, SameSeedGivesTheSameModel) {
  const LinearDynamics dynamics;
  const TransitionDataset data = Explore(dynamics, 100, 5);
  const ProjectionNetwork a = TrainSmall(data, Direction::kForward, 30, 9);
  const ProjectionNetwork b = TrainSmall(data, Direction::kForward, 30, 9);
  const ProjectionNetwork c = TrainSmall(data, Direction::kForward, 30, 10);
  EXPECT_EQ(a.ToText(), b.ToText());
  EXPECT_NE(a.mlp().parameters(), c.mlp().parameters());
  EXPECT_EQ(Explore(dynamics, 50, 5).ToCsv(), Explore(dynamics, 50, 5).ToCsv());
}

TEST(ForwardExplorationTest, DropsAndCountsFailedSteps) {
  const LinearDynamics dynamics(/*fail_above=*/0.5);  // A quarter of the square fails.
  TransitionDataset data(2, 1, 0.5, dynamics.action_bounds());
  ForwardExplorationOptions options;
  options.num_transitions = 300;
  const ForwardExplorationSummary summary = ExploreBox(dynamics, kUnitSquare, options, &data);
  EXPECT_TRUE(summary.complete);
  EXPECT_EQ(data.size(), 300);
  EXPECT_EQ(summary.attempted_steps, summary.recorded + summary.failed_steps);
  EXPECT_GT(summary.failed_steps, 50);   // Expect ~100 (1/4 of ~400 attempts).
  EXPECT_LT(summary.failed_steps, 160);
  EXPECT_LE(data.states().row(0).maxCoeff(), 0.5);
  EXPECT_THAT(summary.message, HasSubstr("failed and dropped"));
}

TEST(ForwardExplorationTest, AtStatesStartsOnlyFromTheGivenStatesAndDropsFailures) {
  const LinearDynamics dynamics(/*fail_above=*/0.5);
  Eigen::MatrixXd states(2, 3);
  states << 0.1, -0.7, 0.9,  // The third state always fails.
      0.3, 0.2, -0.4;
  TransitionDataset data(2, 1, 0.5, dynamics.action_bounds());
  ForwardExplorationOptions options;
  options.num_transitions = 300;
  options.seed = 4;
  const ForwardExplorationSummary summary = ExploreAtStates(dynamics, states, options, &data);
  EXPECT_TRUE(summary.complete) << summary.message;
  EXPECT_EQ(data.size(), 300);
  EXPECT_EQ(summary.attempted_steps, summary.recorded + summary.failed_steps);
  EXPECT_GT(summary.failed_steps, 100);  // Expect ~150: a third of ~450 attempts.
  EXPECT_LT(summary.failed_steps, 220);
  int first = 0;
  for (int j = 0; j < data.size(); ++j) {
    const bool is_first = data.states().col(j) == states.col(0);
    first += is_first;
    EXPECT_TRUE(is_first || data.states().col(j) == states.col(1)) << "column " << j;
    EXPECT_LT((data.next_states().col(j) - dynamics.a() * data.states().col(j) -
               dynamics.b() * data.actions()(0, j)).norm(), 1e-15);
  }
  EXPECT_GT(first, 100);  // Both usable states are drawn (expect ~150 each).
  EXPECT_LT(first, 200);
  EXPECT_GT(data.actions().row(0).maxCoeff() - data.actions().row(0).minCoeff(), 1.8);
  // The same seed gives the same data.
  TransitionDataset again(2, 1, 0.5, dynamics.action_bounds());
  ExploreAtStates(dynamics, states, options, &again);
  EXPECT_EQ(again.ToCsv(), data.ToCsv());
}

TEST(ForwardExplorationTest, AtStatesRejectsBadStates) {
  const LinearDynamics dynamics;
  TransitionDataset data(2, 1, 0.5, dynamics.action_bounds());
  const ForwardExplorationOptions options;
  EXPECT_THAT([&] { ExploreAtStates(dynamics, Eigen::MatrixXd(2, 0), options, &data); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("ExploreAtStates(): states is 2 x 0")));
  EXPECT_THAT([&] { ExploreAtStates(dynamics, Eigen::MatrixXd::Zero(3, 4), options, &data); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("expected 2 rows")));
  Eigen::MatrixXd nan = Eigen::MatrixXd::Zero(2, 2);
  nan(1, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT([&] { ExploreAtStates(dynamics, nan, options, &data); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("not all finite")));
  EXPECT_THAT([&] { ExploreAtStates(dynamics, Eigen::MatrixXd::Zero(2, 2), options, nullptr); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("ExploreAtStates(): data is null")));
  EXPECT_EQ(data.size(), 0);
}

TEST(ForwardExplorationTest, EpisodesFollowThePolicyAndExploreAroundIt) {
  const LinearDynamics dynamics;
  TransitionDataset data(2, 1, 0.5, dynamics.action_bounds());
  ForwardExplorationOptions options;
  options.num_transitions = 200;
  options.actions_per_state = 1;
  options.uniform_action_probability = 0.0;
  options.action_noise_fraction = 0.05;  // +-0.1 around the policy's action.
  int starts = 0;
  const ForwardExplorationSummary summary = ExploreAlongEpisodes(
      dynamics,
      [&](Rng*) {
        ++starts;
        return Eigen::Vector2d(0.8, -0.8);
      },
      [](CRef, Rng*, Eigen::VectorXd* action) { *action = Eigen::VectorXd::Constant(1, 0.5); },
      [](CRef, int steps) { return steps >= 10; }, options, &data);
  EXPECT_EQ(data.size(), 200);
  EXPECT_EQ(summary.episodes, starts);
  EXPECT_EQ(summary.episodes, 10);  // 10 steps x (1 explored + 1 policy) per episode.
  EXPECT_LE((data.actions().array() - 0.5).abs().maxCoeff(), 0.1);
  // Each episode starts at (0.8, -0.8): that state is among the sources.
  EXPECT_EQ(data.states().col(0), Eigen::Vector2d(0.8, -0.8));
}

TEST(TransitionDatasetTest, CsvRoundTripIsExactAndBadFilesGiveClearErrors) {
  const LinearDynamics dynamics;
  const TransitionDataset data = Explore(dynamics, 20, 3);
  const std::string path = ::testing::TempDir() + "/transitions.csv";
  data.Save(path);
  const TransitionDataset loaded = TransitionDataset::Load(path);
  EXPECT_EQ(loaded.size(), 20);
  EXPECT_EQ(loaded.states(), data.states());
  EXPECT_EQ(loaded.next_states(), data.next_states());
  EXPECT_EQ(loaded.action_bounds().upper, data.action_bounds().upper);
  EXPECT_EQ(loaded.time_step(), 0.5);
  const std::string csv = data.ToCsv();
  EXPECT_THAT(csv, HasSubstr("z0,z1,a0,next_z0,next_z1\n"));

  auto load = [](const std::string& text) { TransitionDataset::FromCsv(text, "t.csv"); };
  EXPECT_THAT([&] { load("z0,z1\n"); }, ThrowsMessage<std::runtime_error>(HasSubstr("line 1: not a vfa")));
  const std::string meta = csv.substr(0, csv.find('\n') + 1);
  EXPECT_THAT([&] { load(meta + "z0,a0\n"); },
              ThrowsMessage<std::runtime_error>(HasSubstr("line 2: the header row does not match")));
  const std::string head = csv.substr(0, csv.find('\n', meta.size()) + 1);
  EXPECT_THAT([&] { load(head + "1,2,3,4\n"); },
              ThrowsMessage<std::runtime_error>(HasSubstr("line 3: 4 fields, expected 5")));
  EXPECT_THAT([&] { load(head + "1,2,x,4,5\n"); },
              ThrowsMessage<std::runtime_error>(HasSubstr("line 3: field 3 ('x') is not a number")));
  EXPECT_THAT([&] { load(head + "1,2,nan,4,5\n"); },
              ThrowsMessage<std::runtime_error>(HasSubstr("not finite")));
  EXPECT_THAT([] { TransitionDataset::Load("/nonexistent/t.csv"); },
              ThrowsMessage<std::runtime_error>(HasSubstr("TransitionDataset::Load()")));
}

}  // namespace
}  // namespace vfa
