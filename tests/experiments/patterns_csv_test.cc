// DIR/patterns.csv (autoland's value-function patterns): round trip, one clear error per kind of
// bad file, and compare-fitters' patterns problem end to end on a tiny file written here.

#include "common/patterns_csv.h"

#include <cmath>
#include <filesystem>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/config_archive.h"
#include "compare_fitters/compare_fitters.h"
#include "vfa/atomic_file.h"
#include "vfa/random.h"

namespace vfa::experiments {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

std::string TempDir(const std::string& name) {
  const std::string dir =
      (std::filesystem::temp_directory_path() / ("vfa_patterns_csv_test_" + name)).string();
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// n patterns on a thin curved tube, like a backward trajectory bundle: V = 0.99^k.
LabelledPatterns TubePatterns(int n, std::uint64_t seed) {
  Rng rng(seed);
  LabelledPatterns p;
  p.Resize(5, n);
  for (int j = 0; j < n; ++j) {
    const int k = j % 200;
    const double s = k / 200.0;
    p.states.col(j) << 25000 * s + 100 * Uniform(-1, 1, &rng), 7000 * s * s + 50 * Uniform(-1, 1, &rng),
        0.05 + 0.01 * Uniform(-1, 1, &rng), 70 + 100 * s, -3 - 20 * s;
    p.values(j) = std::pow(0.99, k);
    p.steps(j) = k;
    p.trajectory(j) = j / 200;
  }
  p.states(0, 1) = 1.0 / 3.0;  // a value that needs 17 digits
  p.steps(n - 1) = -1;         // a failure pattern
  p.trajectory(n - 1) = -1;
  p.values(n - 1) = 0;
  return p;
}

TEST(PatternsCsvTest, RoundTripIsExact) {
  const LabelledPatterns p = TubePatterns(50, 3);
  const std::string dir = TempDir("round_trip");
  WriteFileAtomically(dir + "/patterns.csv", PatternsCsv(p));
  const LabelledPatterns q = ReadPatternsCsv(dir + "/patterns.csv");
  ASSERT_EQ(q.size(), p.size());
  EXPECT_EQ(q.states, p.states);
  EXPECT_EQ(q.values, p.values);
  EXPECT_EQ(q.steps, p.steps);
  EXPECT_EQ(q.trajectory, p.trajectory);
  std::filesystem::remove_all(dir);
}

TEST(PatternsCsvTest, ErrorsNameTheFileLineAndProblem) {
  const std::string header = std::string(PatternsCsvHeader()) + "\n";
  const std::string good = "1,2,0.1,70,-3,0.9,3,0\n";
  auto parse = [](const std::string& text) { return PatternsFromCsv(text, "mem.csv"); };
  EXPECT_EQ(parse(header + good).size(), 1);
  EXPECT_EQ(parse(header).size(), 0);
  EXPECT_THAT([&] { parse(""); },
              ThrowsMessage<std::runtime_error>(HasSubstr("mem.csv: line 1: the file is empty")));
  EXPECT_THAT([&] { parse("d_x,d_h\n" + good); },
              ThrowsMessage<std::runtime_error>(HasSubstr("line 1: the header is 'd_x,d_h'")));
  EXPECT_THAT([&] { parse(header + good + "1,2,0.1,70,-3,0.9,3\n"); },
              ThrowsMessage<std::runtime_error>(HasSubstr("line 3: 7 fields, expected 8")));
  EXPECT_THAT([&] { parse(header + "1,2,0.1,70,-3,0.9,3,0,\n"); },
              ThrowsMessage<std::runtime_error>(HasSubstr("line 2: 9 fields, expected 8")));
  EXPECT_THAT([&] { parse(header + "1,2,0.1,70,-3,nan,3,0\n"); },
              ThrowsMessage<std::runtime_error>(HasSubstr("line 2: field 6 is nan, expected a finite")));
  EXPECT_THAT([&] { parse(header + "1,2,0.1,7O,-3,0.9,3,0\n"); },
              ThrowsMessage<std::runtime_error>(HasSubstr("line 2: field 4 ('7O') is not a number")));
  EXPECT_THAT([&] { parse(header + "1,2,0.1,70,-3,0.9,3.5,0\n"); },
              ThrowsMessage<std::runtime_error>(HasSubstr("field 7 ('3.5') is not an integer")));
  EXPECT_THAT([&] { parse(header + good + "\n"); },
              ThrowsMessage<std::runtime_error>(HasSubstr("line 3: empty line")));
  EXPECT_THAT([] { ReadPatternsCsv("/nonexistent/vfa/patterns.csv"); },
              ThrowsMessage<std::runtime_error>(
                  HasSubstr("ReadPatternsCsv(): ")));
  EXPECT_THAT([] { ReadPatternsCsv("/nonexistent/vfa/patterns.csv"); },
              ThrowsMessage<std::runtime_error>(HasSubstr("/nonexistent/vfa/patterns.csv")));
}

TEST(PatternsCsvTest, ScalingBoxIsTheBoundingBoxWithOnePercentPad) {
  Eigen::MatrixXd points(2, 3);
  points << 0, 10, 5,  //
      3, 3, 3;         // a constant coordinate gets the minimum pad
  const Box box = PatternScalingBox(points);
  EXPECT_DOUBLE_EQ(box.lower(0), -0.1);
  EXPECT_DOUBLE_EQ(box.upper(0), 10.1);
  EXPECT_DOUBLE_EQ(box.lower(1), 3 - 1e-6);
  EXPECT_DOUBLE_EQ(box.upper(1), 3 + 1e-6);
  EXPECT_THROW(PatternScalingBox(Eigen::MatrixXd(2, 0)), std::invalid_argument);
}

CompareFittersConfig TinyPatternsConfig(const std::string& file) {
  CompareFittersConfig c;
  c.problem = "patterns";
  c.patterns_file = file;
  c.train_points = 300;
  c.test_points = 100;
  c.neurons = 20;
  c.sigma = 0.2;
  c.fitters = "irprop+,lm";
  c.rprop_epochs = 100;
  c.ceres_iterations = 10;
  return c;
}

TEST(PatternsCsvTest, CompareFittersRunsOnPatternsEndToEnd) {
  const std::string dir = TempDir("fitters");
  const LabelledPatterns p = TubePatterns(600, 5);
  WriteFileAtomically(dir + "/patterns.csv", PatternsCsv(p));
  const CompareFittersConfig config = TinyPatternsConfig(dir + "/patterns.csv");

  // The split: disjoint, from the file, inputs scaled to the training patterns' box.
  const FitterProblem problem = MakeFitterProblem(config);
  ASSERT_EQ(problem.train.cols(), 300);
  ASSERT_EQ(problem.test.cols(), 100);
  EXPECT_EQ(problem.start.num_neurons(), 20);
  for (int j = 0; j < 20; ++j) {
    // The neurons sit on training patterns in feature space (the training box, padded, scaled
    // to [0, 1]^5), so strictly inside the unit cube.
    const Eigen::VectorXd mu = problem.start.center(j);
    EXPECT_GT(mu.minCoeff(), 0.0);
    EXPECT_LT(mu.maxCoeff(), 1.0);
  }
  int overlap = 0;
  for (int a = 0; a < 300; ++a) {
    for (int b = 0; b < 100; ++b) overlap += problem.train.col(a) == problem.test.col(b);
  }
  EXPECT_EQ(overlap, 0);
  // Each training pattern is one of the file's, with its value.
  for (int a = 0; a < 300; a += 37) {
    bool found = false;
    for (int j = 0; j < p.size() && !found; ++j) {
      found = p.states.col(j) == problem.train.col(a) && p.values(j) == problem.train_values(a);
    }
    EXPECT_TRUE(found) << a;
  }
  // The same seed gives the same split, another seed another one.
  EXPECT_EQ(MakeFitterProblem(config).train, problem.train);
  CompareFittersConfig other = config;
  other.seed = 2;
  EXPECT_NE(MakeFitterProblem(other).train, problem.train);

  const nlohmann::json r = RunCompareFitters(config, dir + "/out");
  ASSERT_EQ(r["fitters"].size(), 2u);
  const double initial = r["initial_test_rmse"].get<double>();
  for (const auto& row : r["fitters"]) {
    // Both fitters improve on the start (the neurons' w = V at 20 patterns) on held-out data.
    EXPECT_LT(row["test_rmse"].get<double>(), 0.7 * initial) << row["fitter"];
  }
  EXPECT_GT(r["test_target_std"].get<double>(), 0.0);
  for (const char* file : {"config.json", "results.json", "comparison.csv", "curves.csv"}) {
    EXPECT_TRUE(std::filesystem::exists(dir + "/out/" + file)) << file;
  }
  std::filesystem::remove_all(dir);
}

TEST(PatternsCsvTest, CompareFittersPatternsErrors) {
  const std::string dir = TempDir("fitters_errors");
  WriteFileAtomically(dir + "/patterns.csv", PatternsCsv(TubePatterns(100, 1)));
  CompareFittersConfig config = TinyPatternsConfig("");
  std::string error;
  EXPECT_FALSE(config.IsValid(&error));
  EXPECT_THAT(error, HasSubstr("problem=patterns needs patterns_file"));
  config.patterns_file = dir + "/patterns.csv";
  EXPECT_THAT([&] { MakeFitterProblem(config); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("has 100 patterns, fewer than train_points + test_points = 400")));
  config.patterns_file = dir + "/missing.csv";
  EXPECT_THAT([&] { MakeFitterProblem(config); },
              ThrowsMessage<std::runtime_error>(HasSubstr("missing.csv")));
  config.placement = "middle";
  EXPECT_FALSE(config.IsValid(&error));
  EXPECT_THAT(error, HasSubstr("placement must be auto, first, evenly-spaced or random"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace vfa::experiments
