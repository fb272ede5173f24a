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

#include "autoland/autoland_evaluation.h"
#include "autoland_reduced_defaults.h"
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
  c.draws = 1;  // One training; the draws tests cover the selection and the noisy candidates.
  return NoiselessDraws(c);
}

// Tiny learned pairs (600 box transitions, 6 hidden units, 5 epochs): the networks are poor, but
// what the tests using them check is which networks the method trains and uses, not how well
// they land.
AutolandConfig TinyLearnedPairs() {
  AutolandConfig config = NoiselessDraws(ReducedDefaults(60, 3));  // one training
  config.projection = "learned";
  config.projections.samples = 600;
  config.projections.test_samples = 100;
  config.projections.hidden = "6";
  config.projections.epochs = 5;
  return config;
}

TEST(AutolandExperimentTest, RunsEndToEndAndLoadReproducesTheResults) {
  const AutolandConfig config = SmallConfig();
  const std::string dir = AutolandTestDir("run");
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
  const std::string dir2 = AutolandTestDir("load");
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
  const std::string dir = AutolandTestDir("members");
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
  const std::string dir1 = AutolandTestDir("members_second");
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
  const std::string dir2 = AutolandTestDir("members_named");
  const nlohmann::json again = RunAutoland(named, dir2, "");
  EXPECT_EQ(again["backward_exploration"], r["backward_exploration"]);
  EXPECT_EQ(again["outcomes"], r["outcomes"]);
  const std::string dir3 = AutolandTestDir("members_load");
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
  const std::string dir2 = AutolandTestDir("pair_threads2");
  const nlohmann::json two = RunAutoland(config, dir2, "");
  config.threads = 1;
  const std::string dir1 = AutolandTestDir("pair_threads1");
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
  const std::string dir = AutolandTestDir("model_error");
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
  const std::string untraced = AutolandTestDir("model_error_untraced");
  EXPECT_FALSE(RunAutoland(config, untraced, "").contains("model_error_along_flights"));
  std::filesystem::remove_all(dir);
  std::filesystem::remove_all(untraced);
}

TEST(AutolandExperimentTest, TubeDataRetrainThePairOnBoxAndScoutedTubeTransitions) {
  AutolandConfig config = TinyLearnedPairs();
  config.tube_transitions = 300;
  const std::string dir = AutolandTestDir("tube");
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
  const std::string dir1 = AutolandTestDir("tube_seed");
  RunAutoland(other_seed, dir1, "");
  EXPECT_EQ(FileText(dir1 + "/p_minus.txt"), FileText(dir + "/p_minus.txt"));
  // The saved pair is what the run flew: loaded as projection_dir without tube data, and with
  // --load, it explores and lands the same.
  AutolandConfig named = config;
  named.tube_transitions = 0;
  named.projection_dir = dir;
  const std::string dir2 = AutolandTestDir("tube_named");
  const nlohmann::json again = RunAutoland(named, dir2, "");
  EXPECT_EQ(again["backward_exploration"], r["backward_exploration"]);
  EXPECT_EQ(again["outcomes"], r["outcomes"]);
  const nlohmann::json loaded = RunAutoland(config, AutolandTestDir("tube_load"), dir);
  EXPECT_EQ(loaded["outcomes"], r["outcomes"]);
  EXPECT_EQ(loaded["touchdown"], r["touchdown"]);
  // Without tube data the box pair explores differently.
  AutolandConfig box_only = config;
  box_only.tube_transitions = 0;
  const nlohmann::json box = RunAutoland(box_only, AutolandTestDir("tube_box"), "");
  EXPECT_NE(box["backward_exploration"], r["backward_exploration"]);
  // tube_refit=both retrains P+ too.
  AutolandConfig both = config;
  both.tube_refit = "both";
  const std::string dir3 = AutolandTestDir("tube_both");
  RunAutoland(both, dir3, "");
  EXPECT_NE(FileText(dir3 + "/p_plus.txt"), FileText(dir3 + "/projections/p_plus.txt"));
  EXPECT_EQ(FileText(dir3 + "/p_minus.txt"), FileText(dir + "/p_minus.txt"));
  for (const std::string& d : {dir, dir1, dir2, dir3, AutolandTestDir("tube_load"), AutolandTestDir("tube_box")}) {
    std::filesystem::remove_all(d);
  }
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
  EXPECT_THROW(RunAutoland(c, AutolandTestDir("bad"), ""), std::invalid_argument);
  c = SmallConfig();
  c.value_average = "geometric";
  c.epochs = 10;  // a trained network is read as a sum
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("value_average=geometric needs epochs=0"), std::string::npos) << error;
  c.epochs = 0;
  c.value_density_exponent = -0.5;
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("value_density_exponent is -0.5"), std::string::npos) << error;
  c.value_density_exponent = 0.5;
  c.value_log_floor = 1.0;
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("value_log_floor 1"), std::string::npos) << error;
  c.value_log_floor = 1e-6;
  c.value_average = "mean";
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("value_average is 'mean'"), std::string::npos) << error;
}

}  // namespace
}  // namespace vfa::experiments
