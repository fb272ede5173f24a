// vfa autoland end to end on a reduced configuration (true projections so the test is fast; the
// learned path is covered by the CLI smoke test): every stage runs, the outputs exist, --load
// reproduces the results, the thread count does not change them, and the baselines behave as
// documented on the same starts.

#include "autoland/autoland.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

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
  return c;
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
  // --load: same value function, same starts, same decisions.
  AutolandConfig again = config;
  again.baselines = false;
  again.threads = 1;
  const std::string dir2 = TempDir("load");
  const nlohmann::json loaded = RunAutoland(again, dir2, dir);
  for (const char* key : {"success_rate", "outcomes", "mean_steps", "touchdown"}) {
    EXPECT_EQ(loaded[key], r[key]) << key;
  }
  EXPECT_EQ(RbfNetwork::Load(dir2 + "/value_function.txt").parameters(),
            RbfNetwork::Load(dir + "/value_function.txt").parameters());
  std::filesystem::remove_all(dir);
  std::filesystem::remove_all(dir2);
}

TEST(AutolandExperimentTest, RejectsBadConfigurationsNamingTheKey) {
  AutolandConfig c = SmallConfig();
  std::string error;
  c.projection = "magic";
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("projection is 'magic'"), std::string::npos) << error;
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
