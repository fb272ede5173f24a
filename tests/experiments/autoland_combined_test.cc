// Combined exploration's fill (docs/autoland.md, exploration=combined): the greedy episodes start
// where the value function's neurons are thin (combined_starts=thin) and add patterns only where
// it is thin (combined_fill), the pieces against densities computed by hand and end to end.

#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "autoland/autoland.h"
#include "autoland/autoland_draws.h"
#include "autoland/autoland_exploration.h"
#include "autoland_reduced_defaults.h"
#include "vfa/rbf_network.h"

namespace vfa::experiments {
namespace {

// Neurons at 0 and 0.1 and one at 1 (width 0.2, 1-D): the density at x is the sum of their
// Gaussians, whatever the weights.
RbfNetwork ThreeNeurons() {
  RbfNetwork network(1);
  for (double c : {0.0, 0.1, 1.0}) {
    network.AddNeuron(Eigen::VectorXd::Constant(1, c), Eigen::VectorXd::Constant(1, 0.2), 0.7, 0.0);
  }
  return network;
}

double HandDensity(double x) {
  double d = 0.0;
  for (double c : {0.0, 0.1, 1.0}) d += std::exp(-(x - c) * (x - c) / (2 * 0.2 * 0.2));
  return d;
}

// 1-D patterns at `at` with those steps, V = 0.9^steps below failed_level and 0 from it (a
// failed episode's states), trajectories numbered from `first_trajectory`.
LabelledPatterns PatternsAt(const std::vector<double>& at, const std::vector<int>& steps,
                            int failed_level, int first_trajectory) {
  const int n = static_cast<int>(at.size());
  LabelledPatterns p;
  p.Resize(1, n);
  for (int j = 0; j < n; ++j) {
    p.states(0, j) = at[j];
    p.values(j) = steps[j] < failed_level ? std::pow(0.9, steps[j]) : 0.0;
    p.steps(j) = steps[j];
    p.trajectory(j) = first_trajectory + j;
  }
  return p;
}

// `kept` is the patterns `expected` of `p`, in that order, every field equal.
void ExpectSubset(const LabelledPatterns& kept, const LabelledPatterns& p,
                  const std::vector<int>& expected) {
  ASSERT_EQ(kept.size(), static_cast<int>(expected.size()));
  for (int i = 0; i < kept.size(); ++i) {
    const int j = expected[i];
    EXPECT_EQ(kept.states(0, i), p.states(0, j));
    EXPECT_EQ(kept.values(i), p.values(j));
    EXPECT_EQ(kept.steps(i), p.steps(j));
    EXPECT_EQ(kept.trajectory(i), p.trajectory(j));
  }
}

TEST(AutolandCombinedTest, LeastDensePointsOrdersByTheNeuronsDensity) {
  const RbfNetwork network = ThreeNeurons();
  Eigen::MatrixXd points(1, 5);
  points << 0.05, 0.6, 1.0, 2.0, 0.6;  // Two equal densities (0.6) keep index order.
  ASSERT_LT(HandDensity(2.0), HandDensity(0.6));
  ASSERT_LT(HandDensity(0.6), HandDensity(1.0));
  ASSERT_LT(HandDensity(1.0), HandDensity(0.05));
  EXPECT_EQ(LeastDensePoints(network, points, 5), (std::vector<int>{3, 1, 4, 2, 0}));
  EXPECT_EQ(LeastDensePoints(network, points, 2), (std::vector<int>{3, 1}));
  EXPECT_TRUE(LeastDensePoints(network, points, 0).empty());
  EXPECT_THROW(LeastDensePoints(network, points, 6), std::invalid_argument);
  EXPECT_THROW(LeastDensePoints(network, points, -1), std::invalid_argument);
}

TEST(AutolandCombinedTest, PatternsWhereThinKeepsTheStatesBelowTheFill) {
  const RbfNetwork network = ThreeNeurons();
  const std::vector<double> at = {0.05, 0.5, 1.0, 3.0, 0.3};
  const int n = static_cast<int>(at.size());
  const LabelledPatterns p = PatternsAt(at, {0, 1, 2, 3, 4}, n, 10);
  const double fill = 0.9;
  std::vector<int> expected;
  for (int j = 0; j < n; ++j) {
    if (HandDensity(at[j]) < fill) expected.push_back(j);
  }
  ASSERT_EQ(expected.size(), 2u);  // 0.5 and 3.0: the case must keep some and drop some.
  ExpectSubset(PatternsWhereThin(p, network, fill), p, expected);
  EXPECT_EQ(PatternsWhereThin(p, network, 1e300).size(), n);
  EXPECT_EQ(PatternsWhereThin(LabelledPatterns(), network, fill).size(), 0);
  EXPECT_THROW(PatternsWhereThin(p, network, 0.0), std::invalid_argument);
  EXPECT_THROW(SubsetPatterns(p, {0, n}), std::invalid_argument);
  EXPECT_EQ(SubsetPatterns(p, {4, 0}).trajectory, Eigen::Vector2i(14, 10));
}

TEST(AutolandCombinedTest, TheFillOnlyFiltersAndThinStartsFly) {
  AutolandConfig c = NoiselessDraws(ReducedDefaults(1200, 2));  // one training, filled
  c.combined_epsilon = 0.0;
  c.combined_episodes = 6;
  c.combined_starts = "uniform";
  c.combined_fill = 0.0;  // Every landed state: the run the fill is compared with.
  const std::string dir = AutolandTestDir("combined_fill");
  const nlohmann::json plain = RunAutoland(c, dir, "");
  // A fill no density reaches keeps every labelled state: the same run, bit for bit.
  c.combined_fill = 1e300;
  const nlohmann::json everything = RunAutoland(c, dir, "");
  const nlohmann::json& round = plain["combined_exploration"]["rounds"][0];
  ASSERT_GT(round["labelled"].get<int>(), 0) << "no greedy episode landed: the case tests nothing";
  EXPECT_EQ(round["new_patterns"], round["labelled"]);
  EXPECT_EQ(everything["combined_exploration"]["rounds"], plain["combined_exploration"]["rounds"]);
  EXPECT_EQ(everything["successes"], plain["successes"]);
  EXPECT_EQ(everything["outcomes"], plain["outcomes"]);
  // A fill of one neuron's worth drops the states on the backward tubes.
  c.combined_fill = 1.0;
  const nlohmann::json filled = RunAutoland(c, dir, "");
  const nlohmann::json& kept = filled["combined_exploration"]["rounds"][0];
  EXPECT_EQ(kept["labelled"], round["labelled"]);
  EXPECT_LT(kept["new_patterns"].get<int>(), kept["labelled"].get<int>());
  EXPECT_EQ(filled["combined_exploration"]["patterns"].get<int>(),
            filled["backward_exploration"]["patterns"].get<int>() + kept["new_patterns"].get<int>());
  // Thin starts: other episodes from the same training stream.
  c.combined_fill = 0.0;
  c.combined_starts = "thin";
  const nlohmann::json thin = RunAutoland(c, dir, "");
  EXPECT_EQ(thin["combined_exploration"]["starts"], "thin");
  EXPECT_EQ(thin["combined_exploration"]["rounds"][0]["episodes"].get<int>(), 6);
  EXPECT_NE(thin["combined_exploration"]["rounds"][0]["labelled"], round["labelled"]);
  std::filesystem::remove_all(dir);
}

TEST(AutolandCombinedTest, CombinedRoundsRunInsideDrawsWithAndWithoutNoise) {
  // draw_noise=both trains every draw seed once without backward noise and once with it; each
  // draw's combined round flies with that draw's own settings.
  AutolandConfig c = ReducedDefaults(300, 2);
  c.exploration = "combined";
  c.combined_rounds = 1;
  c.combined_episodes = 3;
  c.draws = 2;
  c.draw_runs = 4;
  c.backward_noise = "0.001,0.001,0.1,1,3";
  c.draw_noise = "both";
  c.combined_draws = "each";
  const std::string dir = AutolandTestDir("combined_draw_noise");
  const nlohmann::json r = RunAutoland(c, dir, "");
  const nlohmann::json& draws = r["draw_selection"]["draws"];
  ASSERT_EQ(draws.size(), 4u);
  EXPECT_EQ(draws[0]["backward_noise"], "");
  EXPECT_EQ(draws[2]["backward_noise"], c.backward_noise);
  EXPECT_EQ(r["combined_exploration"]["rounds"][0]["episodes"].get<int>(), 3);
  std::filesystem::remove_all(dir);
}

TEST(AutolandCombinedTest, CombinedDrawsKeptFillsOnlyTheDrawTheJudgeKeepsBeforeAnyFill) {
  // As TheFillOnlyFiltersAndThinStartsFly's unfiltered run, whose round lands greedy episodes,
  // with the default draw_noise=both's four candidates.
  AutolandConfig c = ReducedDefaults(1200, 2);
  c.combined_episodes = 6;
  c.combined_starts = "uniform";
  c.combined_fill = 0.0;
  c.draws = 2;
  c.draw_runs = 6;
  c.combined_draws = "kept";
  const std::string dir = AutolandTestDir("combined_draws_kept");
  const nlohmann::json kept = RunAutoland(c, dir, "");
  const nlohmann::json& selection = kept["draw_selection"];
  ASSERT_EQ(selection["draws"].size(), 4u) << selection.dump();
  const int chosen = selection["chosen"].get<int>();
  ASSERT_EQ(kept["combined_exploration"]["rounds"].size(), 1u);
  // The judge saw the draws unfilled: with every draw filled first it judges other models.
  AutolandConfig each = c;
  each.combined_draws = "each";
  const std::string dir_each = AutolandTestDir("combined_draws_each");
  const nlohmann::json filled_first = RunAutoland(each, dir_each, "");
  const nlohmann::json& judged_filled = filled_first["draw_selection"]["draws"];
  // Judged unfilled: the kept draw's backward patterns; judged filled: those and the round's.
  EXPECT_EQ(selection["draws"][chosen]["patterns"], kept["backward_exploration"]["patterns"]);
  const int chosen_each = filled_first["draw_selection"]["chosen"].get<int>();
  EXPECT_EQ(judged_filled[chosen_each]["patterns"],
            filled_first["combined_exploration"]["patterns"]);
  ASSERT_GT(filled_first["combined_exploration"]["rounds"][0]["new_patterns"].get<int>(), 0)
      << "the round added nothing: the case tests nothing";
  EXPECT_NE(judged_filled, selection["draws"]);
  // The result is the kept draw's seed and noise trained alone with its fill.
  AutolandConfig alone = c;
  alone.draws = 1;
  alone.seed = selection["draws"][chosen]["seed"].get<std::uint64_t>();
  alone.draw_noise = "all";
  alone.backward_noise = selection["draws"][chosen]["backward_noise"].get<std::string>();
  const std::string dir_alone = AutolandTestDir("combined_draws_alone");
  const nlohmann::json single = RunAutoland(alone, dir_alone, "");
  EXPECT_EQ(single["combined_exploration"], kept["combined_exploration"]);
  EXPECT_EQ(RbfNetwork::Load(dir_alone + "/value_function.txt").parameters(),
            RbfNetwork::Load(dir + "/value_function.txt").parameters());
  EXPECT_EQ(single["outcomes"], kept["outcomes"]);
  // And with one draw, kept and each are the same training.
  alone.combined_draws = "each";
  const nlohmann::json single_each = RunAutoland(alone, dir_each, "");
  EXPECT_EQ(single_each["combined_exploration"], single["combined_exploration"]);
  EXPECT_EQ(RbfNetwork::Load(dir_each + "/value_function.txt").parameters(),
            RbfNetwork::Load(dir_alone + "/value_function.txt").parameters());
  for (const std::string& d : {dir, dir_each, dir_alone}) std::filesystem::remove_all(d);
}

TEST(AutolandCombinedTest, CombinedDrawsKeptUnderDrawCombineMaxFillsEveryDraw) {
  // Under draw_combine=max every draw is kept, so kept fills each draw as each does: the same
  // networks, draw for draw, from a round that adds patterns.
  AutolandConfig c = NoiselessDraws(ReducedDefaults(1200, 2));
  c.combined_episodes = 6;
  c.combined_starts = "uniform";
  c.combined_fill = 0.0;
  c.draws = 2;
  c.draw_combine = "max";
  c.combined_draws = "kept";
  const std::string dir = AutolandTestDir("combined_draws_kept_max");
  const nlohmann::json kept = RunAutoland(c, dir, "");
  ASSERT_TRUE(kept.contains("combined_exploration") && kept["combined_exploration"].is_object())
      << "no draw was filled";
  ASSERT_GT(kept["combined_exploration"]["rounds"][0]["new_patterns"].get<int>(), 0)
      << "the round added nothing: the case tests nothing";
  c.combined_draws = "each";
  const std::string dir_each = AutolandTestDir("combined_draws_each_max");
  const nlohmann::json each = RunAutoland(c, dir_each, "");
  EXPECT_EQ(kept["draw_selection"]["draws"], each["draw_selection"]["draws"]);
  for (int k = 0; k < 2; ++k) {
    EXPECT_EQ(RbfNetwork::Load(dir + "/" + DrawValueFunctionFile(k)).parameters(),
              RbfNetwork::Load(dir_each + "/" + DrawValueFunctionFile(k)).parameters())
        << "draw " << k;
  }
  EXPECT_EQ(kept["outcomes"], each["outcomes"]);
  for (const std::string& d : {dir, dir_each}) std::filesystem::remove_all(d);
}

TEST(AutolandCombinedTest, BadFillKeysAreRefusedByName) {
  std::string error;
  AutolandConfig c;
  c.combined_starts = "sparse";
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("combined_starts is 'sparse'"), std::string::npos) << error;
  c = AutolandConfig();
  c.combined_start_pool = 0;
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("combined_start_pool is 0"), std::string::npos) << error;
  c = AutolandConfig();
  c.combined_fill = -1.0;
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("combined_fill is -1"), std::string::npos) << error;
  c.combined_fill = std::nan("");
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("combined_fill"), std::string::npos) << error;
  c.combined_fill = 2.0;
  EXPECT_TRUE(c.IsValid(&error)) << error;
  c = AutolandConfig();
  c.combined_zeros_near_fill = -0.5;
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("combined_zeros_near_fill is -0.5"), std::string::npos) << error;
  c.combined_zeros_near_fill = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("combined_zeros_near_fill is inf"), std::string::npos) << error;
  c.combined_zeros_near_fill = 0.5;  // The default label, landed, has no failed states.
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("combined_zeros_near_fill needs combined_label=visited"),
            std::string::npos)
      << error;
  c.combined_label = "visited";
  EXPECT_TRUE(c.IsValid(&error)) << error;
  c = AutolandConfig();
  c.combined_draws = "all";
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("combined_draws is 'all', expected each or kept"), std::string::npos)
      << error;
  // kept, the default, holds beside every exploration and draw_combine: without the fill it
  // changes nothing, and under draw_combine=max every draw is kept and filled.
  c.combined_draws = "kept";
  EXPECT_TRUE(c.IsValid(&error)) << error;
  c.exploration = "backward";
  EXPECT_TRUE(c.IsValid(&error)) << error;
  c.exploration = "combined";
  c.draw_combine = "max";
  c.draw_noise = "all";
  EXPECT_TRUE(c.IsValid(&error)) << error;
}

TEST(AutolandCombinedTest, FailedStatesNearKeepsZerosOnlyWhereTheLandedNeuronsAreDense) {
  const RbfNetwork network = ThreeNeurons();
  // Steps 0-2 are landed states, 5 and more failed ones (failed_level 5).
  const LabelledPatterns p =
      PatternsAt({3.0, 0.05, 0.5, 3.0, 0.05, 0.5, 2.0}, {0, 1, 2, 5, 6, 7, 8}, 5, 20);
  const int n = p.size();
  const double near = 0.2;
  // By hand: the failed states at 0.05 (about 1.9) and 0.5 (about 0.22) are dense enough; 3.0
  // and 2.0 (below 1e-5) are not. Landed states stay wherever they are, 3.0 included.
  ASSERT_GE(HandDensity(0.5), near);
  ASSERT_LT(HandDensity(2.0), near);
  ExpectSubset(FailedStatesNear(p, 5, network, near), p, {0, 1, 2, 4, 5});
  // Above every density: only the landed states; no neurons: the same.
  EXPECT_EQ(FailedStatesNear(p, 5, network, 10.0).size(), 3);
  EXPECT_EQ(FailedStatesNear(p, 5, RbfNetwork(1), near).size(), 3);
  // A failed level above every step: nothing is a failed state.
  EXPECT_EQ(FailedStatesNear(p, 9, network, 10.0).size(), n);
  EXPECT_THROW(FailedStatesNear(p, 5, network, 0.0), std::invalid_argument);
  EXPECT_THROW(FailedStatesNear(p, -1, network, near), std::invalid_argument);
}

TEST(AutolandCombinedTest, ZerosNearTheFillAreASubsetOfTheVisitedZeros) {
  // combined_label=visited end to end, with every failed state, with those near the landed
  // states' neurons, and with none (a density no state reaches).
  AutolandConfig c = NoiselessDraws(ReducedDefaults(1200, 2));  // one training, filled
  c.exploration = "combined";
  c.combined_label = "visited";
  c.combined_episodes = 6;
  c.combined_starts = "uniform";
  c.combined_fill = 0.0;
  const std::string dir = AutolandTestDir("combined_zeros_near_fill");
  const nlohmann::json all = RunAutoland(c, dir, "")["combined_exploration"]["rounds"][0];
  c.combined_zeros_near_fill = 0.5;
  const nlohmann::json near = RunAutoland(c, dir, "")["combined_exploration"]["rounds"][0];
  c.combined_zeros_near_fill = 1e300;
  const nlohmann::json none = RunAutoland(c, dir, "")["combined_exploration"]["rounds"][0];
  ASSERT_GT(all["landed"].get<int>(), 0) << "no greedy episode landed: the case tests nothing";
  ASSERT_LT(all["landed"].get<int>(), 6) << "every greedy episode landed: no zeros to filter";
  const int zeros = all["zero_patterns"].get<int>(), kept = near["zero_patterns"].get<int>();
  EXPECT_EQ(all["new_patterns"], all["labelled"]);  // No fill: every labelled state.
  EXPECT_GT(zeros, 0);
  EXPECT_LT(kept, zeros);  // The case must drop some failed states and keep some.
  EXPECT_GT(kept, 0);
  EXPECT_EQ(none["zero_patterns"].get<int>(), 0);
  // The same episodes: only the failed states differ.
  EXPECT_EQ(near["labelled"], all["labelled"]);
  EXPECT_EQ(near["new_patterns"].get<int>(), all["new_patterns"].get<int>() - (zeros - kept));
  EXPECT_EQ(none["new_patterns"].get<int>(), all["new_patterns"].get<int>() - zeros);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace vfa::experiments
