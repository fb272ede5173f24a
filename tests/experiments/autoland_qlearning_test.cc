// vfa autoland --set method=q-learning (docs/q_learning.md) on a tiny budget: learning and the
// shared evaluation run, results.json has the RBF method's keys plus the q_learning block, the
// outputs exist, runs are deterministic, learning never sees the evaluation seed, and bad keys
// are refused by name.

#include "autoland/autoland_qlearning.h"

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "autoland/autoland.h"
#include "vfa/dynamics/aircraft_model.h"

namespace vfa::experiments {
namespace {

AutolandConfig TinyConfig() {
  AutolandConfig c;
  c.method = "q-learning";
  c.qlearning.bins = 4;
  c.qlearning.episodes = 3000;
  c.runs = 12;
  c.eval_seed = 5;
  c.threads = 2;
  c.traces = 1;
  return c;
}

std::string TempDir(const std::string& name) {
  const std::string dir =
      (std::filesystem::temp_directory_path() / ("vfa_autoland_qlearning_test_" + name)).string();
  std::filesystem::remove_all(dir);
  return dir;
}

TEST(AutolandQLearningTest, RunsAndWritesTheSharedKeysPlusTheQLearningBlock) {
  const AutolandConfig config = TinyConfig();
  const std::string dir = TempDir("run");
  const nlohmann::json r = RunAutoland(config, dir, "");
  for (const char* key : {"success_rate", "successes", "runs", "ci95_low", "ci95_high", "outcomes",
                          "mean_steps", "touchdown", "baselines", "q_learning", "seconds",
                          "training_seconds"}) {
    EXPECT_TRUE(r.contains(key)) << key;
  }
  EXPECT_EQ(r["method"], "q-learning");
  EXPECT_EQ(r["runs"].get<int>(), 12);
  int total = 0;
  for (const auto& [name, count] : r["outcomes"].items()) total += count.get<int>();
  EXPECT_EQ(total, 12);
  const nlohmann::json& q = r["q_learning"];
  EXPECT_EQ(q["cells"].get<long>(), 4 * 4 * 4 * 4 * 4);
  EXPECT_EQ(q["actions"].get<int>(), 36);
  EXPECT_EQ(q["episodes"].get<int>(), 3000);
  EXPECT_GT(q["visited_cells"].get<long>(), 0);
  EXPECT_LE(q["visited_cells"].get<long>(), 1024);
  EXPECT_GE(q["steps"].get<long>(), 3000);  // Every episode takes at least one step.
  long endings = 0;
  for (const auto& [name, count] : q["learning_outcomes"].items()) endings += count.get<long>();
  EXPECT_EQ(endings, 3000);  // Every learning episode ends with one of the task's endings.
  EXPECT_EQ(q["learning_outcomes"]["landed"].get<int>(), q["learning_successes"].get<int>());
  // The same starts as the RBF method: the reference controller lands them.
  EXPECT_GE(r["baselines"]["reference"]["successes"].get<int>(), 10);
  for (const char* file : {"config.json", "results.json", "episodes.csv", "learning.csv",
                           "episode_0.csv", "trajectories.svg"}) {
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + file)) << file;
  }
  EXPECT_NE(AutolandSummaryText(r).find("tabular Q-learning"), std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(AutolandQLearningTest, DeterministicAndLearningNeverSeesTheEvaluationSeed) {
  AutolandConfig config = TinyConfig();
  config.baselines = false;
  config.qlearning.episodes = 1000;
  const nlohmann::json a = RunAutoland(config, TempDir("a"), "");
  config.threads = 1;
  const nlohmann::json b = RunAutoland(config, TempDir("b"), "");
  EXPECT_EQ(a["outcomes"], b["outcomes"]);
  EXPECT_EQ(a["mean_steps"], b["mean_steps"]);
  EXPECT_EQ(a["q_learning"]["steps"], b["q_learning"]["steps"]);
  EXPECT_EQ(a["q_learning"]["visited_pairs"], b["q_learning"]["visited_pairs"]);
  // Another evaluation seed: the same learning (it draws from `seed` only).
  config.eval_seed = 77;
  const nlohmann::json c = RunAutoland(config, TempDir("c"), "");
  EXPECT_EQ(c["q_learning"]["steps"], a["q_learning"]["steps"]);
  EXPECT_EQ(c["q_learning"]["learning_outcomes"], a["q_learning"]["learning_outcomes"]);
  // Another training seed: other learning episodes.
  config.eval_seed = 5;
  config.seed = 2;
  const nlohmann::json d = RunAutoland(config, TempDir("d"), "");
  EXPECT_NE(d["q_learning"]["steps"], a["q_learning"]["steps"]);
  for (const char* name : {"a", "b", "c", "d"}) std::filesystem::remove_all(TempDir(name));
}

TEST(AutolandQLearningTest, GridBoxesInPaperUnits) {
  AutolandConfig config;
  // Table 1's start/target union widened by 10% of each range, d_h and V_x from 0.
  const Box regions = QLearningGridBox(config);
  const Eigen::VectorXd lo = dynamics::AircraftStateToPaperUnits(regions.lower);
  const Eigen::VectorXd hi = dynamics::AircraftStateToPaperUnits(regions.upper);
  const double expected_lo[] = {-3.0, 0.0, -14.0, 0.0, -230.0};
  const double expected_hi[] = {33.0, 8.8, 34.0, 880.0, 130.0};
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(lo(i), expected_lo[i], 1e-9) << i;
    EXPECT_NEAR(hi(i), expected_hi[i], 1e-9) << i;
  }
  config.qlearning.box = "task";
  const Box task = QLearningGridBox(config);
  EXPECT_EQ(task.lower(1), 0.0);
  EXPECT_NEAR(dynamics::AircraftStateToPaperUnits(task.upper)(0), 40.0, 1e-9);
}

TEST(AutolandQLearningTest, RejectsBadKeysByName) {
  auto error_of = [](const AutolandConfig& c) {
    std::string error;
    EXPECT_FALSE(c.IsValid(&error));
    return error;
  };
  AutolandConfig c = TinyConfig();
  c.method = "sarsa";
  EXPECT_NE(error_of(c).find("method is 'sarsa', expected rbf or q-learning"), std::string::npos);
  c = TinyConfig();
  c.qlearning.bins = 0;
  EXPECT_NE(error_of(c).find("qlearning.bins is 0"), std::string::npos);
  c = TinyConfig();
  c.qlearning.alpha = 0;
  EXPECT_NE(error_of(c).find("qlearning.alpha is 0"), std::string::npos);
  c = TinyConfig();
  c.qlearning.alpha_power = 3;
  EXPECT_NE(error_of(c).find("qlearning.alpha_power is 3"), std::string::npos);
  c = TinyConfig();
  c.qlearning.epsilon_decay = 0;
  EXPECT_NE(error_of(c).find("qlearning.epsilon_decay is 0"), std::string::npos);
  c = TinyConfig();
  c.qlearning.initial_q = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(error_of(c).find("qlearning.initial_q is nan"), std::string::npos);
  c = TinyConfig();
  c.qlearning.box = "cube";
  EXPECT_NE(error_of(c).find("qlearning.box is 'cube'"), std::string::npos);
  c = TinyConfig();
  c.qlearning.epsilon_schedule = "cosine";
  EXPECT_NE(error_of(c).find("qlearning.epsilon_schedule is 'cosine'"), std::string::npos);
  c = TinyConfig();
  c.qlearning.bins = 20;  // 3.2e6 cells x 36 actions x 12 bytes = 1382 MB.
  EXPECT_NE(error_of(c).find("qlearning.max_table_mb is 400, but the table of 20^5 cells x 36 "
                             "actions needs 1382.4 MB"),
            std::string::npos);
  EXPECT_THROW(RunAutoland(c, TempDir("bad"), ""), std::invalid_argument);
  try {
    RunAutoland(TinyConfig(), TempDir("load"), "/some/dir");
    ADD_FAILURE() << "--load with q-learning did not throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("method=q-learning cannot --load"), std::string::npos);
  }
  std::filesystem::remove_all(TempDir("load"));
}

}  // namespace
}  // namespace vfa::experiments
