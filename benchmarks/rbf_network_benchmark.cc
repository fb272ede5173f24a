// Microbenchmarks of RbfNetwork evaluation and training (docs/benchmarks.md).
//
// BM_ScalarLoop_EvaluateBatch is the baseline: the same sums as a plain loop over neurons with
// one std::exp each (array-of-structures, no SIMD intent), so the speed-up of the vectorised
// kernel is the ratio of two rows of one run. Likewise BM_LocalRbfNetwork_Scan (every neuron
// visited) is the baseline of BM_LocalRbfIndex_Local (the same local networks from the index).

#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "vfa/local_rbf_network.h"
#include "vfa/random.h"
#include "vfa/rbf_fit_objective.h"
#include "vfa/rbf_network.h"
#include "vfa/solvers/rprop_trainer.h"
#include "vfa/structure_adaptation.h"

namespace {

constexpr int kDim = 5;
constexpr int kPoints = 256;  // points per EvaluateBatch call

Eigen::MatrixXd UniformPoints(int dim, int count, std::uint64_t seed) {
  vfa::Rng rng(seed);
  return vfa::UniformPoints(vfa::Box(Eigen::VectorXd::Zero(dim), Eigen::VectorXd::Ones(dim)), count,
                            &rng);
}

// Neurons spread over [0, 1]^5 with widths 0.1..0.3, so that exp arguments span the range a
// trained value function sees (most neurons far from a given point, a few close).
vfa::RbfNetwork MakeNetwork(int neurons, vfa::RbfNetwork::Shape shape) {
  vfa::RbfNetwork network(kDim, shape);
  const Eigen::MatrixXd centers = UniformPoints(kDim, neurons, 7);
  for (int i = 0; i < neurons; ++i) {
    network.AddNeuron(centers.col(i),
                      Eigen::VectorXd::Constant(network.sigma_size(), 0.1 + 0.2 * (i % 7) / 6.0),
                      std::sin(i), 0.001 * i);
  }
  return network;
}

void BM_RbfNetwork_EvaluateBatch(benchmark::State& state) {
  const auto shape = static_cast<vfa::RbfNetwork::Shape>(state.range(1));
  const vfa::RbfNetwork network = MakeNetwork(static_cast<int>(state.range(0)), shape);
  const Eigen::MatrixXd points = UniformPoints(kDim, kPoints, 3);
  Eigen::VectorXd values(kPoints);
  for (auto _ : state) {
    network.EvaluateBatch(points, &values);
    benchmark::DoNotOptimize(values.data());
    benchmark::ClobberMemory();
  }
  const double evaluations = static_cast<double>(state.range(0)) * kPoints;
  state.counters["neuron_evals_per_s"] =
      benchmark::Counter(evaluations, benchmark::Counter::kIsIterationInvariantRate);
  state.SetItemsProcessed(state.iterations() * kPoints);
}
BENCHMARK(BM_RbfNetwork_EvaluateBatch)
    ->ArgNames({"neurons", "diagonal"})
    ->Args({100, 0})
    ->Args({1000, 0})
    ->Args({10000, 0})
    ->Args({1000, 1});

// The baseline: one neuron at a time, one std::exp per neuron.
void BM_ScalarLoop_EvaluateBatch(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const vfa::RbfNetwork network = MakeNetwork(n, vfa::RbfNetwork::Shape::kIsotropic);
  struct Neuron {
    double mu[kDim];
    double sigma, w, theta;
  };
  std::vector<Neuron> neurons(n);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < kDim; ++k) neurons[i].mu[k] = network.center(i)(k);
    neurons[i].sigma = network.sigma(i)(0);
    neurons[i].w = network.weight(i);
    neurons[i].theta = network.threshold(i);
  }
  const Eigen::MatrixXd points = UniformPoints(kDim, kPoints, 3);
  std::vector<double> values(kPoints);
  for (auto _ : state) {
    for (int j = 0; j < kPoints; ++j) {
      const double* z = points.col(j).data();
      double v = 0;
      for (const Neuron& neuron : neurons) {
        double r2 = 0;
        for (int k = 0; k < kDim; ++k) r2 += (z[k] - neuron.mu[k]) * (z[k] - neuron.mu[k]);
        v += neuron.w * std::exp(-r2 / (2 * neuron.sigma * neuron.sigma)) - neuron.theta;
      }
      values[j] = v;
    }
    benchmark::DoNotOptimize(values.data());
    benchmark::ClobberMemory();
  }
  const double evaluations = static_cast<double>(n) * kPoints;
  state.counters["neuron_evals_per_s"] =
      benchmark::Counter(evaluations, benchmark::Counter::kIsIterationInvariantRate);
  state.SetItemsProcessed(state.iterations() * kPoints);
}
BENCHMARK(BM_ScalarLoop_EvaluateBatch)->ArgNames({"neurons"})->Arg(100)->Arg(1000)->Arg(10000);

void BM_RbfNetwork_Evaluate(benchmark::State& state) {
  const vfa::RbfNetwork network =
      MakeNetwork(static_cast<int>(state.range(0)), vfa::RbfNetwork::Shape::kIsotropic);
  const Eigen::VectorXd z = UniformPoints(kDim, 1, 5).col(0);
  for (auto _ : state) {
    double value = network.Evaluate(z);
    benchmark::DoNotOptimize(value);
  }
  state.counters["neuron_evals_per_s"] = benchmark::Counter(
      static_cast<double>(state.range(0)), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_RbfNetwork_Evaluate)->ArgNames({"neurons"})->Arg(100)->Arg(1000);

void BM_RbfNetwork_Gradient(benchmark::State& state) {
  const vfa::RbfNetwork network =
      MakeNetwork(static_cast<int>(state.range(0)), vfa::RbfNetwork::Shape::kIsotropic);
  const Eigen::VectorXd z = UniformPoints(kDim, 1, 5).col(0);
  for (auto _ : state) {
    Eigen::VectorXd gradient = network.Gradient(z);
    benchmark::DoNotOptimize(gradient.data());
  }
}
BENCHMARK(BM_RbfNetwork_Gradient)->ArgNames({"neurons"})->Arg(100)->Arg(1000);

// One full-batch Rprop epoch: p = 5000 patterns, n = 200 neurons (one fused cost + gradient
// evaluation and the step update).
void BM_RpropTrainer_Epoch(benchmark::State& state) {
  const int patterns = 5000, neurons = 200;
  const Eigen::MatrixXd points = UniformPoints(kDim, patterns, 11);
  Eigen::VectorXd targets(patterns);
  for (int j = 0; j < patterns; ++j) {
    targets(j) = std::exp(-3 * (points.col(j).array() - 0.5).square().sum()) *
                 (1 + 0.5 * std::sin(6 * points(0, j)));
  }
  vfa::RbfNetwork network(kDim);
  vfa::NeuronPlacement placement;
  placement.count = neurons;
  placement.selection = vfa::NeuronPlacement::Selection::kFirst;
  vfa::PlaceNeuronsOnPatterns(placement, points, targets, &network);
  const vfa::RbfFitObjective objective(network, points, targets);
  vfa::solvers::RpropTrainer::Options options;
  options.max_iterations = 1;
  const vfa::solvers::RpropTrainer trainer(options);
  Eigen::VectorXd theta = vfa::RbfFitObjective::ThetaFromNetwork(network);
  for (auto _ : state) {
    const vfa::TrainerSummary summary = trainer.Train(objective, &theta);
    benchmark::DoNotOptimize(summary.final_cost);
  }
  // Each Train() call here evaluates twice (start and after the step): report per evaluation.
  state.counters["pattern_neuron_pairs_per_s"] = benchmark::Counter(
      2.0 * patterns * neurons, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_RpropTrainer_Epoch)->Unit(benchmark::kMillisecond);

// A greedy decision's local network: narrow diagonal neurons (sigma 0.03, the value function's)
// on uniform centres in [0, 1]^5, and small regions (half-width 0.005, a step's successors)
// around 64 points taken in turn.
vfa::RbfNetwork NarrowNetwork(int neurons) {
  vfa::RbfNetwork network(kDim, vfa::RbfNetwork::Shape::kDiagonal);
  const Eigen::MatrixXd centers = UniformPoints(kDim, neurons, 17);
  for (int i = 0; i < neurons; ++i) {
    network.AddNeuron(centers.col(i), Eigen::VectorXd::Constant(kDim, 0.03), std::sin(i), 0.0);
  }
  return network;
}
std::vector<vfa::Box> SmallRegions() {
  const Eigen::MatrixXd centres = UniformPoints(kDim, 64, 19);
  std::vector<vfa::Box> regions;
  for (int j = 0; j < centres.cols(); ++j) {
    regions.emplace_back(centres.col(j).array() - 0.005, centres.col(j).array() + 0.005);
  }
  return regions;
}

void BM_LocalRbfNetwork_Scan(benchmark::State& state) {
  const vfa::RbfNetwork network = NarrowNetwork(static_cast<int>(state.range(0)));
  const std::vector<vfa::Box> regions = SmallRegions();
  std::size_t r = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(vfa::LocalRbfNetwork(network, regions[r++ % regions.size()]));
  }
}
BENCHMARK(BM_LocalRbfNetwork_Scan)->ArgNames({"neurons"})->Arg(10000)->Arg(50000)
    ->Unit(benchmark::kMicrosecond);

void BM_LocalRbfIndex_Local(benchmark::State& state) {
  const vfa::LocalRbfIndex index(
      std::make_shared<const vfa::RbfNetwork>(NarrowNetwork(static_cast<int>(state.range(0)))));
  const std::vector<vfa::Box> regions = SmallRegions();
  std::size_t r = 0;
  long kept = 0;
  for (auto _ : state) {
    const vfa::RbfNetwork local = index.Local(regions[r++ % regions.size()]);
    kept += local.num_neurons();
    benchmark::DoNotOptimize(local);
  }
  state.counters["kept_neurons"] =
      benchmark::Counter(static_cast<double>(kept), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_LocalRbfIndex_Local)->ArgNames({"neurons"})->Arg(10000)->Arg(50000)
    ->Unit(benchmark::kMicrosecond);

}  // namespace
