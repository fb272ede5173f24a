// Euler vs CVODE findings for docs/dynamics.md (printed, not asserted small: the issue asks for
// them as findings). Run: build-dyn/bin/euler_vs_cvode_test
#include <cmath>
#include <algorithm>
#include <cstdio>
#include <vector>
#include <random>

#include <gtest/gtest.h>

#include "vfa/dynamics/autoland_episodes.h"

namespace vfa {
namespace {

using dynamics::AircraftDynamics;
using dynamics::AircraftIntegrator;

AircraftDynamics Make(AircraftIntegrator integrator) {
  AircraftDynamics::Options options;
  options.integrator = integrator;
  return AircraftDynamics(options);
}

TEST(EulerVsCvodeTest, OneStepAndOpenLoopDifferences) {
  const AircraftDynamics euler = Make(AircraftIntegrator::kEuler);
  const AircraftDynamics cvode = Make(AircraftIntegrator::kCvode);
  dynamics::AutolandRunOptions options;
  options.runs = 100;
  options.num_traces = 100;
  const dynamics::AutolandSummary summary = dynamics::RunAutolandEpisodes(options);
  Eigen::VectorXd worst = Eigen::VectorXd::Zero(5);
  double worst_touchdown_shift = 0.0;
  double mean_touchdown_shift = 0.0;
  int open_loop_landed = 0;
  std::vector<double> height_differences;
  std::vector<double> sink_differences;
  for (const dynamics::AutolandEpisode& episode : summary.traces) {
    // One step from identical states along the Euler-flown reference trajectories.
    for (int t = 0; t < episode.steps; ++t) {
      Eigen::VectorXd a;
      Eigen::VectorXd b;
      euler.Step(episode.states.col(t), episode.actions.col(t), &a);
      cvode.Step(episode.states.col(t), episode.actions.col(t), &b);
      worst = worst.cwiseMax((a - b).cwiseAbs());
      height_differences.push_back(std::abs(a[1] - b[1]));
      sink_differences.push_back(std::abs(a[4] - b[4]));
    }
    // Open loop: Euler's actions replayed through CVODE from the same start.
    Eigen::VectorXd z = episode.states.col(0);
    const dynamics::AutolandTask task;
    dynamics::AutolandOutcome outcome = dynamics::AutolandOutcome::kInFlight;
    for (int t = 0; t < episode.steps && outcome == dynamics::AutolandOutcome::kInFlight; ++t) {
      Eigen::VectorXd next;
      cvode.Step(z, episode.actions.col(t), &next);
      z = next;
      outcome = task.Classify(z, t + 1);
    }
    // Continue with the last action until touchdown, to locate it.
    for (int t = episode.steps; t < 2000 && outcome == dynamics::AutolandOutcome::kInFlight &&
                                z.allFinite() && z[1] > 0; ++t) {
      Eigen::VectorXd next;
      cvode.Step(z, episode.actions.col(episode.steps - 1), &next);
      z = next;
      outcome = task.Classify(z, 1);
    }
    if (outcome == dynamics::AutolandOutcome::kLanded) ++open_loop_landed;
    const double shift = std::abs(z[0] - episode.final_state[0]);
    if (std::isfinite(shift)) {
      worst_touchdown_shift = std::max(worst_touchdown_shift, shift);
      mean_touchdown_shift += shift / summary.traces.size();
    }
  }
  std::printf("[ finding  ] one step, euler vs cvode, over the reference/euler trajectories of "
              "100 seeded starts: max |delta| d_x %.3g m, d_h %.3g m, alpha %.3g rad, V_x %.3g m/s, "
              "V_h %.3g m/s\n", worst[0], worst[1], worst[2], worst[3], worst[4]);
  auto quantile = [](std::vector<double> values, double q) {
    std::sort(values.begin(), values.end());
    return values[static_cast<size_t>(q * static_cast<double>(values.size() - 1))];
  };
  std::printf("[ finding  ] one step, |delta d_h| median %.3g m, 99%% %.3g m; |delta V_h| median "
              "%.3g m/s, 99%% %.3g m/s (the maxima occur at the fast, pitching-up start)\n",
              quantile(height_differences, 0.5), quantile(height_differences, 0.99),
              quantile(sink_differences, 0.5), quantile(sink_differences, 0.99));
  std::printf("[ finding  ] open loop (euler's actions replayed through cvode): %d of 100 land; "
              "d_x at the end moves by %.3g km on average, %.3g km at most\n",
              open_loop_landed, mean_touchdown_shift / 1e3, worst_touchdown_shift / 1e3);
  SUCCEED();
}

TEST(EulerVsCvodeTest, ClosedLoop) {
  dynamics::AutolandRunOptions options;
  options.runs = 200;
  options.num_traces = 0;
  const dynamics::AutolandSummary euler = dynamics::RunAutolandEpisodes(options);
  options.integrator = "cvode";
  const dynamics::AutolandSummary cvode = dynamics::RunAutolandEpisodes(options);
  std::printf("[ finding  ] closed loop, reference controller, 200 runs seed 1:\n euler: %s cvode: %s",
              euler.BriefReport().c_str(), cvode.BriefReport().c_str());
  // The reference controller must not depend on Euler's particular error: with a flare tuned
  // to the edge of Euler's semi-implicit update, cvode landed only 147 of these 200.
  EXPECT_GE(euler.success_rate, 0.95);
  EXPECT_GE(cvode.success_rate, 0.95);
}

}  // namespace
}  // namespace vfa
