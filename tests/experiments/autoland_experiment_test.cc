// vfa autoland end to end on a reduced configuration (true projections so the test is fast; the
// learned path is covered by the CLI smoke test): every stage runs, the outputs exist, --load
// reproduces the results, the thread count does not change them, and the baselines behave as
// documented on the same starts.

#include "autoland/autoland.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "autoland/autoland_draws.h"
#include "autoland/autoland_evaluation.h"
#include "autoland_reduced_defaults.h"
#include "vfa/dynamics/aircraft_model.h"
#include "vfa/rbf_network.h"

namespace vfa::experiments {
namespace {

AutolandConfig SmallConfig() {
  AutolandConfig c;
  c.projection = "true";
  c.exploration = "backward";  // The paper's pipeline with a trained 60-neuron network: fast.
  c.runs = 24;
  c.eval_seed = 5;
  c.threads = 2;
  c.trajectories = 300;
  c.max_patterns = 800;
  c.neurons = 60;
  c.epochs = 40;
  c.rounds = 2;
  c.max_neurons = 120;
  c.traces = 2;
  c.draws = 1;  // One training; the draws test below covers the selection.
  return c;
}

// Tiny learned pairs (600 box transitions, 6 hidden units, 5 epochs): the networks are poor, but
// what the tests using them check is which networks the method trains and uses, not how well
// they land.
AutolandConfig TinyLearnedPairs() {
  AutolandConfig config = ReducedDefaults(60, 3);
  config.projection = "learned";
  config.projections.samples = 600;
  config.projections.test_samples = 100;
  config.projections.hidden = "6";
  config.projections.epochs = 5;
  return config;
}

std::string TempDir(const std::string& name) {
  const std::string dir = (std::filesystem::temp_directory_path() / ("vfa_autoland_test_" + name)).string();
  std::filesystem::remove_all(dir);
  return dir;
}

TEST(AutolandExperimentTest, RunsEndToEndAndLoadReproducesTheResults) {
  const AutolandConfig config = SmallConfig();
  const std::string dir = TempDir("run");
  const nlohmann::json r = RunAutoland(config, dir, "");
  for (const char* key : {"success_rate", "successes", "runs", "ci95_low", "ci95_high", "outcomes",
                          "mean_steps", "baselines", "backward_exploration", "value_function"}) {
    EXPECT_TRUE(r.contains(key)) << key;
  }
  EXPECT_EQ(r["runs"].get<int>(), 24);
  EXPECT_FALSE(r.contains("model_error_along_flights"));  // projection=true: nothing to measure
  int total = 0;
  for (const auto& [name, count] : r["outcomes"].items()) total += count.get<int>();
  EXPECT_EQ(total, 24);
  EXPECT_GT(r["backward_exploration"]["patterns"].get<int>(), 50);
  EXPECT_GT(r["neurons"].get<int>(), 0);
  // The evaluation itself: the hand-made reference controller lands from these starts, the
  // random policy never does (docs/dynamics.md: 996/1000 and 0/1000).
  EXPECT_GE(r["baselines"]["reference"]["successes"].get<int>(), 22);
  EXPECT_EQ(r["baselines"]["random"]["successes"].get<int>(), 0);
  for (const char* file : {"config.json", "results.json", "episodes.csv", "value_function.txt",
                           "value_slices.svg", "trajectories.svg", "landing_states.svg",
                           "episode_0.csv", "patterns.csv"}) {
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + file)) << file;
  }
  // The PNG figures (paper figures 5 and 6) come from gnuplot when it is installed
  // (scripts/install_deps.sh installs gnuplot-nox); without it the reason is reported.
  if (std::system("command -v gnuplot > /dev/null 2>&1") == 0) {
    ASSERT_EQ(r["figures"]["png"].size(), 2u) << r["figures"].dump();
    for (const char* png : {"value_function.png", "landing.png"}) {
      std::ifstream in(dir + "/" + png, std::ios::binary);
      char magic[4] = {};
      in.read(magic, 4);
      EXPECT_EQ(std::string(magic + 1, 3), "PNG") << png;
    }
  } else {
    EXPECT_NE(r["figures"]["error"].get<std::string>().find("gnuplot"), std::string::npos);
  }
  // The files the command says it wrote are the ones in the directory.
  const std::vector<std::string> files = AutolandOutputFiles(config, r, false);
  EXPECT_THAT(files, testing::IsSupersetOf({"episode_1.csv", "patterns.csv", "landing_actions.svg"}));
  EXPECT_THAT(files, testing::Not(testing::Contains("episode_2.csv")));  // traces = 2
  for (const std::string& file : files) {
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + file)) << file;
  }
  // --load: same value function, same starts, same decisions.
  AutolandConfig again = config;
  again.baselines = false;
  again.threads = 1;
  const std::string dir2 = TempDir("load");
  const nlohmann::json loaded = RunAutoland(again, dir2, dir);
  for (const char* key : {"success_rate", "outcomes", "mean_steps", "touchdown"}) {
    EXPECT_EQ(loaded[key], r[key]) << key;
  }
  const std::vector<std::string> loaded_files = AutolandOutputFiles(again, loaded, true);
  EXPECT_THAT(loaded_files, testing::Not(testing::Contains("patterns.csv")));
  EXPECT_FALSE(std::filesystem::exists(dir2 + "/patterns.csv"));
  for (const std::string& file : loaded_files) {
    EXPECT_TRUE(std::filesystem::exists(dir2 + "/" + file)) << file;
  }
  EXPECT_EQ(RbfNetwork::Load(dir2 + "/value_function.txt").parameters(),
            RbfNetwork::Load(dir + "/value_function.txt").parameters());
  std::filesystem::remove_all(dir);
  std::filesystem::remove_all(dir2);
}

TEST(AutolandExperimentTest, DrawsKeepTheFirstDrawThatLandsMostTrainingStarts) {
  // The default pipeline (one neuron per pattern, value iteration) on the true projections with
  // 600 backward trajectories in 3 islands: few landings, but not the same for every draw.
  // Measured: 0, 0 and 1 of 20 training starts landed, so draw 2 is chosen.
  AutolandConfig config = ReducedDefaults(600, 6);
  config.draws = 3;
  config.draw_runs = 20;
  const std::string dir = TempDir("draws");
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
  const std::string dir2 = TempDir("draw_alone");
  const nlohmann::json single = RunAutoland(alone, dir2, "");
  EXPECT_FALSE(single.contains("draw_selection"));
  EXPECT_EQ(single["backward_exploration"], r["backward_exploration"]);
  EXPECT_EQ(RbfNetwork::Load(dir2 + "/value_function.txt").parameters(),
            RbfNetwork::Load(dir + "/value_function.txt").parameters());
  EXPECT_EQ(single["outcomes"], r["outcomes"]);
  std::filesystem::remove_all(dir);
  std::filesystem::remove_all(dir2);
}

TEST(AutolandExperimentTest, ExtraDrawsTrainOnlyWhenTheBestDrawScoresBelowTheShare) {
  // 2000 backward trajectories on the true projections. Measured: draws 0, 1 and 2 land 10, 3
  // and 11 of 20 training starts.
  AutolandConfig config = ReducedDefaults(2000, 6);
  config.draws = 2;
  config.draw_runs = 20;
  config.extra_draws = 1;
  config.extra_draws_below = 0.95;  // 19 of 20: the better of draws 0 and 1 lands fewer
  const std::string dir = TempDir("extra_draws");
  const nlohmann::json r = RunAutoland(config, dir, "");
  AutolandConfig enough = config;
  enough.extra_draws_below = 0.5;  // 10 of 20: draw 0 reaches it, so no extra draw
  const nlohmann::json e = RunAutoland(enough, TempDir("extra_draws_enough"), "");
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
  std::filesystem::remove_all(TempDir("extra_draws_enough"));
}

TEST(AutolandExperimentTest, DrawInverseBothJudgesEachSeedWithTheLearnedAndTheRefinedInverse) {
  // draw_inverse=both with one draw seed: two candidates, the learned P- first. On the true
  // projections the refined inverse is the true one again (it already round-trips), so both
  // candidates are the same training and the tie keeps the first.
  AutolandConfig config = ReducedDefaults(300, 4);
  config.draw_inverse = "both";
  config.draw_runs = 10;
  const std::string dir = TempDir("draw_inverse");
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

TEST(AutolandExperimentTest, DrawCombineMaxKeepsEveryDrawAndLoadReadsThemAll) {
  // draw_combine=max: two draws, no judging flights, both value functions saved; each is the
  // training of its seed alone, and --load flies the same maximum again.
  AutolandConfig config = ReducedDefaults(300, 6);
  config.draws = 2;
  config.draw_combine = "max";
  const std::string dir = TempDir("draws_max");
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
  const std::string dir1 = TempDir("draws_max_1");
  const nlohmann::json single = RunAutoland(alone, dir1, "");
  EXPECT_EQ(RbfNetwork::Load(dir1 + "/value_function.txt").parameters(), v1.parameters());
  const std::string dir2 = TempDir("draws_max_load");
  const nlohmann::json loaded = RunAutoland(config, dir2, dir);
  for (const char* key : {"success_rate", "outcomes", "mean_steps", "touchdown", "neurons"}) {
    EXPECT_EQ(loaded[key], r[key]) << key;
  }
  // Without draw 1's file, --load says which file is missing.
  std::filesystem::remove(dir + "/" + DrawValueFunctionFile(1));
  EXPECT_THAT([&] { RunAutoland(config, TempDir("draws_max_bad"), dir); },
              ::testing::ThrowsMessage<std::runtime_error>(
                  ::testing::HasSubstr(DrawValueFunctionFile(1))));
  for (const std::string& d : {dir, dir1, dir2}) std::filesystem::remove_all(d);
}

std::string FileText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in.good()) << path;
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(AutolandExperimentTest, ProjectionMembersAreTheMeanOfPairsTrainedWithConsecutiveSeeds) {
  AutolandConfig config = TinyLearnedPairs();
  config.projection_members = 2;
  const std::string dir = TempDir("members");
  const nlohmann::json r = RunAutoland(config, dir, "");
  ASSERT_EQ(r["projections"]["members"].size(), 2u) << r["projections"].dump();
  const std::vector<std::string> files = AutolandOutputFiles(config, r, false);
  EXPECT_THAT(files, testing::IsSupersetOf({"p_plus.txt", "p_minus.txt", "p_plus_1.txt",
                                            "p_minus_1.txt"}));
  for (const std::string& file : files) {
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + file)) << file;
  }
  // Pair 1 is the pair a one-pair run trains with projections.seed + 1.
  AutolandConfig second = config;
  second.projection_members = 1;
  second.projections.seed = config.projections.seed + 1;
  const std::string dir1 = TempDir("members_second");
  const nlohmann::json one = RunAutoland(second, dir1, "");
  EXPECT_EQ(FileText(dir + "/p_plus_1.txt"), FileText(dir1 + "/p_plus.txt"));
  EXPECT_EQ(FileText(dir + "/p_minus_1.txt"), FileText(dir1 + "/p_minus.txt"));
  EXPECT_NE(FileText(dir + "/p_plus.txt"), FileText(dir1 + "/p_plus.txt"));
  // Backward exploration steps back with the mean of the pairs, not with one of them.
  EXPECT_NE(one["backward_exploration"], r["backward_exploration"]);
  // The same two pairs named by projection_dir, and --load, fly the same as the training run.
  AutolandConfig named = config;
  named.projection_members = 1;
  named.projection_dir = dir + "/projections:" + dir + "/projections_1";
  ASSERT_EQ(named.ProjectionMembers(), 2);
  const std::string dir2 = TempDir("members_named");
  const nlohmann::json again = RunAutoland(named, dir2, "");
  EXPECT_EQ(again["backward_exploration"], r["backward_exploration"]);
  EXPECT_EQ(again["outcomes"], r["outcomes"]);
  const std::string dir3 = TempDir("members_load");
  const nlohmann::json loaded = RunAutoland(config, dir3, dir);
  EXPECT_EQ(loaded["outcomes"], r["outcomes"]);
  EXPECT_EQ(loaded["touchdown"], r["touchdown"]);
  EXPECT_EQ(FileText(dir3 + "/p_plus_1.txt"), FileText(dir + "/p_plus_1.txt"));
  for (const std::string& d : {dir, dir1, dir2, dir3}) std::filesystem::remove_all(d);
}

TEST(AutolandExperimentTest, OnePairTrainsTheSameNetworksOnOneThreadAsOnTwo) {
  // threads=2 trains P+ and P- side by side, threads=1 one after the other: the same networks,
  // and so the same run.
  AutolandConfig config = TinyLearnedPairs();
  config.threads = 2;
  const std::string dir2 = TempDir("pair_threads2");
  const nlohmann::json two = RunAutoland(config, dir2, "");
  config.threads = 1;
  const std::string dir1 = TempDir("pair_threads1");
  const nlohmann::json one = RunAutoland(config, dir1, "");
  for (const char* file : {"/p_plus.txt", "/p_minus.txt"}) {
    ASSERT_FALSE(FileText(dir2 + file).empty()) << file;
    EXPECT_EQ(FileText(dir1 + file), FileText(dir2 + file)) << file;
  }
  EXPECT_NE(FileText(dir2 + "/p_plus.txt"), FileText(dir2 + "/p_minus.txt"));
  for (const char* key : {"backward_exploration", "outcomes", "touchdown", "mean_steps"}) {
    EXPECT_EQ(one[key], two[key]) << key;
  }
  ASSERT_TRUE(two["projections"].contains("held_out_rmse_paper_units")) << two["projections"];
  EXPECT_EQ(one["projections"]["held_out_rmse_paper_units"],
            two["projections"]["held_out_rmse_paper_units"]);
  std::filesystem::remove_all(dir1);
  std::filesystem::remove_all(dir2);
}

TEST(AutolandExperimentTest, ModelErrorAlongFlightsMeasuresTheLearnedPairOnTheTracedEpisodes) {
  AutolandConfig config = TinyLearnedPairs();
  config.traces = 2;
  const std::string dir = TempDir("model_error");
  const nlohmann::json r = RunAutoland(config, dir, "");
  ASSERT_TRUE(r.contains("model_error_along_flights")) << r.dump();
  ASSERT_EQ(r["outcomes"]["non-finite"], 0);
  const nlohmann::json& error = r["model_error_along_flights"];
  EXPECT_EQ(error["traced_episodes"], 2);
  // Every step of the two traced episodes, and only those, is measured.
  int traced_steps = 0;
  for (const char* file : {"/episode_0.csv", "/episode_1.csv"}) {
    const std::string text = FileText(dir + file);
    const int lines = static_cast<int>(std::count(text.begin(), text.end(), '\n'));
    traced_steps += lines - 2;  // a header, and the last state has no step
  }
  EXPECT_EQ(error["steps"], traced_steps);
  for (const char* model : {"p_plus", "p_minus"}) {
    int steps = 0;
    for (const auto& [outcome, bands] : error[model].items()) {
      for (const nlohmann::json& band : bands) steps += band["steps"].get<int>();
    }
    EXPECT_EQ(steps + (std::string(model) == "p_minus"
                           ? error["p_minus_no_predecessor"].get<int>() : 0),
              traced_steps) << model;
  }
  // The tiny networks are poor: their errors are not zero.
  const nlohmann::json& first = error["p_plus"].begin().value()[0];
  EXPECT_GT(first["median_abs"][4].get<double>(), 0.0);
  // Without traces there is nothing to measure, and the true model (SmallConfig) is not measured.
  config.traces = 0;
  const std::string untraced = TempDir("model_error_untraced");
  EXPECT_FALSE(RunAutoland(config, untraced, "").contains("model_error_along_flights"));
  std::filesystem::remove_all(dir);
  std::filesystem::remove_all(untraced);
}

TEST(AutolandExperimentTest, TubeDataRetrainThePairOnBoxAndScoutedTubeTransitions) {
  AutolandConfig config = TinyLearnedPairs();
  config.tube_transitions = 300;
  const std::string dir = TempDir("tube");
  const nlohmann::json r = RunAutoland(config, dir, "");
  const nlohmann::json& tube = r["projections"]["tube_data"];
  EXPECT_EQ(tube["tube_transitions"], 300) << tube.dump();
  EXPECT_EQ(tube["refit"], "inverse");
  EXPECT_GT(tube["scout_patterns"].get<int>(), 60);
  // P+ is the box-trained network; P- was retrained on box + tube data.
  EXPECT_EQ(FileText(dir + "/p_plus.txt"), FileText(dir + "/projections/p_plus.txt"));
  EXPECT_NE(FileText(dir + "/p_minus.txt"), FileText(dir + "/projections/p_minus.txt"));
  // The scout is seeded from projections.seed alone: another training seed, the same P-.
  AutolandConfig other_seed = config;
  other_seed.seed = 17;
  const std::string dir1 = TempDir("tube_seed");
  RunAutoland(other_seed, dir1, "");
  EXPECT_EQ(FileText(dir1 + "/p_minus.txt"), FileText(dir + "/p_minus.txt"));
  // The saved pair is what the run flew: loaded as projection_dir without tube data, and with
  // --load, it explores and lands the same.
  AutolandConfig named = config;
  named.tube_transitions = 0;
  named.projection_dir = dir;
  const std::string dir2 = TempDir("tube_named");
  const nlohmann::json again = RunAutoland(named, dir2, "");
  EXPECT_EQ(again["backward_exploration"], r["backward_exploration"]);
  EXPECT_EQ(again["outcomes"], r["outcomes"]);
  const nlohmann::json loaded = RunAutoland(config, TempDir("tube_load"), dir);
  EXPECT_EQ(loaded["outcomes"], r["outcomes"]);
  EXPECT_EQ(loaded["touchdown"], r["touchdown"]);
  // Without tube data the box pair explores differently.
  AutolandConfig box_only = config;
  box_only.tube_transitions = 0;
  const nlohmann::json box = RunAutoland(box_only, TempDir("tube_box"), "");
  EXPECT_NE(box["backward_exploration"], r["backward_exploration"]);
  // tube_refit=both retrains P+ too.
  AutolandConfig both = config;
  both.tube_refit = "both";
  const std::string dir3 = TempDir("tube_both");
  RunAutoland(both, dir3, "");
  EXPECT_NE(FileText(dir3 + "/p_plus.txt"), FileText(dir3 + "/projections/p_plus.txt"));
  EXPECT_EQ(FileText(dir3 + "/p_minus.txt"), FileText(dir + "/p_minus.txt"));
  for (const std::string& d : {dir, dir1, dir2, dir3, TempDir("tube_load"), TempDir("tube_box")}) {
    std::filesystem::remove_all(d);
  }
}

TEST(AutolandExperimentTest, DrawSeedsAreTheSeedFirstThenDistinctAndReproducible) {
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

TEST(AutolandExperimentTest, LandingsWithMarginCountOnlyTouchdownsClearOfTheRegionsEdges) {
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

TEST(AutolandExperimentTest, RejectsBadConfigurationsNamingTheKey) {
  AutolandConfig c = SmallConfig();
  std::string error;
  c.projection = "magic";
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("projection is 'magic'"), std::string::npos) << error;
  c = SmallConfig();
  c.projection_box = "0:30,0:8";  // two of five entries
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("projection_box: "), std::string::npos) << error;
  EXPECT_NE(error.find("has 2 entries, expected 5"), std::string::npos) << error;
  c.projection_box = "-3:33,0:8.8,-14:34,0:880,-390:130";
  EXPECT_TRUE(c.IsValid(&error)) << error;
  c.projection_data = "episodes";  // a box those data are not drawn from
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("projection_box needs projection_data=box"), std::string::npos) << error;
  c = SmallConfig();
  c.fitter = "adam";
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("fitter"), std::string::npos) << error;
  c = SmallConfig();
  c.argmax = "grid-x";
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("argmax"), std::string::npos) << error;
  c = SmallConfig();
  c.gamma = 1.5;
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("gamma"), std::string::npos) << error;
  c = SmallConfig();
  c.restart_islands = c.trajectories + 1;  // an island without a trajectory
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("restart_islands is 301"), std::string::npos) << error;
  c = SmallConfig();
  c.draws = 0;
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("draws is 0"), std::string::npos) << error;
  c = SmallConfig();
  c.draw_plant = "moon";
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("draw_plant is 'moon'"), std::string::npos) << error;
  c = SmallConfig();
  c.draw_combine = "mean";
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("draw_combine is 'mean'"), std::string::npos) << error;
  c.draw_combine = "max";
  c.value_average = "normalized";
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("draw_combine=max needs value_average=sum"), std::string::npos) << error;
  c = SmallConfig();
  c.draw_score = "style";
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("draw_score is 'style'"), std::string::npos) << error;
  c = SmallConfig();
  c.draw_margin = 0.5;  // nothing of the region would be left
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("draw_margin is 0.5"), std::string::npos) << error;
  c = SmallConfig();
  c.projection = "learned";
  c.projection_members = 0;
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("projection_members is 0, expected 1 to 16"), std::string::npos) << error;
  c.projection_members = 2;
  c.projection_dir = "a:b:c";
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("projection_members is 2, but projection_dir names 3 directories"),
            std::string::npos) << error;
  c.projection_dir = "a::b";
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("projection_dir 'a::b' has an empty directory"), std::string::npos) << error;
  c.projection_dir = "";
  c.projection = "true";
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("projection=true has no learned pairs"), std::string::npos) << error;
  c = SmallConfig();
  c.extra_draws = -1;
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("extra_draws is -1"), std::string::npos) << error;
  c.extra_draws = 2;
  c.extra_draws_below = 0.0;
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("extra_draws_below is 0"), std::string::npos) << error;
  c.extra_draws_below = 0.9;
  c.draw_inverse = "both";
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("extra_draws needs draw_combine=best and draw_inverse=same"),
            std::string::npos) << error;
  c = SmallConfig();
  c.tube_transitions = -1;
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("tube_transitions is -1"), std::string::npos) << error;
  c.tube_transitions = 100;
  c.tube_refit = "forward";
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("tube_refit is 'forward'"), std::string::npos) << error;
  c.tube_refit = "inverse";  // SmallConfig flies the true projections: no pair to retrain
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("tube_transitions needs projection=learned"), std::string::npos) << error;
  c = SmallConfig();
  c.greedy_backup = "q";
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("greedy_backup is 'q'"), std::string::npos) << error;
  c = SmallConfig();
  c.greedy_backup = "bellman";
  c.value_average = "normalized";
  c.epochs = 0;  // else the normalized average is refused first
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("greedy_backup=bellman needs value_average=sum"), std::string::npos) << error;
  EXPECT_THROW(RunAutoland(c, TempDir("bad"), ""), std::invalid_argument);
}

}  // namespace
}  // namespace vfa::experiments
