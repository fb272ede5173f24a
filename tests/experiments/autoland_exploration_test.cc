// The exploration modes of vfa autoland besides backward exploration (docs/autoland.md):
// labelling landed episodes (eq. 2 forwards), the epsilon-noisy controller, the training starts,
// and the forward / combined modes end to end on a reduced configuration.

#include "autoland/autoland_exploration.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "autoland/autoland.h"
#include "autoland/autoland_evaluation.h"
#include "autoland_reduced_defaults.h"
#include "common/patterns_csv.h"
#include "vfa/dynamics/aircraft_dynamics.h"
#include "vfa/rbf_network.h"

namespace vfa::experiments {
namespace {

using dynamics::AutolandEpisode;
using dynamics::AutolandOutcome;

AutolandEpisode Traced(AutolandOutcome outcome, int steps, double first) {
  AutolandEpisode e;
  e.outcome = outcome;
  e.steps = steps;
  e.states.resize(5, steps + 1);
  for (int t = 0; t <= steps; ++t) e.states.col(t).setConstant(first + t);
  e.actions = Eigen::MatrixXd::Zero(2, steps);
  return e;
}

TEST(AutolandExplorationTest, LabelsLandedEpisodesWithGammaToTheStepsToTouchdown) {
  const std::vector<AutolandEpisode> episodes = {
      Traced(AutolandOutcome::kLanded, 3, 10.0), Traced(AutolandOutcome::kCrashed, 5, 0.0),
      Traced(AutolandOutcome::kLanded, 2, 20.0)};
  const LabelledPatterns p = LabelLandedEpisodes(episodes, 0.9, 1, 7);
  ASSERT_EQ(p.size(), 4 + 3);  // Both landed episodes, touchdown state included; not the crash.
  for (int j = 0; j < p.size(); ++j) {
    const bool first = p.trajectory(j) == 7;
    EXPECT_TRUE(first || p.trajectory(j) == 9) << j;
    const int steps = first ? 3 : 2;
    const double base = first ? 10.0 : 20.0;
    // State t of the episode is (base + t) and lies steps - t steps before touchdown.
    EXPECT_EQ(p.states(0, j), base + steps - p.steps(j));
    EXPECT_DOUBLE_EQ(p.values(j), std::pow(0.9, p.steps(j)));
  }
  const LabelledPatterns every2 = LabelLandedEpisodes(episodes, 0.9, 2, 0);
  EXPECT_EQ(every2.size(), 2 + 2);  // k = 0, 2 of each.
  for (int j = 0; j < every2.size(); ++j) EXPECT_EQ(every2.steps(j) % 2, 0);
  // Untraced episodes add nothing.
  AutolandEpisode untraced;
  untraced.outcome = AutolandOutcome::kLanded;
  untraced.steps = 100;
  EXPECT_EQ(LabelLandedEpisodes({untraced}, 0.9, 1, 0).size(), 0);
  EXPECT_THROW(LabelLandedEpisodes(episodes, 0.0, 1, 0), std::invalid_argument);
  EXPECT_THROW(LabelLandedEpisodes(episodes, 0.9, 0, 0), std::invalid_argument);
}

TEST(AutolandExplorationTest, VisitedLabelsAddTheFailedEpisodesAtZeroAfterTheFailedLevel) {
  const std::vector<AutolandEpisode> episodes = {
      Traced(AutolandOutcome::kLanded, 3, 10.0), Traced(AutolandOutcome::kCrashed, 5, 0.0),
      Traced(AutolandOutcome::kOvershoot, 2, 30.0)};
  const LabelledPatterns p = LabelLandedEpisodes(episodes, 0.9, 1, 0, 100);
  ASSERT_EQ(p.size(), 4 + 6 + 3);  // Every state of every episode.
  int failed = 0;
  for (int j = 0; j < p.size(); ++j) {
    const int e = p.trajectory(j);
    const int last = e == 0 ? 3 : (e == 1 ? 5 : 2);
    const double base = e == 0 ? 10.0 : (e == 1 ? 0.0 : 30.0);
    if (e == 0) {  // Landed: as without failed_level.
      EXPECT_EQ(p.states(0, j), base + last - p.steps(j));
      EXPECT_DOUBLE_EQ(p.values(j), std::pow(0.9, p.steps(j)));
    } else {  // Failed: V = 0, level 100 + steps to the episode's last state.
      ++failed;
      EXPECT_GE(p.steps(j), 100);
      EXPECT_EQ(p.states(0, j), base + last - (p.steps(j) - 100));
      EXPECT_EQ(p.values(j), 0.0);
    }
  }
  EXPECT_EQ(failed, 9);
  // record_every thins the failed episodes by their steps to the end, as the landed ones.
  const LabelledPatterns every2 = LabelLandedEpisodes(episodes, 0.9, 2, 0, 100);
  EXPECT_EQ(every2.size(), 2 + 3 + 2);
}

TEST(AutolandExplorationTest, LabelsRealLandingsOfTheReferenceController) {
  const dynamics::AutolandTask task;
  const auto truth = dynamics::MakeAircraftDynamics("euler");
  const dynamics::ReferenceController reference(truth->model());
  const auto starts = TrainingStarts(task, 4, 3);
  const auto episodes = FlyEpisodes(*truth, task, reference, starts, 3, 1, 4, "reference");
  int expected = 0;
  for (const AutolandEpisode& e : episodes) {
    if (e.outcome == AutolandOutcome::kLanded) expected += e.steps + 1;
  }
  ASSERT_GT(expected, 0);
  const LabelledPatterns p = LabelLandedEpisodes(episodes, 0.985, 1, 0);
  ASSERT_EQ(p.size(), expected);
  for (int j = 0; j < p.size(); ++j) {
    const AutolandEpisode& e = episodes[p.trajectory(j)];
    EXPECT_EQ(p.states.col(j), e.states.col(e.steps - p.steps(j)));
    if (p.steps(j) == 0) {
      EXPECT_TRUE(task.IsSuccessfulTouchdown(p.states.col(j)));
    }
  }
  LabelledPatterns all = p;
  AppendPatterns(p, &all);
  ASSERT_EQ(all.size(), 2 * p.size());
  EXPECT_EQ(all.states.rightCols(p.size()), p.states);
  EXPECT_EQ(all.values.tail(p.size()), p.values);
}

TEST(AutolandExplorationTest, TrainingStartsAreSeededAndDifferFromTheEvaluationStarts) {
  const dynamics::AutolandTask task;
  const auto a = TrainingStarts(task, 20, 1), b = TrainingStarts(task, 20, 1);
  const auto eval = EvaluationStarts(task, 20, 1);
  for (int k = 0; k < 20; ++k) {
    EXPECT_EQ(a[k], b[k]);
    EXPECT_TRUE(task.options().start_region.Contains(a[k]));
    for (const auto& e : eval) EXPECT_NE(a[k], e);
  }
}

TEST(AutolandExplorationTest, EpsilonControllerReplacesAboutEpsilonOfTheActions) {
  const Box bounds(Eigen::Vector2d(0.0, -1.0), Eigen::Vector2d(10.0, 1.0));
  const Eigen::Vector2d constant(4.0, 0.5);
  EpsilonController noisy(std::make_unique<dynamics::ConstantController>(bounds, constant), 0.3);
  std::mt19937_64 rng(5);
  Eigen::VectorXd action(2);
  const Eigen::VectorXd state = Eigen::VectorXd::Zero(5);
  int replaced = 0;
  constexpr int kSteps = 4000;
  for (int i = 0; i < kSteps; ++i) {
    noisy.Act(state, &rng, &action);
    EXPECT_TRUE(bounds.Contains(action));
    replaced += action != constant;
  }
  EXPECT_NEAR(static_cast<double>(replaced) / kSteps, 0.3, 0.03);
  EpsilonController none(std::make_unique<dynamics::ConstantController>(bounds, constant), 0.0);
  for (int i = 0; i < 100; ++i) {
    none.Act(state, &rng, &action);
    EXPECT_EQ(action, constant);
  }
  EXPECT_THROW(EpsilonController(nullptr, 0.1), std::invalid_argument);
  EXPECT_THROW(EpsilonController(std::make_unique<dynamics::ConstantController>(bounds, constant), 1.5),
               std::invalid_argument);
}

LabelledPatterns Patterns(const std::vector<Eigen::Vector2d>& states, const std::vector<int>& steps,
                          const std::vector<int>& trajectory) {
  LabelledPatterns p;
  const int n = static_cast<int>(states.size());
  p.Resize(2, n);
  p.values.setOnes();
  for (int j = 0; j < n; ++j) {
    p.states.col(j) = states[j];
    p.steps(j) = steps[j];
    p.trajectory(j) = trajectory[j];
  }
  return p;
}

TEST(AutolandExplorationTest, JoinTrajectoriesLabelsThePrefixThroughTheBestJoin) {
  // Trajectory 3 walks (0,0) .. (5,5) (stored out of order); trajectory 4 never comes near a
  // labelled state. Labelled: (5,5) 10 steps from the target, (3.2, 3) 5 steps.
  std::vector<Eigen::Vector2d> states;
  std::vector<int> steps, trajectory;
  for (int t : {5, 0, 3, 1, 4, 2}) {
    states.emplace_back(t, t);
    steps.push_back(t);
    trajectory.push_back(3);
  }
  states.emplace_back(50, 0);
  steps.push_back(0);
  trajectory.push_back(4);
  const LabelledPatterns forward = Patterns(states, steps, trajectory);
  const LabelledPatterns labelled = Patterns({{5.0, 5.0}, {3.2, 3.0}}, {10, 5}, {0, 1});
  const Box scale(Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(100.0, 100.0));
  // Radius 0.005 box widths = 0.5: state t = 3 joins the 5-step label, t = 5 the 10-step one.
  const LabelledPatterns joined = JoinTrajectories(forward, labelled, scale, 0.005, 0.9, 100);
  ASSERT_EQ(joined.size(), 6);
  const int expected[6] = {8, 7, 6, 5, 11, 10};  // t = 4: min(through t = 5: 11); t <= 3: 5 + 3 - t.
  for (int j = 0; j < joined.size(); ++j) {
    const int t = static_cast<int>(joined.states(0, j));
    EXPECT_EQ(joined.steps(j), expected[t]) << "t = " << t;
    EXPECT_DOUBLE_EQ(joined.values(j), std::pow(0.9, expected[t]));
    EXPECT_EQ(joined.trajectory(j), 103);
  }
  // A smaller radius: only the exact (5,5) joins.
  const LabelledPatterns exact = JoinTrajectories(forward, labelled, scale, 0.001, 0.9, 0);
  ASSERT_EQ(exact.size(), 6);
  for (int j = 0; j < exact.size(); ++j) {
    EXPECT_EQ(exact.steps(j), 10 + 5 - static_cast<int>(exact.states(0, j)));
  }
  EXPECT_EQ(JoinTrajectories(forward, LabelledPatterns{}, scale, 0.01, 0.9, 0).size(), 0);
  EXPECT_THROW(JoinTrajectories(forward, labelled, scale, 0.0, 0.9, 0), std::invalid_argument);
  EXPECT_THROW(JoinTrajectories(forward, labelled, scale, 0.01, 1.1, 0), std::invalid_argument);
}

TEST(AutolandExplorationTest, TimeReversedSwapsStepAndStepBack) {
  const std::shared_ptr<const Dynamics> truth(dynamics::MakeAircraftDynamics("euler"));
  const TimeReversed reversed(truth);
  const dynamics::AutolandTask task;
  const Eigen::VectorXd z = TrainingStarts(task, 1, 9)[0];
  const Eigen::Vector2d action(500e3, 0.02);
  Eigen::VectorXd forward(5), back(5), again(5);
  truth->Step(z, action, &forward);
  ASSERT_TRUE(reversed.StepBack(z, action, &back).ok);
  EXPECT_EQ(back, forward);  // Reversed StepBack is the forward step.
  reversed.Step(forward, action, &again);  // Reversed Step is the inverse.
  EXPECT_LT((again - z).cwiseAbs().maxCoeff(), 1e-6 * (1.0 + z.cwiseAbs().maxCoeff()));
  EXPECT_THROW(TimeReversed(nullptr), std::invalid_argument);
}

AutolandConfig Reduced() {
  AutolandConfig c;
  c.exploration = "backward";  // The paper's; the default combined fill has its own tests.
  c.projection = "true";
  c.runs = 8;
  c.eval_seed = 5;
  c.threads = 2;
  c.trajectories = 200;
  c.max_patterns = 500;
  c.neurons = 40;
  c.epochs = 20;
  c.rounds = 1;
  c.max_neurons = 60;
  c.traces = 0;
  c.baselines = false;
  // These tests compare one exploration's patterns; draws and their noise have tests of their own.
  c.draws = 1;
  return NoiselessDraws(c);
}

// The patterns.csv of `c` run end to end in a scratch directory (removed again).
LabelledPatterns TrainedPatterns(const AutolandConfig& c, const std::string& name) {
  const std::string dir = AutolandTestDir("exploration_" + name);
  RunAutoland(c, dir, "");
  LabelledPatterns p = ReadPatternsCsv(dir + "/patterns.csv");
  std::filesystem::remove_all(dir);
  return p;
}

TEST(AutolandExplorationTest, ForwardAndCombinedModesRunEndToEnd) {
  std::string error;
  AutolandConfig c = Reduced();
  c.exploration = "forward";
  c.forward_episodes = 16;
  const std::string dir = AutolandTestDir("exploration_forward");
  const nlohmann::json f = RunAutoland(c, dir, "");
  EXPECT_EQ(f["exploration"], "forward");
  EXPECT_EQ(f["backward_exploration"]["episodes"].get<int>(), 16);
  // The random policy's landings are the only patterns (it essentially never lands: V = 0).
  const int landed = f["backward_exploration"]["landed"].get<int>();
  EXPECT_EQ(landed == 0, f["neurons"].get<int>() == 0);
  EXPECT_EQ(f["runs"].get<int>(), 8);

  c = Reduced();
  c.exploration = "combined";
  c.combined_rounds = 2;
  c.combined_episodes = 6;
  c.combined_epsilon = 0.1;
  c.combined_starts = "uniform";
  c.combined_fill = 0.0;  // Session 7's combined exploration: every landed state, noisy.
  const std::string dir2 = AutolandTestDir("exploration_combined");
  const nlohmann::json r = RunAutoland(c, dir2, "");
  ASSERT_TRUE(r.contains("combined_exploration"));
  const nlohmann::json& rounds = r["combined_exploration"]["rounds"];
  ASSERT_EQ(rounds.size(), 2u);
  int added = 0;
  for (const auto& round : rounds) {
    EXPECT_EQ(round["episodes"].get<int>(), 6);
    int total = 0;
    for (const auto& [name, count] : round["outcomes"].items()) total += count.get<int>();
    EXPECT_EQ(total, 6);
    EXPECT_EQ(round["new_patterns"].get<int>() > 0, round["landed"].get<int>() > 0);
    added += round["new_patterns"].get<int>();
  }
  EXPECT_EQ(r["combined_exploration"]["patterns"].get<int>(),
            r["backward_exploration"]["patterns"].get<int>() + added);
  EXPECT_EQ(r["combined_exploration"]["plant"], "learned");
  // With projection=true P+ is the Euler simulator itself, so flying the rounds on the
  // simulator must give the same episodes, patterns and evaluation.
  c.combined_plant = "simulator";
  const nlohmann::json on_simulator = RunAutoland(c, dir2, "");
  EXPECT_EQ(on_simulator["combined_exploration"]["plant"], "simulator");
  EXPECT_EQ(on_simulator["combined_exploration"]["rounds"], rounds);
  EXPECT_EQ(on_simulator["successes"], r["successes"]);
  c.combined_plant = "plant";
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("combined_plant is 'plant'"), std::string::npos) << error;
  std::filesystem::remove_all(dir);
  std::filesystem::remove_all(dir2);

  c.exploration = "sideways";
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("exploration is 'sideways'"), std::string::npos) << error;
  c = Reduced();
  c.exploration = "bidirectional";
  c.forward_trajectories = 20;
  const std::string dir3 = AutolandTestDir("exploration_bidirectional");
  const nlohmann::json b = RunAutoland(c, dir3, "");
  const nlohmann::json& bi = b["backward_exploration"]["bidirectional"];
  EXPECT_EQ(bi["trajectories"].get<int>(), 20);
  EXPECT_EQ(b["value_function"]["patterns"].get<int>(),
            std::min(c.max_patterns, bi["patterns"].get<int>() +
                                         b["backward_exploration"]["patterns"].get<int>()));
  std::filesystem::remove_all(dir3);
  // The RBF ablation keys reach the fit: diagonal neurons, no insertion.
  c = Reduced();
  c.shape = "diagonal";
  c.insert = false;
  c.rounds = 2;
  const std::string dir4 = AutolandTestDir("exploration_diagonal");
  const nlohmann::json d = RunAutoland(c, dir4, "");
  EXPECT_EQ(d["value_function"]["inserted"].get<int>(), 0);
  EXPECT_EQ(RbfNetwork::Load(dir4 + "/value_function.txt").shape(), RbfNetwork::Shape::kDiagonal);
  std::filesystem::remove_all(dir4);
  c.shape = "round";
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("shape is 'round'"), std::string::npos) << error;
  c = Reduced();
  c.combined_epsilon = 2.0;
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("combined_epsilon"), std::string::npos) << error;
  c = Reduced();
  c.combined_label = "all";
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("combined_label is 'all'"), std::string::npos) << error;
  c.combined_label = "visited";
  c.epochs = 5;  // A trained network: nothing would back up the failed states' V = 0.
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("combined_label=visited needs epochs=0"), std::string::npos) << error;
  c.epochs = 0;
  c.value_iteration = 3;
  EXPECT_TRUE(c.IsValid(&error)) << error;
}

TEST(AutolandExplorationTest, ThinHighPatternsKeepsEveryStateNearTheGround) {
  LabelledPatterns p;
  const int n = 8;
  p.Resize(5, n);
  p.states.setZero();
  for (int j = 0; j < n; ++j) {
    p.states(dynamics::kDh, j) = j < 4 ? 500.0 : 2000.0;  // Four low, four high.
    p.steps(j) = 2 * j;                                   // k = 0, 2, ..., 14.
    p.values(j) = std::pow(0.9, p.steps(j));
    p.trajectory(j) = j % 3;
  }
  const LabelledPatterns thin = ThinHighPatterns(p, 1000.0, 4);
  // Low: all four (k = 0, 2, 4, 6); high: k = 8 and 12 of 8, 10, 12, 14.
  ASSERT_EQ(thin.size(), 6);
  const std::vector<int> expected = {0, 1, 2, 3, 4, 6};
  for (int i = 0; i < thin.size(); ++i) {
    const int j = expected[i];
    EXPECT_EQ(thin.states.col(i), p.states.col(j));
    EXPECT_EQ(thin.steps(i), p.steps(j));
    EXPECT_EQ(thin.values(i), p.values(j));
    EXPECT_EQ(thin.trajectory(i), p.trajectory(j));
  }
  EXPECT_EQ(ThinHighPatterns(p, 1000.0, 1).size(), n);
  EXPECT_EQ(ThinHighPatterns(p, 5000.0, 4).size(), n);  // Nothing is high.
  EXPECT_THROW(ThinHighPatterns(p, 1000.0, 0), std::invalid_argument);
  AutolandConfig c;
  c.record_high_every = 0;
  std::string error;
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("record_high_every is 0"), std::string::npos) << error;
}

TEST(AutolandExplorationTest, TheNearBackwardBoxDropsStatesBeyondTheStartRegion) {
  // Backward trajectories pass the start region (d_x 20-30 km) and go on to the state box's
  // 40 km; backward_box=near stops them at the hull's far d_x bound, and changes nothing else
  // of the box.
  const double far = StartTargetHull(dynamics::AutolandTask()).upper(dynamics::kDx);
  EXPECT_NEAR(far, 33000.0, 1e-6);  // 30 km + 10% of the hull's 30 km.
  AutolandConfig c = Reduced();
  c.runs = 1;
  double farthest[2] = {0.0, 0.0};
  int i = 0;
  for (const char* box : {"task", "near"}) {
    c.backward_box = box;
    const LabelledPatterns p = TrainedPatterns(c, std::string("box_") + box);
    ASSERT_GT(p.size(), 0) << box;
    farthest[i++] = p.states.row(dynamics::kDx).maxCoeff();
  }
  EXPECT_GT(farthest[0], far);
  EXPECT_LE(farthest[1], far);
  std::string error;
  c.backward_box = "close";
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("backward_box is 'close'"), std::string::npos) << error;
}

TEST(AutolandExplorationTest, TheTrainingTargetRegionIsWhereBackwardTrajectoriesStart) {
  // training_target_region moves the target states of backward exploration (steps 0) inside
  // d_x <= 1.5 km and V_h >= -10 km/h; by default they fill the task's 3 km and -25 km/h.
  AutolandConfig c = Reduced();
  c.runs = 1;
  double farthest[2] = {0.0, 0.0}, steepest[2] = {0.0, 0.0};
  int i = 0;
  for (const char* region : {"", "0:1.5,0:0,0:30,0:300,-10:0"}) {
    c.training_target_region = region;
    const LabelledPatterns p = TrainedPatterns(c, "training_target");
    double far = 0.0, steep = 0.0;
    int targets = 0;
    for (int j = 0; j < p.size(); ++j) {
      if (p.steps(j) != 0) continue;
      ++targets;
      far = std::max(far, p.states(dynamics::kDx, j));
      steep = std::min(steep, p.states(dynamics::kVh, j));
    }
    ASSERT_GT(targets, 10) << region;
    farthest[i] = far;
    steepest[i++] = steep;
  }
  EXPECT_GT(farthest[0], 1500.0);
  EXPECT_LT(steepest[0], -10.0 / 3.6);
  EXPECT_LE(farthest[1], 1500.0);
  EXPECT_GE(steepest[1], -10.0 / 3.6 - 1e-9);
  std::string error;
  c.training_target_region = "0:1.5";
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("training_target_region"), std::string::npos) << error;
}

TEST(AutolandExplorationTest, RefiningTheTrueInverseChangesNothingAndTheSimulatorInverseLaysTheTruePatterns) {
  // The true P- already round-trips through the true P+ (to far below refine_tolerance), so
  // backward_inverse=refined, with or without iterations, explores exactly the same states.
  AutolandConfig c = Reduced();
  c.runs = 1;
  const LabelledPatterns learned = TrainedPatterns(c, "inverse_learned");
  c.backward_inverse = "refined";
  for (int iterations : {0, 3}) {
    c.refine_iterations = iterations;
    const LabelledPatterns refined = TrainedPatterns(c, "inverse_refined");
    ASSERT_EQ(refined.size(), learned.size()) << iterations;
    EXPECT_EQ(refined.states, learned.states) << iterations;
  }
  // backward_inverse=simulator with learned projections (a tiny, poor pair) steps back with the
  // simulator's exact inverse, so it lays exactly the true model's patterns.
  AutolandConfig simulator = c;
  simulator.refine_iterations = 3;
  simulator.projection = "learned";
  simulator.projections.samples = 600;
  simulator.projections.test_samples = 100;
  simulator.projections.hidden = "6";
  simulator.projections.epochs = 5;
  simulator.backward_inverse = "simulator";
  const LabelledPatterns with_pair = TrainedPatterns(simulator, "inverse_simulator_learned");
  simulator.backward_inverse = "learned";
  const LabelledPatterns with_pairs_inverse = TrainedPatterns(simulator, "inverse_pair_learned");
  ASSERT_EQ(with_pair.size(), learned.size());
  EXPECT_EQ(with_pair.states, learned.states);
  EXPECT_NE(with_pairs_inverse.states, learned.states);
  std::string error;
  c.backward_inverse = "exact";
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("backward_inverse is 'exact', expected learned, refined or simulator"),
            std::string::npos)
      << error;
  c.backward_inverse = "refined";
  c.refine_iterations = -1;
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("refine_iterations is -1"), std::string::npos) << error;
  c.refine_iterations = 3;
  c.refine_tolerance = 0.0;
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("refine_tolerance is 0"), std::string::npos) << error;
}

TEST(AutolandExplorationTest, BackwardNoiseMovesThePatternsOfTheTrueModel) {
  // With the true model the patterns' steps are exact; backward_noise moves every predecessor,
  // so the patterns differ, the predecessors stay airborne (the targets, k = 0, are touchdowns),
  // and the labels stay gamma^k.
  AutolandConfig c = Reduced();
  c.runs = 1;
  const LabelledPatterns exact = TrainedPatterns(c, "noise_off");
  c.backward_noise = "0.001,0.001,0.1,1,3";  // about pair 1's held-out P- RMSE
  const LabelledPatterns noisy = TrainedPatterns(c, "noise_on");
  ASSERT_GT(noisy.size(), 100);
  EXPECT_FALSE(noisy.size() == exact.size() && noisy.states == exact.states);
  for (int j = 0; j < noisy.size(); ++j) {
    if (noisy.steps(j) > 0) {
      EXPECT_GT(noisy.states(dynamics::kDh, j), 0.0) << j;
    }
    EXPECT_DOUBLE_EQ(noisy.values(j), std::pow(c.gamma, noisy.steps(j))) << j;
  }
  std::string error;
  const Eigen::VectorXd si = BackwardNoise(c);  // m, m, rad, m/s, m/s
  EXPECT_DOUBLE_EQ(si(dynamics::kDh), 1.0);
  EXPECT_DOUBLE_EQ(si(dynamics::kAlpha), 0.1 * M_PI / 180.0);
  EXPECT_DOUBLE_EQ(si(dynamics::kVh), 3.0 / 3.6);
  c.backward_noise = "0.001,0.001,0.1,1";
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("backward_noise: BackwardNoise(): '0.001,0.001,0.1,1' has 4 entries"),
            std::string::npos)
      << error;
  c.backward_noise = "0.001,0.001,-0.1,1,3";
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("entry '-0.1' is not a finite number >= 0"), std::string::npos) << error;
}

TEST(AutolandExplorationTest, TheMarginsKeepBackwardStatesOffBothVhLimits) {
  AutolandConfig c = Reduced();
  c.runs = 1;
  const Box box = dynamics::AutolandTask().options().state_box;
  const double sink_kmh = 150.0, climb_kmh = 300.0;  // backward_vh_margin, _climb_margin
  const double sink = sink_kmh / 3.6, climb = climb_kmh / 3.6;
  Eigen::VectorXd vh[2];
  int i = 0;
  for (double scale : {0.0, 1.0}) {
    c.backward_vh_margin = scale * sink_kmh;
    c.backward_climb_margin = scale * climb_kmh;
    vh[i++] = TrainedPatterns(c, "vh_margins").states.row(dynamics::kVh).transpose();
  }
  // Without the margins the trajectories reach within them of both limits; with them, not.
  EXPECT_LT(vh[0].minCoeff(), box.lower(dynamics::kVh) + sink);
  EXPECT_GT(vh[0].maxCoeff(), box.upper(dynamics::kVh) - climb);
  EXPECT_GE(vh[1].minCoeff(), box.lower(dynamics::kVh) + sink);
  EXPECT_LE(vh[1].maxCoeff(), box.upper(dynamics::kVh) - climb);
  std::string error;
  c.backward_vh_margin = -1.0;
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("backward_vh_margin is -1"), std::string::npos) << error;
  c.backward_vh_margin = 150.0;
  c.backward_climb_margin = -1.0;
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("backward_climb_margin is -1"), std::string::npos) << error;
  c.backward_climb_margin = 1000.0;  // with the sink-rate margin's 150, no V_h is left
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("backward_vh_margin 150 + backward_climb_margin 1000 km/h leaves no V_h "
                       "in task.state_box's 1080 km/h"),
            std::string::npos)
      << error;
  // The bound is the configured box's range: a box of -250:250 km/h leaves none for 150 + 450,
  // which the default box (-540:540) allows.
  c.backward_climb_margin = 450.0;
  EXPECT_TRUE(c.IsValid(&error)) << error;
  c.task.state_box = "0:40,-1000:12,-45:45,0:1260,-250:250";
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_NE(error.find("leaves no V_h in task.state_box's 500 km/h"), std::string::npos) << error;
}

TEST(AutolandExplorationTest, TheDefaultPipelineLandsOnAReducedConfiguration) {
  // The defaults with the true projections and smaller budgets: 3000 backward trajectories in 3
  // islands, one draw, 30 evaluation runs from eval seed 5, over training seeds 1-3. One seed
  // is not a measurement at this scale: with 1200 trajectories training seed 1 landed 24 of 30
  // while the median over 15 seeds was 4, and a change of a few per cent in V flipped the whole
  // set (session 31, docs/autoland_sessions.md, "The reduced pipeline's 24 of 30 is one
  // seed's"). Measured before the bound was set (session 31): 19 / 15 / 25 (59 of 90) with
  // value iteration and 8 / 7 / 3 (18) without; random and constant policies land 0 of 500
  // (docs/autoland.md). The bound is midway between the two sums, so a stage that stops working
  // (exploration, labels, the backups, the fill, the greedy policy) shows as fewer landings than
  // it. With the fill as the default (session 31; ReducedDefaults flies 20 of its episodes):
  // 20 / 2 / 29 (51) and 7 / 17 / 2 (26) without value iteration. With session 35's defaults
  // (one draw seed is two candidates, without and with backward noise, and the judge keeps one):
  // 4 / 17 / 29 (50) and 22 / 17 / 2 (41).
  const std::string dir = AutolandTestDir("exploration_default_pipeline");
  int landed = 0, plain_landed = 0;
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    AutolandConfig c = ReducedDefaults(3000, 30);
    c.seed = seed;
    const nlohmann::json r = RunAutoland(c, dir, "");
    landed += r["successes"].get<int>();
    const nlohmann::json& vi = r["value_function"]["value_iteration"];
    EXPECT_EQ(vi["sweeps"].get<int>(), 12) << vi.dump();
    EXPECT_GT(vi["rewarded_successors"].get<int>(), 0) << vi.dump();
    EXPECT_EQ(r["value_function"]["neurons"].get<int>(),
              r["value_function"]["patterns"].get<int>());
    c.value_iteration = 0;
    const nlohmann::json plain = RunAutoland(c, dir, "");
    plain_landed += plain["successes"].get<int>();
    std::fprintf(stderr, "training seed %d: %d of 30 landed, %d without value iteration\n",
                 static_cast<int>(seed), r["successes"].get<int>(),
                 plain["successes"].get<int>());
  }
  EXPECT_GE(landed, 38);
  EXPECT_GT(landed, plain_landed);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace vfa::experiments
