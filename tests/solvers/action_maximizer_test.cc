// Candidate-set and NLopt action maximisers on constructed q with known maxima.
#include <cmath>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "testing/action_values.h"
#include "vfa/solvers/candidate_set_maximizer.h"
#include "vfa/solvers/make_action_maximizer.h"
#include "vfa/solvers/nlopt_action_maximizer.h"

namespace vfa::solvers {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::ThrowsMessage;
using testing::Bump;
using testing::BumpGradient;
using testing::FunctionValue;

Eigen::VectorXd Vec(std::initializer_list<double> values) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (double x : values) v(i++) = x;
  return v;
}

// A Gaussian bump of height 1 and width 0.3 at c = (0.37, 1.61), in the box [-1, 2] x [0, 3];
// c is no grid node of any grid used here. The maximum is q(c) = 1.
FunctionValue BumpValue(bool with_gradient = true) {
  const Eigen::VectorXd c = Vec({0.37, 1.61});
  return FunctionValue(
      Box(Vec({-1, 0}), Vec({2, 3})), [c](const Eigen::VectorXd& a) { return Bump(a, c, 0.3, 1); },
      with_gradient ? FunctionValue::Gradient([c](const Eigen::VectorXd& a) {
        return BumpGradient(a, c, 0.3, 1);
      })
                    : nullptr);
}

// -(a0 - 3)^2 - (a1 - 0.37)^2 on [0, 1]^2: the unconstrained maximum (3, 0.37) is outside, the
// constrained one is (1, 0.37) on the upper bound of a0, with value -4.
FunctionValue BoundValue() {
  return FunctionValue(
      Box(Vec({0, 0}), Vec({1, 1})),
      [](const Eigen::VectorXd& a) {
        return -(a(0) - 3) * (a(0) - 3) - (a(1) - 0.37) * (a(1) - 0.37);
      },
      [](const Eigen::VectorXd& a) { return Vec({-2 * (a(0) - 3), -2 * (a(1) - 0.37)}); });
}

// Two bumps on [0, 1]^2: a wide one (height 0.6, width 0.3) at (0.2, 0.2) that the grid sees
// and a narrow one (height 1, width 0.06) at (0.83, 0.71) that falls between the 6 x 6 grid
// nodes (the nearest node (0.8, 0.8) sees 1 * exp(-0.009 / 0.0072) = 0.29 < 0.6), so the grid and
// local searches from its best nodes end on the wide bump. The global maximum is about 1.
const Eigen::VectorXd kWide = Vec({0.2, 0.2});
const Eigen::VectorXd kNarrow = Vec({0.83, 0.71});
double TwoBumps(const Eigen::VectorXd& a) {
  return Bump(a, kWide, 0.3, 0.6) + Bump(a, kNarrow, 0.06, 1.0);
}
FunctionValue TwoBumpValue() {
  return FunctionValue(Box(Vec({0, 0}), Vec({1, 1})), &TwoBumps, [](const Eigen::VectorXd& a) {
    return Eigen::VectorXd(BumpGradient(a, kWide, 0.3, 0.6) + BumpGradient(a, kNarrow, 0.06, 1.0));
  });
}

// The continuous maximisers and what they promise on smooth unimodal q.
const std::vector<std::string> kNloptLocal = {
    "nlopt:LN_BOBYQA", "nlopt:LN_COBYLA", "nlopt:LN_SBPLX", "nlopt:LN_NELDERMEAD",
    "nlopt:LN_NEWUOA_BOUND", "nlopt:LD_SLSQP", "nlopt:LD_MMA", "nlopt:LD_CCSAQ", "nlopt:LD_LBFGS"};
// DIRECT's accuracy grows with its budget only; 2000 evaluations in 2-D resolve the maximiser
// of a smooth bump to about 1e-4 of the box.
const std::vector<std::string> kNloptGlobal = {"nlopt:GN_DIRECT_L,max_evaluations=2000",
                                               "nlopt:GN_DIRECT,max_evaluations=2000"};

std::vector<std::string> AllContinuous() {
  std::vector<std::string> all = kNloptLocal;
  all.insert(all.end(), kNloptGlobal.begin(), kNloptGlobal.end());
  return all;
}

std::string TestName(const ::testing::TestParamInfo<std::string>& info) {
  std::string name = info.param;
  for (char& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return name;
}

class ContinuousMaximizerTest : public ::testing::TestWithParam<std::string> {};
INSTANTIATE_TEST_SUITE_P(Nlopt, ContinuousMaximizerTest, ::testing::ValuesIn(AllContinuous()),
                         TestName);

TEST_P(ContinuousMaximizerTest, FindsTheBumpMaximum) {
  const FunctionValue q = BumpValue();
  const auto maximizer = MakeActionMaximizer(GetParam());
  const ActionChoice choice = maximizer->Maximize(q);
  ASSERT_TRUE(choice.ok) << choice.message;
  // The stopping rules are xtol_abs 1e-6 of the range (local) or the budget (DIRECT); 1e-3 in
  // the action is far looser than either and far tighter than the grid's 0.3 half-spacing.
  EXPECT_LT((choice.action - Vec({0.37, 1.61})).lpNorm<Eigen::Infinity>(), 1e-3) << choice.message;
  EXPECT_GT(choice.value, 1 - 1e-5) << choice.message;
  EXPECT_TRUE(q.action_bounds().Contains(choice.action));
  EXPECT_EQ(choice.evaluations, q.hook_evaluations()) << "every counted evaluation reached q";
  EXPECT_TRUE(q.all_inside());
  EXPECT_THAT(choice.message, HasSubstr("NLOPT_"));
}

TEST_P(ContinuousMaximizerTest, FindsAMaximumOnTheBound) {
  const FunctionValue q = BoundValue();
  const ActionChoice choice = MakeActionMaximizer(GetParam())->Maximize(q);
  ASSERT_TRUE(choice.ok) << choice.message;
  EXPECT_LE(choice.action(0), 1.0);
  EXPECT_NEAR(choice.action(0), 1.0, 1e-6) << choice.message;
  EXPECT_NEAR(choice.action(1), 0.37, 1e-3) << choice.message;
  EXPECT_NEAR(choice.value, -4.0, 1e-5) << choice.message;
  EXPECT_TRUE(q.all_inside());
}

TEST_P(ContinuousMaximizerTest, IsNeverWorseThanItsCandidateSetAndIsDeterministic) {
  const FunctionValue q = TwoBumpValue();
  const auto maximizer = MakeActionMaximizer(GetParam());
  const ActionChoice first = maximizer->Maximize(q);
  const ActionChoice second = maximizer->Maximize(q);
  const ActionChoice grid = CandidateSetMaximizer().Maximize(q);
  ASSERT_TRUE(first.ok && grid.ok);
  EXPECT_GE(first.value, grid.value);
  EXPECT_EQ(first.action, second.action);
  EXPECT_EQ(first.evaluations, second.evaluations);
}

class GlobalMaximizerTest : public ::testing::TestWithParam<std::string> {};
INSTANTIATE_TEST_SUITE_P(Nlopt, GlobalMaximizerTest, ::testing::ValuesIn(kNloptGlobal), TestName);

TEST_P(GlobalMaximizerTest, FindsTheNarrowPeakTheGridMisses) {
  const FunctionValue q = TwoBumpValue();
  const ActionChoice grid = CandidateSetMaximizer().Maximize(q);
  ASSERT_TRUE(grid.ok);
  EXPECT_LT(grid.value, 0.61) << "the grid should see only the wide bump";
  const ActionChoice local = MakeActionMaximizer("nlopt:LN_BOBYQA")->Maximize(q);
  EXPECT_LT(local.value, 0.61) << "local runs from the grid's best nodes stay on the wide bump";
  const ActionChoice global = MakeActionMaximizer(GetParam())->Maximize(q);
  ASSERT_TRUE(global.ok) << global.message;
  EXPECT_GT(global.value, 0.999) << global.message;
  EXPECT_LT((global.action - kNarrow).lpNorm<Eigen::Infinity>(), 1e-3);
}

TEST(CandidateSetMaximizerTest, GridCountsSplitTheBudgetEvenly) {
  auto counts = [](int d, int count) {
    return CandidateSetMaximizer::GridCounts(
        Box(Eigen::VectorXd::Zero(d), Eigen::VectorXd::Ones(d)), count);
  };
  EXPECT_EQ(counts(1, 40), std::vector<int>({40}));
  EXPECT_EQ(counts(2, 40), std::vector<int>({6, 6}));
  EXPECT_EQ(counts(2, 42), std::vector<int>({7, 6}));
  EXPECT_EQ(counts(3, 40), std::vector<int>({4, 3, 3}));
  EXPECT_EQ(counts(2, 1), std::vector<int>({1, 1}));
  // A fixed dimension gets one point and the free one all of the budget.
  EXPECT_EQ(CandidateSetMaximizer::GridCounts(Box(Vec({0, 2}), Vec({1, 2})), 40),
            std::vector<int>({40, 1}));
}

TEST(CandidateSetMaximizerTest, PicksTheBestNodeOfAHandComputedGrid) {
  // 5 nodes over [0, 1]: 0, 0.25, 0.5, 0.75, 1. The peak at 0.7 is nearest to 0.75.
  FunctionValue q(Box(Vec({0}), Vec({1})),
                  [](const Eigen::VectorXd& a) { return -std::abs(a(0) - 0.7); });
  CandidateSetMaximizer::Options options;
  options.count = 5;
  const CandidateSetMaximizer maximizer(options);
  EXPECT_EQ(maximizer.Candidates(q.action_bounds(), nullptr),
            Eigen::MatrixXd(Vec({0, 0.25, 0.5, 0.75, 1}).transpose()));
  const ActionChoice choice = maximizer.Maximize(q);
  ASSERT_TRUE(choice.ok);
  EXPECT_EQ(choice.action(0), 0.75);
  EXPECT_EQ(choice.value, -std::abs(0.75 - 0.7));
  EXPECT_EQ(choice.evaluations, 5);
  EXPECT_EQ(q.hook_evaluations(), 5);
  EXPECT_EQ(maximizer.name(), "grid-5");
}

TEST(CandidateSetMaximizerTest, GridOfFortyOnTheBumpIsWithinHalfASpacing) {
  const FunctionValue q = BumpValue();
  const ActionChoice choice = CandidateSetMaximizer().Maximize(q);
  ASSERT_TRUE(choice.ok);
  EXPECT_EQ(choice.evaluations, 36);  // 6 x 6 (documented mapping of 40 in 2-D)
  // Spacing 3 / 5 = 0.6 in both dimensions, so the best node is within 0.3 of c per axis.
  EXPECT_LE((choice.action - Vec({0.37, 1.61})).lpNorm<Eigen::Infinity>(), 0.3 + 1e-12);
  EXPECT_GE(choice.value, std::exp(-(0.09 + 0.09) / (2 * 0.09)));
  EXPECT_TRUE(q.action_bounds().Contains(choice.action));
}

TEST(CandidateSetMaximizerTest, GridIncludesTheBoundsAndFindsABoundMaximum) {
  const FunctionValue q = BoundValue();
  const ActionChoice choice = CandidateSetMaximizer().Maximize(q);
  ASSERT_TRUE(choice.ok);
  EXPECT_EQ(choice.action(0), 1.0);
  EXPECT_NEAR(choice.action(1), 0.4, 1e-15);  // nodes 0, 0.2, ..., 1: 0.4 is nearest 0.37
}

TEST(CandidateSetMaximizerTest, GridPlusPreviousAddsThePreviousActionLast) {
  const FunctionValue q = BumpValue();
  CandidateSetMaximizer::Options options;
  options.generator = CandidateSetMaximizer::Generator::kGridPlusPrevious;
  const CandidateSetMaximizer maximizer(options);
  const Eigen::VectorXd previous = Vec({0.36, 1.6});
  const Eigen::MatrixXd with = maximizer.Candidates(q.action_bounds(), &previous);
  const Eigen::MatrixXd without = maximizer.Candidates(q.action_bounds(), nullptr);
  ASSERT_EQ(without.cols(), 36);  // grid of count - 1 = 39 -> 6 x 6
  ASSERT_EQ(with.cols(), 37);
  EXPECT_EQ(Eigen::VectorXd(with.col(36)), previous);
  const ActionChoice choice = maximizer.Maximize(q, &previous);
  ASSERT_TRUE(choice.ok);
  EXPECT_EQ(choice.action, previous);  // previous is better than any grid node here
  EXPECT_EQ(maximizer.name(), "grid+previous-40");
}

TEST(CandidateSetMaximizerTest, RandomDesignIsSeededAndInside) {
  const Box box(Vec({-1, 0}), Vec({2, 3}));
  CandidateSetMaximizer::Options options;
  options.generator = CandidateSetMaximizer::Generator::kRandom;
  options.count = 50;
  const Eigen::MatrixXd a = CandidateSetMaximizer(options).Candidates(box, nullptr);
  const Eigen::MatrixXd b = CandidateSetMaximizer(options).Candidates(box, nullptr);
  options.seed = 2;
  const Eigen::MatrixXd c = CandidateSetMaximizer(options).Candidates(box, nullptr);
  ASSERT_EQ(a.cols(), 50);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  for (Eigen::Index j = 0; j < a.cols(); ++j) EXPECT_TRUE(box.Contains(a.col(j)));
}

TEST(ActionMaximizerTest, UndefinedActionsAreAvoided) {
  // q is undefined (e.g. the successor cannot be computed) for a0 > 0.5; the bump at
  // (0.45, 0.5) sits next to that edge. Every maximiser must return a defined action.
  FunctionValue q(Box(Vec({0, 0}), Vec({1, 1})), [](const Eigen::VectorXd& a) {
    return a(0) > 0.5 ? ActionValue::kUndefined : Bump(a, Vec({0.45, 0.5}), 0.2, 1.0);
  }, [](const Eigen::VectorXd& a) { return BumpGradient(a, Vec({0.45, 0.5}), 0.2, 1.0); });
  std::vector<std::string> names = AllContinuous();
  names.insert(names.end(), {"grid-40", "grid+previous-40", "random-40"});
  for (const std::string& name : names) {
    const ActionChoice choice = MakeActionMaximizer(name)->Maximize(q);
    ASSERT_TRUE(choice.ok) << name << ": " << choice.message;
    EXPECT_TRUE(std::isfinite(choice.value)) << name;
    EXPECT_LE(choice.action(0), 0.5) << name;
    EXPECT_DOUBLE_EQ(choice.value, Bump(choice.action, Vec({0.45, 0.5}), 0.2, 1.0)) << name;
    if (name.rfind("nlopt:", 0) == 0) {
      // The maximum is interior to the defined region: the continuous methods reach it.
      EXPECT_GT(choice.value, 1 - 1e-4) << name << ": " << choice.message;
    }
  }
}

TEST(ActionMaximizerTest, AnEverywhereUndefinedValueIsReportedNotChosen) {
  FunctionValue q(Box(Vec({0}), Vec({1})),
                  [](const Eigen::VectorXd&) { return std::nan(""); });
  for (const std::string name : {"grid-40", "nlopt:LN_BOBYQA", "nlopt:GN_DIRECT_L"}) {
    const ActionChoice choice = MakeActionMaximizer(name)->Maximize(q);
    EXPECT_FALSE(choice.ok) << name;
    EXPECT_THAT(choice.message, HasSubstr("finite")) << name;
    EXPECT_GT(choice.evaluations, 0) << name;
  }
}

TEST(ActionMaximizerTest, ExceptionsFromQComeBackAsMessages) {
  {
    FunctionValue q = BumpValue();
    q.ThrowFrom(1);  // in the candidate batch
    const ActionChoice choice = CandidateSetMaximizer().Maximize(q);
    EXPECT_FALSE(choice.ok);
    EXPECT_THAT(choice.message, HasSubstr("q failed on purpose"));
  }
  for (const std::string name : {"nlopt:LN_BOBYQA", "nlopt:LD_SLSQP", "nlopt:GN_DIRECT_L"}) {
    FunctionValue q = BumpValue();
    q.ThrowFrom(36 + 3);  // inside the NLopt callback, after the 6 x 6 candidates
    const ActionChoice choice = MakeActionMaximizer(name)->Maximize(q);
    EXPECT_FALSE(choice.ok) << name;
    EXPECT_THAT(choice.message, HasSubstr("q failed on purpose")) << name;
    EXPECT_THAT(choice.message, HasSubstr("NLOPT_FORCED_STOP")) << name;
    EXPECT_EQ(choice.evaluations, 39) << name << ": NLopt stopped at the throwing evaluation";
  }
}

TEST(NloptActionMaximizerTest, GradientAlgorithmsNeedAnExactGradientUnlessToldOtherwise) {
  const FunctionValue q = BumpValue(/*with_gradient=*/false);
  EXPECT_THAT([&] { MakeActionMaximizer("nlopt:LD_SLSQP")->Maximize(q); },
              ThrowsMessage<std::invalid_argument>(AllOf(
                  HasSubstr("NloptActionMaximizer::Maximize()"), HasSubstr("LD_SLSQP"))));
  const ActionChoice choice = MakeActionMaximizer("nlopt:LD_SLSQP,gradient=inexact")->Maximize(q);
  ASSERT_TRUE(choice.ok) << choice.message;
  // Central differences with h = 3e-6 are accurate to about h^2 = 1e-11 here, so SLSQP converges
  // as with the exact gradient.
  EXPECT_LT((choice.action - Vec({0.37, 1.61})).lpNorm<Eigen::Infinity>(), 1e-3);
  // A derivative-free algorithm does not care.
  EXPECT_TRUE(MakeActionMaximizer("nlopt:LN_BOBYQA")->Maximize(q).ok);
}

TEST(NloptActionMaximizerTest, ReportsTheBudgetResultCode) {
  const FunctionValue q = BumpValue();
  const ActionChoice choice =
      MakeActionMaximizer("nlopt:LN_BOBYQA,max_evaluations=3,starts=2")->Maximize(q);
  ASSERT_TRUE(choice.ok);
  EXPECT_THAT(choice.message, HasSubstr("2 runs (NLOPT_MAXEVAL_REACHED, NLOPT_MAXEVAL_REACHED)"));
  EXPECT_EQ(choice.evaluations, 36 + 2 * 3);
}

TEST(NloptActionMaximizerTest, HoldsFixedDimensions) {
  // a1 is fixed at 0.25 by its bounds; the bump's best a0 on that line is 0.6.
  FunctionValue q(Box(Vec({0, 0.25}), Vec({1, 0.25})),
                  [](const Eigen::VectorXd& a) { return Bump(a, Vec({0.6, 0.9}), 0.3, 1.0); });
  const ActionChoice choice = MakeActionMaximizer("nlopt:LN_BOBYQA")->Maximize(q);
  ASSERT_TRUE(choice.ok) << choice.message;
  EXPECT_EQ(choice.action(1), 0.25);
  EXPECT_NEAR(choice.action(0), 0.6, 1e-4);
}

TEST(NloptActionMaximizerTest, PolishTakesDirectOntoABoundMaximum) {
  // DIRECT samples cell centres only: without the polish it stays short of a0 = 1.
  const FunctionValue q = BoundValue();
  const ActionChoice raw = MakeActionMaximizer("nlopt:GN_DIRECT_L,polish=none")->Maximize(q);
  const ActionChoice polished = MakeActionMaximizer("nlopt:GN_DIRECT_L")->Maximize(q);
  ASSERT_TRUE(raw.ok && polished.ok);
  EXPECT_LT(raw.action(0), 1.0);
  EXPECT_THAT(raw.message, Not(HasSubstr("polish")));
  EXPECT_THAT(polished.message, HasSubstr("polish LN_BOBYQA (NLOPT_"));
  EXPECT_GT(polished.value, raw.value);
  EXPECT_NEAR(polished.action(0), 1.0, 1e-6);
  // A gradient-based polish needs the gradient like any LD_ algorithm.
  const FunctionValue no_gradient = BumpValue(/*with_gradient=*/false);
  EXPECT_THAT([&] { MakeActionMaximizer("nlopt:GN_DIRECT_L,polish=LD_SLSQP")->Maximize(no_gradient); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("polish LD_SLSQP")));
  EXPECT_THAT([] { MakeActionMaximizer("nlopt:GN_DIRECT_L,polish=GN_DIRECT"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("polish")));
}

TEST(NloptActionMaximizerTest, ConcurrentDecisionsEqualSerialOnes) {
  // Maximize is const and thread-safe, including the stochastic algorithms that share NLopt's
  // process-wide generator (run under a lock, reseeded each run).
  const std::vector<std::string> names = {"nlopt:GN_CRS2_LM", "nlopt:GN_ISRES", "nlopt:LN_PRAXIS",
                                          "nlopt:LN_BOBYQA", "grid-40"};
  for (const std::string& name : names) {
    const auto maximizer = MakeActionMaximizer(name);
    const FunctionValue serial_q = TwoBumpValue();
    const ActionChoice serial = maximizer->Maximize(serial_q);
    std::vector<ActionChoice> results(4);
    std::vector<FunctionValue> qs(4, TwoBumpValue());  // FunctionValue counts: one per thread
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t) {
      threads.emplace_back([&, t] { results[t] = maximizer->Maximize(qs[t]); });
    }
    for (std::thread& thread : threads) thread.join();
    for (const ActionChoice& result : results) {
      ASSERT_TRUE(result.ok) << name;
      EXPECT_EQ(result.action, serial.action) << name;
      EXPECT_EQ(result.evaluations, serial.evaluations) << name;
    }
  }
}

TEST(NloptActionMaximizerTest, PreviousActionMustBeAdmissible) {
  const FunctionValue q = BumpValue();
  const Eigen::VectorXd outside = Vec({5, 0});
  EXPECT_THAT([&] { NloptActionMaximizer().Maximize(q, &outside); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("Maximize(): previous action")));
}

TEST(ActionMaximizerOptionsTest, BadOptionsThrowNamingTheMethod) {
  CandidateSetMaximizer::Options candidates;
  candidates.count = 0;
  EXPECT_THAT([&] { CandidateSetMaximizer{candidates}; },
              ThrowsMessage<std::invalid_argument>(HasSubstr("CandidateSetMaximizer")));
  NloptActionMaximizer::Options nlopt;
  nlopt.algorithm = "LN_FOO";
  EXPECT_THAT([&] { NloptActionMaximizer{nlopt}; },
              ThrowsMessage<std::invalid_argument>(AllOf(
                  HasSubstr("NloptActionMaximizer::NloptActionMaximizer()"), HasSubstr("LN_FOO"),
                  HasSubstr("LN_BOBYQA"))));
  nlopt = {};
  nlopt.num_starts = 0;
  EXPECT_THROW(NloptActionMaximizer{nlopt}, std::invalid_argument);
  nlopt = {};
  nlopt.xtol_rel = -1;
  EXPECT_THROW(NloptActionMaximizer{nlopt}, std::invalid_argument);
  nlopt = {};
  nlopt.algorithm = "GN_MLSL";  // needs a local optimiser: not offered
  EXPECT_THROW(NloptActionMaximizer{nlopt}, std::invalid_argument);
}

TEST(MakeActionMaximizerTest, ParsesTheDocumentedNames) {
  EXPECT_EQ(MakeActionMaximizer("candidates-40")->name(), "grid-40");
  EXPECT_EQ(MakeActionMaximizer("candidates")->name(), "grid-40");
  EXPECT_EQ(MakeActionMaximizer("grid+previous-40")->name(), "grid+previous-40");
  EXPECT_EQ(MakeActionMaximizer("random-64,seed=3")->name(), "random-64");
  EXPECT_EQ(MakeActionMaximizer("nlopt:LN_BOBYQA")->name(), "nlopt:LN_BOBYQA");
  EXPECT_EQ(MakeActionMaximizer("nlopt:NLOPT_LN_COBYLA")->name(), "nlopt:LN_COBYLA");
  const auto built = MakeActionMaximizer(
      "nlopt:LD_MMA,starts=2,candidates=random-16,xtol_rel=1e-3,xtol_abs=1e-5,ftol_rel=0,"
      "max_evaluations=50,gradient=inexact,seed=9");
  const auto* nlopt = dynamic_cast<const NloptActionMaximizer*>(built.get());
  ASSERT_NE(nlopt, nullptr);
  EXPECT_EQ(nlopt->options().num_starts, 2);
  EXPECT_EQ(nlopt->options().candidates.count, 16);
  EXPECT_EQ(nlopt->options().candidates.generator, CandidateSetMaximizer::Generator::kRandom);
  EXPECT_EQ(nlopt->options().xtol_rel, 1e-3);
  EXPECT_EQ(nlopt->options().xtol_abs, 1e-5);
  EXPECT_EQ(nlopt->options().ftol_rel, 0.0);
  EXPECT_EQ(nlopt->options().max_evaluations, 50);
  EXPECT_EQ(nlopt->options().gradient_fallback, NloptActionMaximizer::GradientFallback::kInexact);
  EXPECT_EQ(nlopt->options().seed, 9u);
  EXPECT_TRUE(nlopt->needs_gradient());
}

TEST(MakeActionMaximizerTest, BadNamesThrowNamingTheFactory) {
  for (const std::string bad :
       {"", "foo-40", "grid-abc", "grid-0", "grid-40x", "nlopt:LN_FOO", "nlopt:LN_BOBYQA,bogus=1",
        "nlopt:LN_BOBYQA,starts", "nlopt:LN_BOBYQA,starts=0", "nlopt:LN_BOBYQA,gradient=maybe",
        "grid-40,seed=-1", "grid-40,count=3"}) {
    EXPECT_THAT([&] { MakeActionMaximizer(bad); },
                ThrowsMessage<std::invalid_argument>(HasSubstr("MakeActionMaximizer()")))
        << "'" << bad << "'";
  }
  EXPECT_THAT([] { CandidateGeneratorFromString("lattice"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("grid+previous")));
}

}  // namespace
}  // namespace vfa::solvers
