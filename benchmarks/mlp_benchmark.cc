// The projection MLP: batched forward pass over candidate actions (as the greedy policy calls
// it) against a per-sample loop, and one full-batch training epoch (cost + gradient).

#include <benchmark/benchmark.h>

#include "vfa/learned_projection.h"
#include "vfa/mlp.h"
#include "vfa/mlp_fit_objective.h"
#include "vfa/random.h"

namespace {

// The aircraft projection's shape: (5 states + 2 actions) -> 48 -> 48 -> 5 (the command's default).
vfa::ProjectionNetwork MakeProjection() {
  vfa::Mlp mlp(vfa::Mlp::Options{{7, 48, 48, 5}});
  vfa::Rng rng(1);
  mlp.Initialize(&rng);
  const vfa::Box actions(Eigen::Vector2d(0, -0.17), Eigen::Vector2d(1.03e6, 0.17));
  const vfa::Box domain(Eigen::VectorXd::Zero(5), Eigen::VectorXd::Ones(5));
  return vfa::ProjectionNetwork(vfa::ProjectionNetwork::Direction::kForward, 1.0, actions, domain,
                                mlp);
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
