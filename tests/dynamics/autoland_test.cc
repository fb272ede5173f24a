#include "vfa/dynamics/autoland_episodes.h"

#include <cstdio>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "vfa/statistics.h"

namespace vfa {
namespace {

using dynamics::AutolandOutcome;
using dynamics::AutolandRunOptions;
using dynamics::AutolandSummary;
using ::testing::HasSubstr;
using ::testing::StartsWith;
using ::testing::ThrowsMessage;

TEST(AutolandTest, ReferenceControllerLandsWithEuler) {
  AutolandRunOptions options;
  options.runs = 1000;  // the count; about 0.6 s in Release
  options.seed = 1;
  const AutolandSummary summary = dynamics::RunAutolandEpisodes(options);
  std::printf("[ finding  ] reference/euler 1000 runs seed 1:\n%s", summary.BriefReport().c_str());
  EXPECT_GE(summary.success_rate, 0.95);
  EXPECT_EQ(summary.runs, 1000);
  int total = 0;
  for (const auto& [name, count] : summary.outcomes) total += count;
  EXPECT_EQ(total, 1000);
  EXPECT_LE(summary.wilson_lower, summary.success_rate);
  EXPECT_GE(summary.wilson_upper, summary.success_rate);
}

TEST(AutolandTest, RandomActionsNeverLand) {
  AutolandRunOptions options;
  options.controller = "random";
  options.runs = 1000;
  const AutolandSummary summary = dynamics::RunAutolandEpisodes(options);
  std::printf("[ finding  ] random/euler 1000 runs seed 1:\n%s", summary.BriefReport().c_str());
  EXPECT_LE(summary.successes, 2);  // "almost never"
}

TEST(AutolandTest, ConstantActionAndTracesInPaperUnits) {
  AutolandRunOptions options;
  options.controller = "constant";
  options.constant_action_paper = Eigen::Vector2d(500.0, 0.0);  // 500 kN, 0 deg/step
  options.runs = 5;
  options.num_traces = 2;
  const AutolandSummary summary = dynamics::RunAutolandEpisodes(options);
  ASSERT_EQ(summary.traces.size(), 2u);
  const dynamics::AutolandEpisode& episode = summary.traces[0];
  EXPECT_EQ(episode.states.cols(), episode.steps + 1);
  EXPECT_NE(episode.outcome, AutolandOutcome::kInFlight);
  const std::string csv = dynamics::AutolandEpisodeCsv(episode);
  EXPECT_THAT(csv, StartsWith("t,d_x_km,d_h_km,alpha_deg,v_x_kmh,v_h_kmh,p_kn,r_deg\n0,"));
  EXPECT_THAT(csv, HasSubstr(",500,0\n"));
}

TEST(AutolandTest, SameSeedSameSummary) {
  AutolandRunOptions options;
  options.runs = 20;
  options.controller = "random";
  const AutolandSummary a = dynamics::RunAutolandEpisodes(options);
  const AutolandSummary b = dynamics::RunAutolandEpisodes(options);
  EXPECT_EQ(a.outcomes, b.outcomes);
  EXPECT_EQ(a.traces[0].states, b.traces[0].states);
  options.seed = 2;
  EXPECT_NE(dynamics::RunAutolandEpisodes(options).traces[0].states.col(0), a.traces[0].states.col(0));
}

TEST(AutolandTest, ClassifiesEndings) {
  const dynamics::AutolandTask task;
  // Touchdown at d_x 1 km, alpha 10 deg, 250 km/h, -10 km/h: landed.
  const Eigen::VectorXd landed =
      dynamics::AircraftStateFromPaperUnits((Eigen::VectorXd(5) << 1.0, -0.001, 10, 250, -10).finished());
  EXPECT_EQ(task.Classify(landed, 100), AutolandOutcome::kLanded);
  Eigen::VectorXd crashed = landed;
  crashed[dynamics::kVh] = -10.0;  // -36 km/h
  EXPECT_EQ(task.Classify(crashed, 100), AutolandOutcome::kCrashed);
  Eigen::VectorXd overshoot = landed;
  overshoot[dynamics::kDh] = 100.0;
  overshoot[dynamics::kDx] = -1.0;
  EXPECT_EQ(task.Classify(overshoot, 100), AutolandOutcome::kOvershoot);
  Eigen::VectorXd high = overshoot;
  high[dynamics::kDx] = 1000.0;
  high[dynamics::kDh] = 13000.0;
  EXPECT_EQ(task.Classify(high, 100), AutolandOutcome::kLeftStateBox);
  high[dynamics::kDh] = 1000.0;
  EXPECT_EQ(task.Classify(high, 1000), AutolandOutcome::kStepLimit);
  high[0] = std::nan("");
  EXPECT_EQ(task.Classify(high, 1), AutolandOutcome::kNonFinite);
}

TEST(AutolandTest, WilsonIntervalAndBadOptions) {
  const Interval wilson = WilsonInterval95(998, 1000);
  EXPECT_NEAR(wilson.lower, 0.99278, 1e-4);  // standard Wilson 95% interval for 998/1000
  EXPECT_NEAR(wilson.upper, 0.99945, 1e-4);
  AutolandRunOptions options;
  options.integrator = "rk4";
  EXPECT_THAT([&] { dynamics::RunAutolandEpisodes(options); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("integrator is 'rk4'")));
  options.integrator = "euler";
  options.controller = "pilot";
  EXPECT_THAT([&] { dynamics::RunAutolandEpisodes(options); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("controller is 'pilot'")));
}

}  // namespace
}  // namespace vfa
