// The projection MLP: batched forward pass over candidate actions (as the greedy policy calls
// it) against a per-sample loop, one full-batch training epoch (cost + gradient), and a backward
// step with the learned P- alone against one refined on P+ (vfa::RefinedInverse).

#include <cstdint>

#include <benchmark/benchmark.h>

#include "vfa/learned_projection.h"
#include "vfa/mlp.h"
#include "vfa/mlp_fit_objective.h"
#include "vfa/random.h"
#include "vfa/refined_inverse.h"

namespace {

// The aircraft projection's shape: (5 states + 2 actions) -> 48 -> 48 -> 5 (the command's default).
vfa::ProjectionNetwork MakeProjection(
    vfa::ProjectionNetwork::Direction direction = vfa::ProjectionNetwork::Direction::kForward,
    std::uint64_t seed = 1) {
  vfa::Mlp mlp(vfa::Mlp::Options{{7, 48, 48, 5}});
  vfa::Rng rng(seed);
  mlp.Initialize(&rng);
  const vfa::Box actions(Eigen::Vector2d(0, -0.17), Eigen::Vector2d(1.03e6, 0.17));
  const vfa::Box domain(Eigen::VectorXd::Zero(5), Eigen::VectorXd::Ones(5));
  return vfa::ProjectionNetwork(direction, 1.0, actions, domain, mlp);
}

Eigen::MatrixXd CandidateActions(int count) {
  Eigen::MatrixXd actions(2, count);
  for (int j = 0; j < count; ++j) actions.col(j) << 1e4 * j, -0.17 + 0.34 * j / count;
  return actions;
}

const Eigen::VectorXd kState = (Eigen::VectorXd(5) << 2e4, 6e3, 0.05, 180.0, -10.0).finished();

void BM_ProjectionNetwork_PredictManyBatched(benchmark::State& state) {
  const vfa::ProjectionNetwork net = MakeProjection();
  const Eigen::MatrixXd actions = CandidateActions(static_cast<int>(state.range(0)));
  Eigen::MatrixXd next;
  for (auto _ : state) {
    net.PredictMany(kState, actions, &next);
    benchmark::DoNotOptimize(next.data());
  }
  state.SetItemsProcessed(state.iterations() * actions.cols());
}
BENCHMARK(BM_ProjectionNetwork_PredictManyBatched)->ArgNames({"actions"})->Arg(40)->Arg(256);

void BM_ProjectionNetwork_PredictPerSampleLoop(benchmark::State& state) {
  const vfa::ProjectionNetwork net = MakeProjection();
  const Eigen::MatrixXd actions = CandidateActions(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    for (Eigen::Index j = 0; j < actions.cols(); ++j) {
      Eigen::VectorXd next = net.Predict(kState, actions.col(j));
      benchmark::DoNotOptimize(next.data());
    }
  }
  state.SetItemsProcessed(state.iterations() * actions.cols());
}
BENCHMARK(BM_ProjectionNetwork_PredictPerSampleLoop)->ArgNames({"actions"})->Arg(40)->Arg(256);

// An untrained pair: P+ and P- are each the identity plus a small Glorot-initialised change, so
// P-'s guess is off by about the sum of the two changes, as a separately learned P- would be.
vfa::LearnedProjection MakePair() {
  return vfa::LearnedProjection(MakeProjection(),
                                MakeProjection(vfa::ProjectionNetwork::Direction::kInverse, 2));
}

void BM_LearnedProjection_StepBack(benchmark::State& state) {
  const vfa::LearnedProjection pair = MakePair();
  const Eigen::Vector2d action(5e5, 0.05);
  Eigen::VectorXd previous;
  for (auto _ : state) {
    benchmark::DoNotOptimize(pair.StepBack(kState, action, &previous).ok);
    benchmark::DoNotOptimize(previous.data());
  }
}
BENCHMARK(BM_LearnedProjection_StepBack);

// The autoland setting: 3 iterations, tolerance 1e-4 of the widths of the task's state box.
void BM_RefinedInverse_StepBack(benchmark::State& state) {
  vfa::RefinedInverse::Options options;
  options.scale = (Eigen::VectorXd(5) << 4e4, 1.3e4, 1.571, 350.0, 300.0).finished();
  const vfa::RefinedInverse refined(MakePair(), options);
  const Eigen::Vector2d action(5e5, 0.05);
  Eigen::VectorXd previous;
  int accepted = 0;
  for (auto _ : state) {
    accepted += refined.StepBack(kState, action, &previous).ok ? 1 : 0;
    benchmark::DoNotOptimize(previous.data());
  }
  state.counters["accepted"] = static_cast<double>(accepted) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_RefinedInverse_StepBack);

void BM_MlpFitObjective_Epoch(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  vfa::Mlp mlp(vfa::Mlp::Options{{7, 48, 48, 5}});
  vfa::Rng rng(2);
  mlp.Initialize(&rng);
  const vfa::Box box(Eigen::VectorXd::Constant(7, -1), Eigen::VectorXd::Constant(7, 1));
  const Eigen::MatrixXd inputs = vfa::UniformPoints(box, n, &rng);
  const Eigen::MatrixXd targets = inputs.topRows(5).array().sin().matrix();
  const vfa::MlpFitObjective objective(mlp, inputs, targets);
  const Eigen::VectorXd theta = mlp.parameters();
  Eigen::VectorXd gradient;
  double cost = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(objective.EvaluateCostAndGradient(theta, &cost, &gradient));
    benchmark::DoNotOptimize(gradient.data());
  }
  state.SetItemsProcessed(state.iterations() * n);
}
BENCHMARK(BM_MlpFitObjective_Epoch)->ArgNames({"samples"})->Arg(2000)->Arg(20000)
    ->Unit(benchmark::kMillisecond);

}  // namespace
