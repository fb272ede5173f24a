#include "ablate/ablation.h"

#include <set>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "vfa/statistics.h"

namespace vfa::experiments {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

TEST(AblationTest, ParsesGridAxesAndRejectsMalformedOnes) {
  const GridAxis axis = ParseGridAxis("fitter=irprop+,ceres-lm");
  EXPECT_EQ(axis.key, "fitter");
  EXPECT_EQ(axis.values, (std::vector<std::string>{"irprop+", "ceres-lm"}));
  EXPECT_EQ(ParseGridAxis("argmax=nlopt:LD_SLSQP,gradient=inexact|candidates-40").values,
            (std::vector<std::string>{"nlopt:LD_SLSQP,gradient=inexact", "candidates-40"}));
  EXPECT_THAT([] { ParseGridAxis("fitter"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("--grid 'fitter': expected key=")));
  EXPECT_THAT([] { ParseGridAxis("fitter=a,,b"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("empty value")));
  EXPECT_THAT([] { FindAblatableExperiment("chess"); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("unknown experiment 'chess'")));
}

TEST(AblationTest, ExpandsEveryCombinationTimesSeedsAndShardsPartitionIt) {
  const std::vector<GridAxis> axes = {{"a", {"1", "2", "3"}}, {"b", {"x", "y"}}};
  const std::vector<PlannedRun> runs = ExpandGrid(axes, 2, 5);
  ASSERT_EQ(runs.size(), 12u);
  EXPECT_EQ(runs[0].assignment, (std::vector<std::pair<std::string, std::string>>{{"a", "1"}, {"b", "x"}}));
  EXPECT_EQ(runs[1].seed, 6u);
  EXPECT_EQ(runs[2].assignment[1].second, "y");  // the last axis varies fastest
  EXPECT_EQ(runs[11].assignment[0].second, "3");
  std::set<std::string> ids;
  for (const PlannedRun& run : runs) ids.insert(run.id);
  EXPECT_EQ(ids.size(), runs.size());
  // Shards are disjoint and together the whole sweep.
  std::multiset<int> covered;
  for (int shard = 0; shard < 5; ++shard) {
    for (const PlannedRun& run : SelectShard(runs, shard, 5)) covered.insert(run.index);
  }
  EXPECT_EQ(covered.size(), runs.size());
  EXPECT_EQ(std::set<int>(covered.begin(), covered.end()).size(), runs.size());
  EXPECT_EQ(ParseShard("1/3"), (std::pair<int, int>{1, 3}));
  EXPECT_THROW(ParseShard("3/3"), std::invalid_argument);
  EXPECT_THROW(ParseShard("1-3"), std::invalid_argument);
}

TEST(AblationTest, AggregatesSeedsIntoMeanSpreadPooledIntervalAndBest) {
  const std::vector<GridAxis> axes = {{"fitter", {"a", "b"}}};
  const std::vector<PlannedRun> runs = ExpandGrid(axes, 2, 1);
  auto metrics = [](long successes, long trials) {
    RunMetrics m;
    m.successes = successes;
    m.trials = trials;
    m.success_rate = static_cast<double>(successes) / trials;
    m.outcomes = {{"landed", successes}, {"crashed", trials - successes}};
    return m;
  };
  std::map<std::string, RunMetrics> finished = {
      {runs[0].id, metrics(8, 10)}, {runs[1].id, metrics(6, 10)}, {runs[2].id, metrics(9, 10)}};
  const AblatableExperiment autoland = FindAblatableExperiment("autoland");
  const std::vector<CombinationRow> rows = Aggregate(autoland, runs, finished);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].seeds, 2);
  EXPECT_DOUBLE_EQ(*rows[0].mean_success, 0.7);
  EXPECT_NEAR(*rows[0].spread, std::sqrt(0.02), 1e-12);  // sample sd of 0.8 and 0.6
  EXPECT_EQ(rows[0].successes, 14);
  EXPECT_EQ(rows[0].trials, 20);
  EXPECT_DOUBLE_EQ(*rows[0].ci95_low, WilsonInterval95(14, 20).lower);
  EXPECT_EQ(rows[0].outcomes.at("crashed"), 6);
  EXPECT_EQ(rows[1].seeds, 1);  // one seed not finished
  EXPECT_FALSE(rows[1].spread.has_value());
  EXPECT_TRUE(rows[1].best);
  EXPECT_FALSE(rows[0].best);
  EXPECT_THAT(AblationMarkdown(axes, rows), HasSubstr("| b | 1 | 0.9 |"));
}

TEST(AblationTest, ReadsMetricsOfEachResultsLayout) {
  const nlohmann::json demo = {{"test_rmse_final", 0.01}, {"neurons_final", 30}, {"seconds", 2.0}};
  EXPECT_DOUBLE_EQ(*ExtractMetrics("demo", demo).fit_error, 0.01);
  const nlohmann::json modes = {
      {"static", {{"successes", 90}, {"trials", 100}, {"outcomes", {{"collision", 10}}}}},
      {"dynamic", {{"successes", 70}, {"trials", 100}, {"outcomes", {{"collision", 30}}}}},
      {"timing", {{"training_seconds", 12.5}}},
      {"training", {{"neurons_final", 94}, {"rmse_final", 0.1}}}};
  const RunMetrics pooled = ExtractMetrics("pathplan", modes);
  EXPECT_EQ(pooled.successes, 160);
  EXPECT_EQ(pooled.trials, 200);
  EXPECT_EQ(pooled.outcomes.at("collision"), 40);
  EXPECT_DOUBLE_EQ(*pooled.success_rate, 0.8);
  EXPECT_DOUBLE_EQ(*pooled.training_seconds, 12.5);  // nested keys
  EXPECT_DOUBLE_EQ(*pooled.neurons, 94);
  EXPECT_DOUBLE_EQ(*pooled.fit_error, 0.1);
  EXPECT_FALSE(pooled.decision_seconds.has_value());
}

}  // namespace
}  // namespace vfa::experiments
