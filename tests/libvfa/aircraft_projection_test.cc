// A small learned P+ / P- pair of the autoland aircraft: P- must invert P+ on held-out data.

#include <cmath>
#include <memory>

#include <gtest/gtest.h>

#include "vfa/dynamics/aircraft_controllers.h"
#include "vfa/dynamics/aircraft_dynamics.h"
#include "vfa/dynamics/autoland.h"
#include "vfa/forward_exploration.h"
#include "vfa/learned_projection.h"
#include "vfa/solvers/rprop_trainer.h"

namespace vfa {
namespace {

using dynamics::AircraftStateToPaperUnits;

TransitionDataset ExploreAircraft(const dynamics::AircraftDynamics& model, int count,
                                  std::uint64_t seed) {
  const dynamics::AutolandTask task;
  auto controller = std::make_shared<dynamics::ReferenceController>(model.model());
  TransitionDataset data(5, 2, model.time_step(), model.action_bounds());
  ForwardExplorationOptions options;
  options.num_transitions = count;
  options.seed = seed;
  options.actions_per_state = 3;
  options.explore_every = 5;
  options.record_policy_steps = false;
  const ForwardExplorationSummary summary = ExploreAlongEpisodes(
      model,
      [&](Rng* rng) {
        controller->Reset();
        return task.SampleStart(rng);
      },
      [&](CRef state, Rng* rng, Eigen::VectorXd* action) { controller->Act(state, rng, action); },
      [&](CRef state, int steps) {
        return task.Classify(state, steps) != dynamics::AutolandOutcome::kInFlight;
      },
      options, &data);
  EXPECT_TRUE(summary.complete) << summary.message;
  return data;
}

TEST(AircraftProjectionTest, LearnedInverseInvertsLearnedForwardOnHeldOutData) {
  const dynamics::AircraftDynamics model;
  const TransitionDataset train = ExploreAircraft(model, 3000, 1);
  const TransitionDataset test = ExploreAircraft(model, 1000, 2);
  ProjectionNetwork::TrainingOptions options;
  options.hidden_layers = {24};
  solvers::RpropTrainer::Options rprop;
  rprop.max_iterations = 300;
  const solvers::RpropTrainer trainer(rprop);
  const LearnedProjection learned(
      ProjectionNetwork::Train(train, ProjectionNetwork::Direction::kForward, options, trainer, nullptr),
      ProjectionNetwork::Train(train, ProjectionNetwork::Direction::kInverse, options, trainer, nullptr));
  Eigen::VectorXd successor, recovered;
  Eigen::VectorXd sum_sq = Eigen::VectorXd::Zero(5);
  for (int i = 0; i < test.size(); ++i) {
    learned.Step(test.states().col(i), test.actions().col(i), &successor);
    ASSERT_TRUE(learned.StepBack(successor, test.actions().col(i), &recovered).ok);
    sum_sq += AircraftStateToPaperUnits(recovered - test.states().col(i)).array().square().matrix();
  }
  const Eigen::VectorXd rmse = (sum_sq / test.size()).cwiseSqrt();
  // The stated consistency for this small model (3000 transitions, 24 neurons, 300 epochs):
  // RMSE of |P-(P+(z, a), a) - z| per dimension below 1% of the landing region's range
  // (docs/learned_projections.md) for the positions and V_x, and below 2% for alpha and V_h,
  // which the small network fits worst (the full-size command's numbers are in the doc).
  const Eigen::VectorXd limit = (Eigen::VectorXd(5) << 0.3, 0.08, 0.8, 8.0, 6.0).finished();
  for (int k = 0; k < 5; ++k) {
    EXPECT_LT(rmse(k), limit(k)) << "dimension " << k << " (paper units)";
  }
  std::printf("consistency RMSE (paper units): %g %g %g %g %g\n", rmse(0), rmse(1), rmse(2),
              rmse(3), rmse(4));
}

}  // namespace
}  // namespace vfa
