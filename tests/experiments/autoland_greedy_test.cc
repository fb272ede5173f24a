// The greedy policy's options: greedy_backup=bellman (a terminal test in every decision, also in
// the clones FlyEpisodes flies) and greedy_hold, built by MakeGreedy from a configuration.

#include <atomic>
#include <memory>
#include <random>
#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "autoland/autoland_evaluation.h"
#include "vfa/dynamics/aircraft_dynamics.h"
#include "vfa/dynamics/autoland.h"
#include "vfa/held_action_dynamics.h"
#include "vfa/rbf_network.h"

namespace vfa::experiments {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

// One neuron at `at`, in the feature space of table 1's start region widened by its width on
// each side: V > 0 wherever the greedy looks from a start.
std::shared_ptr<const RbfNetwork> OneNeuronValue(const Eigen::VectorXd& at) {
  const Box start = dynamics::AutolandTask().options().start_region;
  const Eigen::VectorXd width = start.upper - start.lower;
  auto v = std::make_shared<RbfNetwork>(5);
  v->set_input_scaling(Box(start.lower - width, start.upper + width));
  v->AddNeuron(v->ToFeatureSpace(at), Eigen::VectorXd::Constant(1, 0.3), 1.0, 0.0);
  return v;
}

TEST(AutolandGreedyTest, TheTerminalTestDecidesInEveryCloneAndIsRefusedWithADensityFloor) {
  const dynamics::AutolandTask task;
  std::mt19937_64 rng(3);
  const Eigen::VectorXd start = task.SampleStart(&rng);
  std::shared_ptr<const Dynamics> model(dynamics::MakeAircraftDynamics("euler"));
  GreedyController greedy(model, OneNeuronValue(start), "grid-40");
  auto calls = std::make_shared<std::atomic<int>>(0);
  greedy.set_terminal(
      [calls](CRef, double* reward) {
        ++*calls;
        *reward = 0.0;
        return false;
      },
      0.99);
  const std::unique_ptr<dynamics::AircraftController> clone = greedy.Clone();
  Eigen::VectorXd action;
  clone->Act(start, &rng, &action);
  EXPECT_EQ(calls->load(), 36);  // one test per candidate of the 6 x 6 grid
  EXPECT_TRUE(model->action_bounds().Contains(action));
  greedy.set_terminal(nullptr, 1.0);
  greedy.Clone()->Act(start, &rng, &action);
  EXPECT_EQ(calls->load(), 36);
  GreedyController floored(model, OneNeuronValue(start), "grid-40", 0, 1.0);
  EXPECT_THAT([&] { floored.set_terminal([](CRef, double*) { return false; }, 0.9); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("GreedyController::set_terminal()")));
}

TEST(AutolandGreedyTest, MakeGreedyChecksTheConfigurationAndHoldsTheAction) {
  const dynamics::AutolandTask task;
  std::mt19937_64 rng(4);
  const Eigen::VectorXd start = task.SampleStart(&rng);
  std::shared_ptr<const Dynamics> model(dynamics::MakeAircraftDynamics("euler"));
  AutolandConfig config;
  config.greedy_hold = 0;
  EXPECT_THAT([&] { MakeGreedy(config, task, model, OneNeuronValue(start)); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("MakeGreedy(): greedy_hold is 0")));
  config.greedy_hold = 1;
  config.bias_aim = "centre";
  EXPECT_THAT([&] { MakeGreedy(config, task, model, OneNeuronValue(start)); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("bias_aim is 'centre'")));
  // With greedy_hold=3 the greedy decides on V three held steps ahead: the same action as a
  // one-step greedy over HeldActionDynamics(P+, 3), and not always the one-step choice.
  config.bias_aim = "region";
  const Box region = task.options().start_region;
  const auto v = OneNeuronValue(0.5 * (region.lower + region.upper));
  config.greedy_hold = 3;
  const std::unique_ptr<GreedyController> held = MakeGreedy(config, task, model, v);
  config.greedy_hold = 1;
  const std::unique_ptr<GreedyController> one = MakeGreedy(config, task, model, v);
  GreedyController reference(std::make_shared<HeldActionDynamics>(*model, 3), v, "grid-40");
  int differ = 0;
  for (int k = 0; k < 20; ++k) {
    const Eigen::VectorXd z = task.SampleStart(&rng);
    Eigen::VectorXd a, b, c;
    held->Act(z, &rng, &a);
    reference.Act(z, &rng, &b);
    one->Act(z, &rng, &c);
    EXPECT_EQ(a, b) << k;
    differ += a != c;
  }
  EXPECT_GT(differ, 0);
}

}  // namespace
}  // namespace vfa::experiments
