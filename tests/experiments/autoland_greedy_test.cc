// The greedy policy's options: greedy_backup=bellman (a terminal test in every decision, also in
// the clones FlyEpisodes flies) and greedy_hold, built by MakeGreedy from a configuration; and
// CrashLimits, which sorts the evaluation's crashes by the target region's edge they miss.

#include <atomic>
#include <cmath>
#include <map>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "autoland/autoland_evaluation.h"
#include "autoland/autoland_value_function.h"
#include "vfa/dynamics/aircraft_dynamics.h"
#include "vfa/dynamics/autoland.h"
#include "vfa/held_action_dynamics.h"
#include "vfa/pattern_value_iteration.h"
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
  GreedyController floored(model, OneNeuronValue(start), "grid-40", 0, ValueReading());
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
  config.bias_aim = "sparse";
  config.aim_share = 1.5;
  EXPECT_THAT([&] { MakeGreedy(config, task, model, OneNeuronValue(start)); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("aim_share is 1.5")));
  config.aim_share = 0.5;
  config.aim_bins = 17;
  EXPECT_THAT([&] { MakeGreedy(config, task, model, OneNeuronValue(start)); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("aim_bins 17")));
  config.aim_bins = 3;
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

TEST(AutolandGreedyTest, SeveralValueFunctionsDecideByTheirMaximumAlsoInClones) {
  // max_a max_k V_k(P+(z, a)) = max_k max_a V_k(P+(z, a)): the greedy over two value functions
  // takes the choice of whichever single greedy reaches the higher value.
  const dynamics::AutolandTask task;
  std::mt19937_64 rng(6);
  std::shared_ptr<const Dynamics> model(dynamics::MakeAircraftDynamics("euler"));
  int second_wins = 0;
  for (int k = 0; k < 20; ++k) {
    const Eigen::VectorXd z = task.SampleStart(&rng);
    const auto va = OneNeuronValue(task.SampleStart(&rng));
    const auto vb = OneNeuronValue(task.SampleStart(&rng));
    GreedyController a(model, va, "grid-40"), b(model, vb, "grid-40"), both(model, va, "grid-40");
    both.AddValueFunction(vb);
    EXPECT_EQ(both.num_value_functions(), 2);
    Eigen::VectorXd xa, xb, x, xc, za, zb;
    a.Act(z, &rng, &xa);
    b.Act(z, &rng, &xb);
    both.Act(z, &rng, &x);
    both.Clone()->Act(z, &rng, &xc);
    model->Step(z, xa, &za);
    model->Step(z, xb, &zb);
    const bool second = vb->Evaluate(zb) > va->Evaluate(za);
    EXPECT_EQ(x, second ? xb : xa) << k;
    EXPECT_EQ(xc, x) << k;
    second_wins += second;
  }
  EXPECT_GT(second_wins, 0);  // both members decide somewhere
  EXPECT_LT(second_wins, 20);
  GreedyController greedy(model, OneNeuronValue(task.SampleStart(&rng)), "grid-40");
  EXPECT_THAT([&] { greedy.AddValueFunction(nullptr); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("AddValueFunction(): null")));
  EXPECT_THAT([&] { greedy.AddValueFunction(std::make_shared<RbfNetwork>(4)); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("has dimension 4")));
  GreedyController floored(model, OneNeuronValue(task.SampleStart(&rng)), "grid-40", 0,
                           ValueReading());
  EXPECT_THAT([&] { floored.AddValueFunction(OneNeuronValue(task.SampleStart(&rng))); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("only for the plain sum")));
}

// With a reading other than the sum, each decision is the grid candidate of the largest
// reading.Value(N(P+(z, a)), D(P+(z, a))), computed here from the network and its density
// network; the geometric reading and the plain sum choose differently somewhere.
TEST(AutolandGreedyTest, TheGreedyReadsVAsTheReadingSaysAlsoInClones) {
  const dynamics::AutolandTask task;
  std::mt19937_64 rng(8);
  std::shared_ptr<const Dynamics> model(dynamics::MakeAircraftDynamics("euler"));
  const Box start = task.options().start_region;
  const Eigen::VectorXd width = start.upper - start.lower;
  auto v = std::make_shared<RbfNetwork>(5);
  v->set_input_scaling(Box(start.lower - width, start.upper + width));
  for (int i = 0; i < 6; ++i) {
    v->AddNeuron(v->ToFeatureSpace(task.SampleStart(&rng)), Eigen::VectorXd::Constant(1, 0.25),
                 std::log(0.3 + 0.1 * i), 0.0);
  }
  ValueReading geometric;
  geometric.kind = ValueReading::Kind::kGeometric;
  geometric.density_exponent = 0.5;
  const RbfNetwork density = DensityNetwork(*v);
  const Eigen::MatrixXd grid = GridActions(model->action_bounds(), 40);
  GreedyController greedy(model, v, "grid-40", 0, geometric), sum(model, v, "grid-40");
  int differ = 0;
  for (int k = 0; k < 20; ++k) {
    const Eigen::VectorXd z = task.SampleStart(&rng);
    double best = -1.0;
    Eigen::VectorXd expected;
    for (int a = 0; a < grid.cols(); ++a) {
      Eigen::VectorXd next;
      model->Step(z, grid.col(a), &next);
      const double d = density.Evaluate(next);
      const double value = std::exp(v->Evaluate(next) / d) * std::sqrt(d);
      if (value > best) {
        best = value;
        expected = grid.col(a);
      }
    }
    Eigen::VectorXd action, plain;
    greedy.Clone()->Act(z, &rng, &action);  // a fresh clone: no previous action
    EXPECT_LT((action - expected).norm(), 1e-12) << "start " << k;
    sum.Clone()->Act(z, &rng, &plain);
    differ += (plain - action).norm() > 1e-12;
  }
  EXPECT_GT(differ, 0);
  EXPECT_THAT([&] { greedy.set_terminal([](CRef, double*) { return false; }, 0.9); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("only for the plain sum")));
  ValueReading bad = geometric;
  bad.density_exponent = -1.0;
  EXPECT_THAT([&] { GreedyController(model, v, "grid-40", 0, bad); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("density_exponent")));
}

// Local networks (local_neurons > 0, from a LocalRbfIndex shared by clones) decide as the whole
// network does: for the plain sum, for two value functions and for a reading with a density.
TEST(AutolandGreedyTest, LocalNetworksDecideAsTheWholeNetworkAlsoInClones) {
  const dynamics::AutolandTask task;
  std::mt19937_64 rng(12);
  std::shared_ptr<const Dynamics> model(dynamics::MakeAircraftDynamics("euler"));
  const Box start = task.options().start_region;
  const Eigen::VectorXd width = start.upper - start.lower;
  auto narrow = [&](int neurons) {
    auto v = std::make_shared<RbfNetwork>(5, RbfNetwork::Shape::kDiagonal);
    v->set_input_scaling(Box(start.lower - width, start.upper + width));
    std::uniform_real_distribution<double> weight(0.1, 1.0);
    for (int i = 0; i < neurons; ++i) {
      v->AddNeuron(v->ToFeatureSpace(task.SampleStart(&rng)), Eigen::VectorXd::Constant(5, 0.02),
                   weight(rng), 0.0);
    }
    return v;
  };
  const auto va = narrow(3000), vb = narrow(3000);
  ValueReading geometric;
  geometric.kind = ValueReading::Kind::kGeometric;
  geometric.density_exponent = 0.5;
  GreedyController whole(model, va, "grid-40"), local(model, va, "grid-40", 1000);
  GreedyController whole2(model, va, "grid-40"), local2(model, va, "grid-40", 1000);
  whole2.AddValueFunction(vb);
  local2.AddValueFunction(vb);
  GreedyController whole_read(model, va, "grid-40", 0, geometric);
  GreedyController local_read(model, va, "grid-40", 1000, geometric);
  int moved = 0;
  for (int k = 0; k < 20; ++k) {
    const Eigen::VectorXd z = task.SampleStart(&rng);
    Eigen::VectorXd expected, action, clone;
    for (auto [w, l] : {std::pair{&whole, &local}, std::pair{&whole2, &local2},
                        std::pair{&whole_read, &local_read}}) {
      w->Clone()->Act(z, &rng, &expected);  // fresh clones: no previous action
      l->Act(z, &rng, &action);
      l->Clone()->Act(z, &rng, &clone);
      l->Reset();
      EXPECT_LT((action - expected).norm(), 1e-12) << "start " << k;
      EXPECT_LT((clone - expected).norm(), 1e-12) << "start " << k;
    }
    moved += (expected - 0.5 * (model->action_bounds().lower + model->action_bounds().upper))
                 .norm() > 1e-9;
  }
  EXPECT_GT(moved, 0);  // the value functions decide, not the fallback to the midpoint
}

// A touchdown state (d_h < 0) in SI units from paper units: km, deg, km/h.
Eigen::VectorXd Touchdown(double dx_km, double alpha_deg, double vx_kmh, double vh_kmh) {
  Eigen::VectorXd z(5);
  z << dx_km * 1000, -1.0, alpha_deg * M_PI / 180, vx_kmh / 3.6, vh_kmh / 3.6;
  return z;
}

TEST(AutolandGreedyTest, AGradedLandingRewardFallsLinearlyFromThePreferredRegionToTheEdge) {
  const dynamics::AutolandTask task;  // target: d_x 0..3 km, alpha 0..30, V_x 0..300, V_h -25..0
  AutolandConfig config;
  auto reward_of = [&](const Eigen::VectorXd& z) {
    double r = -1;
    EXPECT_TRUE(TaskEndings(task, ConfiguredLandingReward(config))(z, &r));
    return r;
  };
  EXPECT_DOUBLE_EQ(reward_of(Touchdown(2.9, 5, 280, -24)), 1.0);  // flat by default
  config.preferred_touchdown_region = "0.5:2.5,0:0,0:30,0:300,-15:0";
  config.edge_landing_reward = 0.5;
  std::string error;
  ASSERT_TRUE(config.IsValid(&error)) << error;
  EXPECT_DOUBLE_EQ(reward_of(Touchdown(1.5, 5, 280, -10)), 1.0);
  // Halfway from 2.5 km to the 3 km edge: 1 - 0.5 * 0.5.
  EXPECT_NEAR(reward_of(Touchdown(2.75, 5, 280, -10)), 0.75, 1e-12);
  // Three quarters of the way from -15 to -25 km/h decides over d_x's half: 1 - 0.5 * 0.75.
  EXPECT_NEAR(reward_of(Touchdown(2.75, 5, 280, -22.5)), 0.625, 1e-12);
  EXPECT_NEAR(reward_of(Touchdown(0.25, 5, 280, -10)), 0.75, 1e-12);  // short of 0.5 km, too
  // alpha's and V_x's preferred ranges are the whole target range: no grading there.
  EXPECT_DOUBLE_EQ(reward_of(Touchdown(1.5, 29.9, 299, -10)), 1.0);
  EXPECT_DOUBLE_EQ(reward_of(Touchdown(3.5, 5, 280, -10)), 0.0);  // crashed: outside the region
  double r = -1;
  Eigen::VectorXd airborne = Touchdown(2.75, 5, 280, -10);
  airborne[1] = 100;
  EXPECT_FALSE(TaskEndings(task, ConfiguredLandingReward(config))(airborne, &r));

  config.preferred_touchdown_region = "0:3.5,0:0,0:30,0:300,-15:0";
  EXPECT_FALSE(config.IsValid(&error));
  EXPECT_THAT(error, HasSubstr("preferred_touchdown_region"));
  config.preferred_touchdown_region = "0:2";
  EXPECT_FALSE(config.IsValid(&error));
  EXPECT_THAT(error, HasSubstr("preferred_touchdown_region"));
  config.preferred_touchdown_region = "0.5:2.5,0:0,0:30,0:300,-15:0";
  config.edge_landing_reward = 1.5;
  EXPECT_FALSE(config.IsValid(&error));
  EXPECT_THAT(error, HasSubstr("edge_landing_reward is 1.5"));
}

TEST(AutolandGreedyTest, TheVetoGreedyNeverStepsIntoAFailureThatPlainVPrefers) {
  const dynamics::AutolandTask task;
  std::shared_ptr<const Dynamics> model(dynamics::MakeAircraftDynamics("euler"));
  // 5 m up, 4 km out (beyond the target region's 3 km), sinking: some of the 36 grid actions
  // touch down next step (a crash), the others stay in the air.
  Eigen::VectorXd z = Touchdown(4.0, 5, 280, -18);
  z[1] = 5.0;
  AutolandConfig config;
  const Eigen::MatrixXd grid = GridActions(model->action_bounds(), 40);  // grid-40: 6 x 6
  Eigen::VectorXd crash_successor;
  int crashes = 0;
  for (int a = 0; a < grid.cols(); ++a) {
    Eigen::VectorXd next;
    model->Step(z, grid.col(a), &next);
    if (task.Classify(next, 1) == dynamics::AutolandOutcome::kCrashed) {
      ++crashes;
      crash_successor = next;
    }
  }
  ASSERT_GT(crashes, 0);
  ASSERT_LT(crashes, grid.cols());
  // A value function that rewards exactly that crash: plain eq. 3 flies into it.
  const auto v = OneNeuronValue(crash_successor);
  std::mt19937_64 rng(5);
  auto outcome_of = [&](const std::string& backup) {
    config.greedy_backup = backup;
    Eigen::VectorXd action, next;
    MakeGreedy(config, task, model, v)->Act(z, &rng, &action);
    model->Step(z, action, &next);
    return task.Classify(next, 1);
  };
  EXPECT_EQ(outcome_of("value"), dynamics::AutolandOutcome::kCrashed);
  EXPECT_EQ(outcome_of("veto"), dynamics::AutolandOutcome::kInFlight);
  double reward = -1;
  EXPECT_TRUE(TaskFailures(task)(crash_successor, &reward));
  EXPECT_EQ(reward, 0.0);
  EXPECT_FALSE(TaskFailures(task)(Touchdown(1.5, 5, 280, -10), &reward));  // a landing goes on
  config.greedy_backup = "veto";
  config.value_average = "normalized";
  std::string error;
  EXPECT_FALSE(config.IsValid(&error));
  EXPECT_THAT(error, HasSubstr("greedy_backup=veto needs value_average=sum"));
}

// Touchdowns in paper units (km, km, deg, km/h, km/h) as an episode's final SI state.
dynamics::AutolandEpisode EndingAt(dynamics::AutolandOutcome outcome, double d_x_km,
                                   double d_h_km, double alpha_deg, double v_x_kmh,
                                   double v_h_kmh) {
  dynamics::AutolandEpisode e;
  e.outcome = outcome;
  e.steps = 100;
  e.final_state = (Eigen::VectorXd(5) << 1000.0 * d_x_km, 1000.0 * d_h_km,
                   alpha_deg * M_PI / 180.0, v_x_kmh / 3.6, v_h_kmh / 3.6)
                      .finished();
  e.start_state = e.final_state;
  return e;
}

TEST(AutolandGreedyTest, CrashLimitsCountTheTargetRegionEdgesEachCrashMisses) {
  using dynamics::AutolandOutcome;
  const dynamics::AutolandTask task;
  const std::vector<dynamics::AutolandEpisode> episodes = {
      // A gentle touchdown 0.5 km before the region (d_x above its 3 km).
      EndingAt(AutolandOutcome::kCrashed, 3.5, -0.001, 12.0, 270.0, -10.0),
      // Nose down, too fast and too hard: three limits at once.
      EndingAt(AutolandOutcome::kCrashed, 1.0, -0.002, -2.0, 320.0, -40.0),
      // Neither a landing nor an overshoot counts, whatever its state.
      EndingAt(AutolandOutcome::kLanded, 1.5, -0.001, 12.0, 270.0, -10.0),
      EndingAt(AutolandOutcome::kOvershoot, -0.05, 0.2, 5.0, 350.0, -200.0)};
  for (int i = 0; i < 2; ++i) {
    ASSERT_EQ(task.Classify(episodes[i].final_state, 100), AutolandOutcome::kCrashed) << i;
  }
  ASSERT_EQ(task.Classify(episodes[2].final_state, 100), AutolandOutcome::kLanded);

  const nlohmann::json c = CrashLimits(episodes, task);
  EXPECT_EQ(c["crashed"], 2);
  const std::map<std::string, int> expected = {{"d_x_low", 0},   {"d_x_high", 1},
                                               {"alpha_low", 1}, {"alpha_high", 0},
                                               {"v_x_low", 0},   {"v_x_high", 1},
                                               {"v_h_low", 1},   {"v_h_high", 0}};
  for (const auto& [key, n] : expected) EXPECT_EQ(c[key], n) << key;
  EXPECT_EQ(c.size(), expected.size() + 2);  // the counts, "crashed" and "limits"
  EXPECT_NEAR(c["limits"]["d_x"][1].get<double>(), 3.0, 1e-12);
  EXPECT_NEAR(c["limits"]["v_h"][0].get<double>(), -25.0, 1e-12);

  const std::string line = CrashLimitsLine(c);
  EXPECT_THAT(line, HasSubstr("crashes (2)"));
  EXPECT_THAT(line, HasSubstr("d_x > 3 km 1"));
  EXPECT_THAT(line, HasSubstr("alpha < 0 deg 1"));
  EXPECT_THAT(line, HasSubstr("V_x > 300 km/h 1"));
  EXPECT_THAT(line, HasSubstr("V_h < -25 km/h 1"));
  EXPECT_THAT(line, ::testing::Not(HasSubstr("d_x < 0")));
  EXPECT_EQ(CrashLimitsLine(CrashLimits({episodes[2], episodes[3]}, task)), "");
}

}  // namespace
}  // namespace vfa::experiments
