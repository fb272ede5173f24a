#include "demo/demo.h"

#include <filesystem>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/config_archive.h"
#include "common/output.h"
#include "vfa/atomic_file.h"
#include "vfa/rbf_network.h"
#include "vfa/statistics.h"

namespace vfa::experiments {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

std::string TempDir(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("vfa_demo_test_" + name)).string();
}

TEST(DemoTest, SmallRunFitsAndWritesConsistentOutputs) {
  DemoConfig config;
  config.train_points = 400;
  config.test_points = 400;
  config.neurons = 40;
  config.epochs_per_round = 100;
  config.rounds = 3;
  const std::string dir = TempDir("small");
  std::filesystem::remove_all(dir);
  const nlohmann::json results = RunDemo(config, dir);
  // 300 epochs of iRprop+ on the 2-D target: held-out RMSE falls by more than 10x and below 0.05
  // (the best constant predictor has RMSE 0.34).
  EXPECT_LT(results["test_rmse_final"].get<double>(), 0.05);
  EXPECT_LT(results["test_rmse_final"].get<double>(), 0.1 * results["test_rmse_initial"].get<double>());
  EXPECT_EQ(results["epochs"].get<int>(), 300);
  // The files agree with what was returned, and the saved model reproduces the neuron count.
  EXPECT_EQ(ReadJsonFile(dir + "/results.json"), results);
  EXPECT_EQ(ReadJsonFile(dir + "/config.json")["config"]["neurons"], 40);
  EXPECT_EQ(RbfNetwork::Load(dir + "/model.rbf").num_neurons(), results["neurons_final"].get<int>());
  for (const char* file : {"training_curve.csv", "training_curve.svg", "fit_slice.svg"}) {
    EXPECT_TRUE(std::filesystem::file_size(dir + "/" + file) > 100) << file;
  }
  std::filesystem::remove_all(dir);
}

TEST(DemoTest, SameSeedSameResult) {
  DemoConfig config;
  config.train_points = 200;
  config.test_points = 200;
  config.neurons = 20;
  config.epochs_per_round = 30;
  config.rounds = 2;
  const nlohmann::json a = RunDemo(config, TempDir("seed_a"));
  const nlohmann::json b = RunDemo(config, TempDir("seed_b"));
  EXPECT_EQ(a["test_rmse_final"], b["test_rmse_final"]);
  config.seed = 2;
  const nlohmann::json c = RunDemo(config, TempDir("seed_c"));
  EXPECT_NE(a["test_rmse_final"], c["test_rmse_final"]);
  for (const char* name : {"seed_a", "seed_b", "seed_c"}) std::filesystem::remove_all(TempDir(name));
}

TEST(DemoTest, BadConfigAndBadOutputDirectoryAreReported) {
  DemoConfig config;
  config.target = "nope";
  EXPECT_THAT([&] { RunDemo(config, TempDir("bad")); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("target must be")));
  config = DemoConfig{};
  const std::string file = TempDir("a_file");
  WriteFileAtomically(file, "x");
  EXPECT_THAT([&] { RunDemo(config, file); },
              ThrowsMessage<std::runtime_error>(HasSubstr("cannot create output directory")));
  std::filesystem::remove(file);
}

TEST(ConfigArchiveTest, OverridesParseAndRejectStrictly) {
  DemoConfig config;
  ResolveConfig("", {"neurons=12", "sigma=0.25", "adapt=false", "variant=rprop-", "seed=9"}, &config);
  EXPECT_EQ(config.neurons, 12);
  EXPECT_EQ(config.sigma, 0.25);
  EXPECT_FALSE(config.adapt);
  EXPECT_EQ(config.variant, "rprop-");
  EXPECT_EQ(config.seed, 9u);
  EXPECT_THAT([&] { ResolveConfig("", {"neurons=12x"}, &config); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("expected an integer")));
  EXPECT_THAT([&] { ResolveConfig("", {"sigma=nan"}, &config); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("expected a finite number")));
  EXPECT_THAT([&] { ResolveConfig("", {"seed=-1"}, &config); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("non-negative integer")));
  EXPECT_THAT([&] { ResolveConfig("", {"neurons"}, &config); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("expected key=value")));
  // A JSON file round-trips through --dump-config's format, and unknown keys are rejected.
  const std::string path = TempDir("config.json");
  WriteJson(path, ConfigToJson(config));
  DemoConfig loaded;
  ResolveConfig(path, {}, &loaded);
  EXPECT_EQ(ConfigToJson(loaded), ConfigToJson(config));
  WriteFileAtomically(path, "{\"neuronz\": 3}");
  EXPECT_THAT([&] { ResolveConfig(path, {}, &loaded); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("unknown key 'neuronz'")));
  WriteFileAtomically(path, "{\"neurons\": ");
  EXPECT_THAT([&] { ResolveConfig(path, {}, &loaded); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("not valid JSON")));
  std::filesystem::remove(path);
}

TEST(OutputTest, WilsonIntervalMatchesHandComputedValues) {
  // 500 of 500: the paper's "always" gives [0.99237, 1] at 95%.
  const Interval all = WilsonInterval95(500, 500);
  EXPECT_NEAR(all.lower, 0.992377, 1e-5);
  EXPECT_DOUBLE_EQ(all.upper, 1.0);
  // 50 of 100: 0.5 +- 0.0960 (Wilson: [0.4038, 0.5962]).
  const Interval half = WilsonInterval95(50, 100);
  EXPECT_NEAR(half.lower, 0.403831, 1e-5);
  EXPECT_NEAR(half.upper, 0.596169, 1e-5);
  EXPECT_EQ(WilsonInterval95(0, 10).lower, 0.0);
  EXPECT_THAT([] { WilsonInterval95(3, 2); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("3 successes of 2 trials")));
}

}  // namespace
}  // namespace vfa::experiments
