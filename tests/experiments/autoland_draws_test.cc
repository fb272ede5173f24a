// Option `draws` of vfa autoland (experiments/autoland/autoland_draws.h): the judge that keeps
// one of several training draws, the draws' recipes (draw_inverse, draw_noise), draw_combine=max,
// extra draws, the draws' seeds and the margin score.

#include "autoland/autoland_draws.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "autoland/autoland.h"
#include "autoland/autoland_evaluation.h"
#include "autoland/autoland_projections.h"
#include "autoland_reduced_defaults.h"
#include "vfa/dynamics/aircraft_model.h"
#include "vfa/rbf_network.h"

namespace vfa::experiments {
namespace {

TEST(AutolandDrawsTest, TheJudgesPlantIsTheMethodsPPlusUnlessTheSimulatorIsAsked) {
  AutolandConfig config;
  config.projection = "true";
  const AutolandProjections p = MakeProjections(config, "", "");
  EXPECT_EQ(FlightPlant("learned", config, p), p.forward);
  const std::shared_ptr<const Dynamics> simulator = FlightPlant("simulator", config, p);
  EXPECT_NE(simulator, p.forward);  // A simulator of its own, not the method's model.
  EXPECT_EQ(FlightPlantName("simulator", config), "simulator");
  EXPECT_EQ(FlightPlantName("learned", config), "true P+");
  config.projection = "learned";
  EXPECT_EQ(FlightPlantName("learned", config), "learned P+");
  EXPECT_EQ(FlightPlantName("simulator", config), "simulator");
}

TEST(AutolandDrawsTest, DrawsKeepTheFirstDrawThatLandsMostTrainingStarts) {
  // The default pipeline (one neuron per pattern, value iteration) with noiseless draws on the
  // true projections and 600 backward trajectories in 3 islands: few landings, but not the same
  // for every draw.
  // Measured: 0, 0 and 1 of 20 training starts landed, so draw 2 is chosen.
  AutolandConfig config = NoiselessDraws(ReducedDefaults(600, 6));
  config.draws = 3;
  config.draw_runs = 20;
  const std::string dir = AutolandTestDir("draws");
  const nlohmann::json r = RunAutoland(config, dir, "");
  const nlohmann::json& selection = r["draw_selection"];
  ASSERT_EQ(selection["draws"].size(), 3u) << selection.dump();
  EXPECT_EQ(selection["plant"], "learned");
  int best = 0;
  for (int k = 0; k < 3; ++k) {
    const nlohmann::json& draw = selection["draws"][k];
    EXPECT_EQ(draw["seed"].get<std::uint64_t>(), DrawSeed(config.seed, k)) << k;
    int total = 0;
    for (const auto& [name, count] : draw["outcomes"].items()) total += count.get<int>();
    EXPECT_EQ(total, 20) << k;
    EXPECT_EQ(draw["score"], draw["landed"]) << k;  // draw_score=landings
    if (draw["landed"].get<int>() > selection["draws"][best]["landed"].get<int>()) best = k;
    // Each draw's judging flights are written out, one row per training start, and its
    // landings there are the ones it was judged by (outcome code 1 = landed).
    std::ifstream flights(dir + "/" + DrawFlightsFile(k));
    ASSERT_TRUE(flights.good()) << DrawFlightsFile(k);
    std::string line;
    std::getline(flights, line);
    EXPECT_THAT(line, testing::StartsWith("run,start_d_x_km,"));
    int rows = 0, landed = 0;
    while (std::getline(flights, line)) {
      ++rows;
      std::stringstream fields(line);
      std::string field;
      for (int column = 0; column <= 6; ++column) std::getline(fields, field, ',');
      landed += std::stoi(field) == 1 ? 1 : 0;  // column 6: the outcome code
    }
    EXPECT_EQ(rows, 20) << k;
    EXPECT_EQ(landed, draw["landed"].get<int>()) << k;
  }
  ASSERT_EQ(selection["chosen"].get<int>(), best);
  const std::vector<std::string> files = AutolandOutputFiles(config, r, false);
  EXPECT_THAT(files, testing::IsSupersetOf({DrawFlightsFile(0), DrawFlightsFile(1),
                                            DrawFlightsFile(2)}));
  EXPECT_THAT(files, testing::Not(testing::Contains(DrawValueFunctionFile(1))));
  for (const std::string& file : files) {
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + file)) << file;
  }
  // The judging flights' wall time is a stage time; draw_selection holds only what the seed fixes.
  EXPECT_GT(r["seconds"]["draw_selection"].get<double>(), 0.0);
  EXPECT_EQ(selection["score"], "landings");
  EXPECT_EQ(selection.size(), 5u) << selection.dump();
  // The chosen draw is the training of its seed alone: same patterns, same value function, same
  // evaluation; and one draw flies nothing.
  AutolandConfig alone = config;
  alone.draws = 1;
  alone.seed = selection["draws"][best]["seed"].get<std::uint64_t>();
  const std::string dir2 = AutolandTestDir("draw_alone");
  const nlohmann::json single = RunAutoland(alone, dir2, "");
  EXPECT_FALSE(single.contains("draw_selection"));
  EXPECT_EQ(single["backward_exploration"], r["backward_exploration"]);
  EXPECT_EQ(RbfNetwork::Load(dir2 + "/value_function.txt").parameters(),
            RbfNetwork::Load(dir + "/value_function.txt").parameters());
  EXPECT_EQ(single["outcomes"], r["outcomes"]);
  std::filesystem::remove_all(dir);
  std::filesystem::remove_all(dir2);
}

TEST(AutolandDrawsTest, ExtraDrawsAndDoubtTrainOnlyWhenTheBestDrawScoresBelowTheShare) {
  // 2000 backward trajectories on the true projections. Measured: draws 0, 1 and 2 land 10, 3
  // and 11 of 20 training starts. The same two regular draws decide whether draw_noise=doubt
  // trains its noisy candidates.
  AutolandConfig config = NoiselessDraws(ReducedDefaults(2000, 6));
  config.draws = 2;
  config.draw_runs = 20;
  config.extra_draws = 1;
  config.extra_draws_below = 0.95;  // 19 of 20: the better of draws 0 and 1 lands fewer
  const std::string dir = AutolandTestDir("extra_draws");
  const nlohmann::json r = RunAutoland(config, dir, "");
  AutolandConfig enough = config;
  enough.extra_draws_below = 0.5;  // 10 of 20: draw 0 reaches it, so no extra draw
  const nlohmann::json e = RunAutoland(enough, AutolandTestDir("extra_draws_enough"), "");
  const nlohmann::json& selection = r["draw_selection"];
  ASSERT_EQ(selection["draws"].size(), 3u) << selection.dump();
  ASSERT_EQ(e["draw_selection"]["draws"].size(), 2u) << e["draw_selection"].dump();
  EXPECT_EQ(selection["extra_draws"], 1);
  EXPECT_EQ(e["draw_selection"]["extra_draws"], 0);
  EXPECT_EQ(selection["draws"][2]["seed"].get<std::uint64_t>(), DrawSeed(config.seed, 2));
  for (int k = 0; k < 2; ++k) EXPECT_EQ(selection["draws"][k], e["draw_selection"]["draws"][k]);
  // The extra draw lands most, so it is kept; without it draw 0 is.
  const int extra = selection["draws"][2]["landed"].get<int>();
  const int regular = std::max(selection["draws"][0]["landed"].get<int>(),
                               selection["draws"][1]["landed"].get<int>());
  ASSERT_LT(regular, 19);
  ASSERT_GE(regular, 10);
  ASSERT_GT(extra, regular);
  EXPECT_EQ(selection["chosen"], 2);
  EXPECT_EQ(e["draw_selection"]["chosen"], 0);
  const std::vector<std::string> files = AutolandOutputFiles(config, r, false);
  EXPECT_THAT(files, testing::Contains(DrawFlightsFile(2)));
  for (const std::string& file : files) {
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + file)) << file;
  }
  std::filesystem::remove_all(dir);
  std::filesystem::remove_all(AutolandTestDir("extra_draws_enough"));

  // draw_noise=doubt: where the judge doubts (10 < 19 of 20), the two seeds again with noise,
  // which are draw_noise=both's candidates; where it does not (10 is not below 10), exactly the
  // noiseless run, so a trusted run costs nothing more.
  const std::string level = "0.001,0.001,0.1,1,3";
  AutolandConfig doubt = config;
  doubt.extra_draws = 0;
  doubt.backward_noise = level;
  doubt.draw_noise = "doubt";
  const nlohmann::json d = RunAutoland(doubt, AutolandTestDir("draw_noise_doubt"), "");
  AutolandConfig trusted = doubt;
  trusted.extra_draws_below = 0.5;
  const nlohmann::json t = RunAutoland(trusted, AutolandTestDir("draw_noise_trusted"), "");
  const nlohmann::json& doubted = d["draw_selection"];
  ASSERT_EQ(doubted["draws"].size(), 4u) << doubted.dump();
  EXPECT_EQ(doubted["extra_draws"], 2);
  int best = 0;
  for (int k = 0; k < 4; ++k) {
    const nlohmann::json& draw = doubted["draws"][k];
    EXPECT_EQ(draw["seed"].get<std::uint64_t>(), DrawSeed(config.seed, k % 2)) << k;
    EXPECT_EQ(draw["backward_noise"], k < 2 ? "" : level) << k;
    if (k < 2) {
      EXPECT_EQ(draw, selection["draws"][k]) << k;
    }
    if (draw["score"].get<int>() > doubted["draws"][best]["score"].get<int>()) best = k;
  }
  EXPECT_NE(doubted["draws"][2]["patterns"], doubted["draws"][0]["patterns"]);
  EXPECT_EQ(doubted["chosen"], best);  // the first of the best
  const nlohmann::json& kept = t["draw_selection"];
  EXPECT_EQ(kept["extra_draws"], 0);
  EXPECT_EQ(kept["draws"], e["draw_selection"]["draws"]);
  EXPECT_EQ(kept["chosen"], 0);
  EXPECT_EQ(t["outcomes"], e["outcomes"]);
  std::filesystem::remove_all(AutolandTestDir("draw_noise_doubt"));
  std::filesystem::remove_all(AutolandTestDir("draw_noise_trusted"));
}

TEST(AutolandDrawsTest, DrawInverseBothJudgesEachSeedWithTheLearnedAndTheRefinedInverse) {
  // draw_inverse=both with one draw seed: two candidates, the learned P- first. On the true
  // projections the refined inverse is the true one again (it already round-trips), so both
  // candidates are the same training and the tie keeps the first.
  AutolandConfig config = NoiselessDraws(ReducedDefaults(300, 4));
  config.draw_inverse = "both";
  config.draw_runs = 10;
  const std::string dir = AutolandTestDir("draw_inverse");
  const nlohmann::json r = RunAutoland(config, dir, "");
  const nlohmann::json& selection = r["draw_selection"];
  ASSERT_EQ(selection["draws"].size(), 2u) << selection.dump();
  const nlohmann::json& learned = selection["draws"][0];
  const nlohmann::json& refined = selection["draws"][1];
  EXPECT_EQ(learned["backward_inverse"], "learned");
  EXPECT_EQ(refined["backward_inverse"], "refined");
  for (const char* key : {"seed", "patterns", "neurons", "landed", "outcomes"}) {
    EXPECT_EQ(learned[key], refined[key]) << key;
  }
  EXPECT_EQ(learned["seed"].get<std::uint64_t>(), config.seed);
  EXPECT_EQ(selection["chosen"].get<int>(), 0);
  const std::vector<std::string> files = AutolandOutputFiles(config, r, false);
  EXPECT_THAT(files, testing::IsSupersetOf({DrawFlightsFile(0), DrawFlightsFile(1)}));
  for (const std::string& file : files) {
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + file)) << file;
  }
  std::filesystem::remove_all(dir);
  std::string error;
  config.draw_inverse = "all";
  EXPECT_FALSE(config.IsValid(&error));
  EXPECT_THAT(error, testing::HasSubstr("draw_inverse is 'all', expected same or both"));
  config.draw_inverse = "both";
  config.draws = 2;
  config.draw_combine = "max";
  EXPECT_FALSE(config.IsValid(&error));
  EXPECT_THAT(error, testing::HasSubstr("draw_inverse=both needs draw_combine=best"));
}

TEST(AutolandDrawsTest, DrawCombineMaxKeepsEveryDrawAndLoadReadsThemAll) {
  // draw_combine=max: two draws, no judging flights, both value functions saved; each is the
  // training of its seed alone, and --load flies the same maximum again.
  AutolandConfig config = NoiselessDraws(ReducedDefaults(300, 6));
  config.draws = 2;
  config.draw_combine = "max";
  const std::string dir = AutolandTestDir("draws_max");
  const nlohmann::json r = RunAutoland(config, dir, "");
  const nlohmann::json& draws = r["draw_selection"];
  ASSERT_EQ(draws["draws"].size(), 2u) << draws.dump();
  EXPECT_EQ(draws["combine"], "max");
  EXPECT_FALSE(r["seconds"].contains("draw_selection"));  // nothing was flown to choose
  const RbfNetwork v0 = RbfNetwork::Load(dir + "/value_function.txt");
  const RbfNetwork v1 = RbfNetwork::Load(dir + "/" + DrawValueFunctionFile(1));
  EXPECT_EQ(r["neurons"].get<int>(), v0.num_neurons() + v1.num_neurons());
  const std::vector<std::string> files = AutolandOutputFiles(config, r, false);
  EXPECT_THAT(files, testing::Contains(DrawValueFunctionFile(1)));
  EXPECT_THAT(files, testing::Not(testing::Contains(DrawFlightsFile(0))));
  EXPECT_FALSE(std::filesystem::exists(dir + "/" + DrawFlightsFile(0)));
  for (const std::string& file : files) {
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + file)) << file;
  }
  AutolandConfig alone = config;
  alone.draws = 1;
  alone.seed = DrawSeed(config.seed, 1);
  const std::string dir1 = AutolandTestDir("draws_max_1");
  const nlohmann::json single = RunAutoland(alone, dir1, "");
  EXPECT_EQ(RbfNetwork::Load(dir1 + "/value_function.txt").parameters(), v1.parameters());
  const std::string dir2 = AutolandTestDir("draws_max_load");
  const nlohmann::json loaded = RunAutoland(config, dir2, dir);
  for (const char* key : {"success_rate", "outcomes", "mean_steps", "touchdown", "neurons"}) {
    EXPECT_EQ(loaded[key], r[key]) << key;
  }
  // Without draw 1's file, --load says which file is missing.
  std::filesystem::remove(dir + "/" + DrawValueFunctionFile(1));
  EXPECT_THAT([&] { RunAutoland(config, AutolandTestDir("draws_max_bad"), dir); },
              ::testing::ThrowsMessage<std::runtime_error>(
                  ::testing::HasSubstr(DrawValueFunctionFile(1))));
  for (const std::string& d : {dir, dir1, dir2}) std::filesystem::remove_all(d);
}

TEST(AutolandDrawsTest, DrawSeedsAreTheSeedFirstThenDistinctAndReproducible) {
  EXPECT_EQ(DrawSeed(7, 0), 7u);
  EXPECT_EQ(DrawSeed(7, 1), DrawSeed(7, 1));
  EXPECT_NE(DrawSeed(7, 1), DrawSeed(7, 2));
  EXPECT_NE(DrawSeed(7, 1), DrawSeed(8, 1));
  EXPECT_NE(DrawSeed(7, 1), 7u);
  EXPECT_THROW(DrawSeed(7, -1), std::invalid_argument);
  // The judging starts are their own stream, not the evaluation's.
  const dynamics::AutolandTask task;
  const std::vector<Eigen::VectorXd> judged = DrawSelectionStarts(task, 3, 1);
  const std::vector<Eigen::VectorXd> evaluated = EvaluationStarts(task, 3, 1);
  for (int k = 0; k < 3; ++k) EXPECT_FALSE(judged[k].isApprox(evaluated[k])) << k;
}

TEST(AutolandDrawsTest, LandingsWithMarginCountOnlyTouchdownsClearOfTheRegionsEdges) {
  // Table 1's target region: d_x [0, 3] km, alpha [0, 30] deg, V_x [0, 300] km/h, V_h [-25, 0]
  // km/h. A touchdown at its centre, one 0.2 km from the strip's end (inside, but within 10% of
  // d_x's extent) and one 2 km/h from the sink-rate limit (within 10% of V_h's), and a crash.
  const dynamics::AutolandTask task;
  auto episode = [](dynamics::AutolandOutcome outcome, double d_x, double v_h) {
    dynamics::AutolandEpisode e;
    e.outcome = outcome;
    Eigen::VectorXd paper(5);
    paper << d_x, -0.001, 15.0, 150.0, v_h;
    e.final_state = dynamics::AircraftStateFromPaperUnits(paper);
    return e;
  };
  using dynamics::AutolandOutcome;
  const std::vector<dynamics::AutolandEpisode> episodes = {
      episode(AutolandOutcome::kLanded, 1.5, -12.5),
      episode(AutolandOutcome::kLanded, 0.2, -12.5),
      episode(AutolandOutcome::kLanded, 1.5, -23.0),
      episode(AutolandOutcome::kCrashed, 1.5, -12.5)};
  EXPECT_EQ(LandingsWithMargin(task, episodes, 0.0), 3);   // the landings
  EXPECT_EQ(LandingsWithMargin(task, episodes, 0.05), 3);  // 0.15 km and 1.25 km/h kept off
  EXPECT_EQ(LandingsWithMargin(task, episodes, 0.1), 1);   // 0.3 km and 2.5 km/h kept off
  EXPECT_EQ(LandingsWithMargin(task, episodes, 0.49), 1);  // the centre stays inside
  EXPECT_THROW(LandingsWithMargin(task, episodes, 0.5), std::invalid_argument);
  EXPECT_THROW(LandingsWithMargin(task, episodes, -0.1), std::invalid_argument);
}

TEST(AutolandDrawsTest, DrawNoiseOddAndBothMixDrawsWithoutNoiseAndWithIt) {
  // Two draws on the true projections, four ways: no noise, noise on every draw, noise on the
  // odd draw only, and each draw seed both ways. draw_noise=odd's draw 0 is the noiseless run's
  // draw 0 and its draw 1 the noisy run's draw 1; draw_noise=both's four candidates are the
  // noiseless run's two draws and then the noisy run's two, so the judge chooses among them.
  // (draw_noise=doubt's runs are in the extra draws' test, whose draws land some starts.)
  const std::string level = "0.001,0.001,0.1,1,3";
  AutolandConfig config = NoiselessDraws(ReducedDefaults(300, 4));
  config.draws = 2;
  config.draw_runs = 10;
  int both_chosen = -1;
  auto selection = [&](const std::string& noise, const std::string& draw_noise) {
    AutolandConfig c = config;
    c.backward_noise = noise;
    c.draw_noise = draw_noise;
    const std::string dir = AutolandTestDir("draw_noise_" + draw_noise + (noise.empty() ? "_off" : ""));
    const nlohmann::json r = RunAutoland(c, dir, "");
    std::filesystem::remove_all(dir);
    if (draw_noise == "both") both_chosen = r["draw_selection"]["chosen"].get<int>();
    return r["draw_selection"]["draws"];
  };
  const nlohmann::json off = selection("", "all");
  const nlohmann::json all = selection(level, "all");
  const nlohmann::json odd = selection(level, "odd");
  ASSERT_EQ(odd.size(), 2u) << odd.dump();
  EXPECT_EQ(odd[0]["backward_noise"], "");
  EXPECT_EQ(odd[1]["backward_noise"], level);
  EXPECT_EQ(all[0]["backward_noise"], level);
  EXPECT_EQ(off[1]["backward_noise"], "");
  for (const char* key : {"seed", "patterns", "neurons", "landed", "outcomes"}) {
    EXPECT_EQ(odd[0][key], off[0][key]) << key;
    EXPECT_EQ(odd[1][key], all[1][key]) << key;
  }
  const nlohmann::json both = selection(level, "both");
  ASSERT_EQ(both.size(), 4u) << both.dump();
  int best = 0;
  for (int k = 0; k < 4; ++k) {
    const nlohmann::json& same = k < 2 ? off[k] : all[k - 2];
    for (const char* key : {"seed", "backward_noise", "patterns", "neurons", "landed"}) {
      EXPECT_EQ(both[k][key], same[key]) << "candidate " << k << ", " << key;
    }
    if (both[k]["score"].get<int>() > both[best]["score"].get<int>()) best = k;
  }
  // The judge keeps the first of the best, so a noisy draw only wins by beating both noiseless.
  EXPECT_EQ(both_chosen, best);
  // The noise reaches the draws it is meant for: it changes their patterns.
  EXPECT_NE(all[0]["patterns"], off[0]["patterns"]);
  EXPECT_NE(all[1]["patterns"], off[1]["patterns"]);
  AutolandConfig odd_config = config;
  odd_config.backward_noise = level;
  odd_config.draw_noise = "odd";
  const DrawRecipe even_recipe = CandidateRecipe(odd_config, 2);
  EXPECT_EQ(even_recipe.backward_noise, "");
  EXPECT_EQ(even_recipe.backward_inverse, config.backward_inverse);
  EXPECT_THROW(CandidateRecipe(config, -1), std::invalid_argument);
  std::string error;
  AutolandConfig bad = config;
  bad.draw_noise = "even";
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_THAT(error, testing::HasSubstr("draw_noise is 'even', expected all, odd, both or doubt"));
  bad.draw_noise = "odd";  // and no backward_noise
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_THAT(error, testing::HasSubstr("draw_noise=odd needs backward_noise, draws >= 2"));
  bad.backward_noise = level;
  bad.draws = 1;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_THAT(error, testing::HasSubstr("draw_noise=odd needs backward_noise, draws >= 2"));
  bad.draws = 2;
  EXPECT_TRUE(bad.IsValid(&error)) << error;
  AutolandConfig both_config = odd_config;
  both_config.draw_noise = "both";
  EXPECT_EQ(DrawCandidates(both_config), 4);
  EXPECT_EQ(CandidateRecipe(both_config, 1).backward_noise, "");
  EXPECT_EQ(CandidateRecipe(both_config, 2).backward_noise, level);
  both_config.draws = 1;  // one seed, judged both ways
  EXPECT_TRUE(both_config.IsValid(&error)) << error;
  EXPECT_EQ(DrawCandidates(both_config), 2);
  both_config.extra_draws = 2;
  EXPECT_FALSE(both_config.IsValid(&error));
  EXPECT_THAT(error, testing::HasSubstr("draw_noise=both needs backward_noise, draw_combine=best"));
  both_config.extra_draws = 0;
  both_config.backward_noise.clear();
  EXPECT_FALSE(both_config.IsValid(&error));
  EXPECT_THAT(error, testing::HasSubstr("draw_noise=both needs backward_noise"));
  AutolandConfig doubt_config = odd_config;
  doubt_config.draw_noise = "doubt";
  EXPECT_EQ(DrawCandidates(doubt_config), 2);
  EXPECT_EQ(DoubtedCandidates(doubt_config), 2);
  EXPECT_EQ(DoubtedCandidates(both_config), 0);
  EXPECT_EQ(CandidateRecipe(doubt_config, 1).backward_noise, "");
  EXPECT_EQ(CandidateRecipe(doubt_config, 2).backward_noise, level);
  doubt_config.extra_draws = 1;
  EXPECT_FALSE(doubt_config.IsValid(&error));
  EXPECT_THAT(error, testing::HasSubstr("draw_noise=doubt needs backward_noise, draw_combine=best"));
}

}  // namespace
}  // namespace vfa::experiments
