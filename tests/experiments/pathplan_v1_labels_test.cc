// V1's greedy relabelling (v1.labels = greedy, fitted value iteration): the labels it gives,
// and what they buy the paper's one-step planner in a reduced configuration.

#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "pathplan/pathplan_trials.h"
#include "pathplan/planner_policy.h"
#include "pathplan/v1_room_labels.h"
#include "pathplan/v1_training.h"
#include "pathplan_small_config.h"

namespace vfa::experiments::pathplan {
namespace {

using dynamics::kPi;
using dynamics::Room;

bool IsDiscountPower(double label, double gamma, int horizon) {
  const double k = std::log(label) / std::log(gamma);
  return std::abs(k - std::round(k)) < 1e-9 && std::round(k) >= 1 && std::round(k) <= horizon;
}

// Relabelling with the greedy policy of a fitted V1 (keep_best off, so nothing forces the new
// labels up): most start states get a label at least as good as the best of 4 random
// exploration rollouts, the labels keep the form gamma^k, the other patterns stay, and the
// round is deterministic.
TEST(V1GreedyLabelsTest, GreedyRolloutsBeatRandomExploration) {
  const Room::Options room;
  V1DataOptions options = SmallV1Data("greedy");
  options.keep_best = false;
  const V1Data data = MakeV1Data(room, options);
  ASSERT_EQ(data.start_points.cols(), options.start_states);
  const V1Model model = FitV1(room, data, SmallV1Fit());
  V1Data relabelled = data;
  const V1RelabelRound round = RelabelV1Greedy(room, options, model.network, 1, &relabelled);
  ASSERT_EQ(relabelled.points.cols(), data.points.cols());  // no trajectory patterns asked for
  EXPECT_EQ(relabelled.points, data.points);
  int better = 0;
  int worse = 0;
  double old_sum = 0.0;
  double new_sum = 0.0;
  std::vector<bool> is_start(static_cast<size_t>(data.points.cols()), false);
  for (size_t s = 0; s < data.start_columns.size(); ++s) {
    const int column = data.start_columns[s];
    is_start[static_cast<size_t>(column)] = true;
    is_start[static_cast<size_t>(data.mirror_columns[s])] = true;
    const double before = data.labels(column);
    const double after = relabelled.labels(column);
    EXPECT_EQ(relabelled.labels(data.mirror_columns[s]), after);
    if (after > 0.0) {
      EXPECT_TRUE(IsDiscountPower(after, options.gamma, options.horizon)) << after;
      EXPECT_EQ(after, std::pow(options.gamma, relabelled.best_steps[s]));
    }
    better += after > before;
    worse += after < before;
    old_sum += before;
    new_sum += after;
  }
  for (Eigen::Index i = 0; i < data.points.cols(); ++i) {
    if (!is_start[static_cast<size_t>(i)]) {
      EXPECT_EQ(relabelled.labels(i), data.labels(i));
    }
  }
  const double n = static_cast<double>(data.start_columns.size());
  std::printf("greedy relabelling: %d better, %d worse of %d; mean start label %.3f -> %.3f\n",
              better, worse, static_cast<int>(n), old_sum / n, new_sum / n);
  // Measured (Release, these seeds): 214 better, 0 worse of 600, mean 0.792 -> 0.861.
  EXPECT_GT(better, 0.2 * n);
  EXPECT_LT(worse, 0.02 * n);
  EXPECT_GT(new_sum / n, old_sum / n + 0.05);
  EXPECT_NEAR(round.label_mean, new_sum / n, 1e-12);
  EXPECT_EQ(round.improved, better);

  V1Data again = data;
  RelabelV1Greedy(room, options, model.network, 1, &again);
  EXPECT_EQ(again.labels, relabelled.labels);
  V1Data other_round = data;
  RelabelV1Greedy(room, options, model.network, 2, &other_round);
  EXPECT_EQ(other_round.points, data.points);

  // Trajectory patterns: appended (and mirrored) after the fixed ones, labels gamma^k.
  options.greedy_trajectory_patterns = true;
  V1Data with_paths = data;
  const V1RelabelRound paths = RelabelV1Greedy(room, options, model.network, 1, &with_paths);
  EXPECT_GT(with_paths.points.cols(), data.points.cols());
  EXPECT_EQ(paths.patterns, with_paths.points.cols());
  EXPECT_EQ((with_paths.points.cols() - data.fixed_patterns) % 2, 0);
  for (Eigen::Index i = data.fixed_patterns; i < with_paths.points.cols(); ++i) {
    // A state after cycle j of a rollout that reached the target on cycle K gets gamma^(K - j).
    EXPECT_TRUE(IsDiscountPower(with_paths.labels(i), options.gamma, options.horizon))
        << with_paths.labels(i);
  }

  V1Data trajectory = MakeV1Data(room, SmallV1Data("trajectory"));
  EXPECT_THROW(RelabelV1Greedy(room, options, model.network, 1, &trajectory),
               std::invalid_argument);
  EXPECT_THROW(RelabelV1Greedy(room, options, model.network, 1, nullptr), std::invalid_argument);
  options.greedy_epsilon = 1.5;
  EXPECT_THROW(RelabelV1Greedy(room, options, model.network, 1, &relabelled),
               std::invalid_argument);
}

// mean-of: the same rollouts as best-of (same generator use), labelled by their mean gamma^k,
// so never above the best-of label, and equal to it with a single rollout.
TEST(V1MeanOfLabelsTest, MeanNeverExceedsBestAndEqualsItForOneRollout) {
  const Room::Options room;
  for (int rollouts : {1, 4}) {
    V1DataOptions options = SmallV1Data("best-of");
    options.rollouts = rollouts;
    const V1Data best = MakeV1Data(room, options);
    options.labels = "mean-of";
    const V1Data mean = MakeV1Data(room, options);
    ASSERT_EQ(mean.points, best.points);
    int lower = 0;
    for (size_t s = 0; s < best.start_columns.size(); ++s) {
      const double b = best.labels(best.start_columns[s]);
      const double m = mean.labels(mean.start_columns[s]);
      EXPECT_LE(m, b + 1e-15);
      if (rollouts == 1) {
        EXPECT_DOUBLE_EQ(m, b);
      }
      lower += m < b;
    }
    if (rollouts > 1) {
      EXPECT_GT(lower, 100) << "random rollouts differ";
    }
  }
}

// Room patterns: per-obstacle labels from planner episodes in the static room. Labels are 0 or
// gamma^k, mirrored, deterministic; among 250 obstacles, one close ahead is worth less than one
// behind (measured, Release: 2452 patterns, mean label 0.615 close ahead (29) against 0.880
// behind (118); asserted with a margin of 0.1).
TEST(V1RoomPatternsTest, LabelsFromEpisodesInTheRoom) {
  const Room::Options room;
  V1DataOptions options = SmallV1Data("greedy");
  options.room_episodes = 20;
  options.room_patterns = 3000;
  const V1Data data = MakeV1Data(room, options);
  const V1Model model = FitV1(room, data, SmallV1Fit());
  V1Data a = data;
  const V1RoomPatterns summary = AddV1RoomPatterns(room, options, model.network, 1, &a);
  V1Data b = data;
  AddV1RoomPatterns(room, options, model.network, 1, &b);
  EXPECT_EQ(a.points, b.points);
  EXPECT_EQ(a.labels, b.labels);
  EXPECT_GT(summary.patterns, 0);
  EXPECT_LE(summary.patterns, options.room_patterns);
  EXPECT_EQ(a.points.cols(), data.points.cols() + 2 * summary.patterns);
  EXPECT_GE(summary.success_rate, 0.0);
  EXPECT_LE(summary.success_rate, 1.0);
  double ahead_sum = 0.0;
  double behind_sum = 0.0;
  int ahead = 0;
  int behind = 0;
  const Eigen::Index first = data.points.cols();
  for (Eigen::Index i = first; i < first + summary.patterns; ++i) {
    const double label = a.labels(i);
    EXPECT_TRUE(label == 0.0 || IsDiscountPower(label, options.gamma, room.max_steps)) << label;
    EXPECT_EQ(a.labels(i + summary.patterns), label);  // the mirror
    EXPECT_EQ(a.points(0, i + summary.patterns), a.points(0, i));
    const double d = a.points(0, i);
    const double alpha = std::abs(a.points(1, i));
    if (d < 1.5 && alpha < 0.5) {
      ahead_sum += label;
      ++ahead;
    } else if (alpha > 2.0) {
      behind_sum += label;
      ++behind;
    }
  }
  ASSERT_GT(ahead, 10);
  ASSERT_GT(behind, 10);
  std::printf("room patterns: %d (episodes reaching the goal %.2f); mean label close ahead %.3f "
              "(%d), behind %.3f (%d)\n",
              summary.patterns, summary.success_rate, ahead_sum / ahead, ahead, behind_sum / behind,
              behind);
  EXPECT_LT(ahead_sum / ahead + 0.1, behind_sum / behind);
  options.room_depth = 0;
  EXPECT_THROW(AddV1RoomPatterns(room, options, model.network, 1, &a), std::invalid_argument);
}

// The paper's one-step rule (depth 1) on static trials of the tuning seed (not the evaluation
// seed 1): V1 with greedy labels against V1 with best-of labels, same data and fit settings.
TEST(V1GreedyLabelsTest, OneStepPlannerDoesBetterWithGreedyLabels) {
  const Room::Options room;
  const auto best_of = std::make_shared<const RbfNetwork>(
      TrainV1(room, SmallV1Data("best-of"), SmallV1Fit(), nullptr, nullptr).network);
  std::vector<V1RelabelRound> rounds;
  const auto greedy = std::make_shared<const RbfNetwork>(
      TrainV1(room, SmallV1Data("greedy"), SmallV1Fit(), nullptr, &rounds).network);
  ASSERT_EQ(rounds.size(), 1u);
  // The check holds for the greedy V1 too.
  EXPECT_LT(EvaluateV1(*greedy, 1.5, 0.0) + 0.05, EvaluateV1(*greedy, 1.5, kPi));
  EXPECT_LT(EvaluateV1(*greedy, -0.5, 0.0), 0.15);
  PlannerOptions planner;  // the paper's rule: one step, no survival check, no memory
  planner.depth = 1;
  planner.survival_depth = 0;
  planner.memory = 0;
  PathplanRunOptions options;
  options.run.trials = 200;
  options.run.seed = 1000;
  options.run.num_threads = 2;
  options.run.room.moving_obstacles = false;
  const PathplanSummary old_labels = RunPathplanTrials(options, ValueFunctionPolicy(best_of, planner));
  const PathplanSummary new_labels = RunPathplanTrials(options, ValueFunctionPolicy(greedy, planner));
  std::printf("depth 1, best-of: %s\ndepth 1, greedy: %s\n", old_labels.BriefReport().c_str(),
              new_labels.BriefReport().c_str());
  // Measured (Release, this seed): 89/200 = 0.445 against 72/200 = 0.36 (and 8 against 31 trials
  // that left the room); asserted with half the measured difference as the margin.
  EXPECT_GE(new_labels.success_rate, old_labels.success_rate + 0.04)
      << new_labels.BriefReport() << " vs " << old_labels.BriefReport();
}

}  // namespace
}  // namespace vfa::experiments::pathplan
