// One Ceres iteration vs one Rprop epoch on the same RBF fit (docs/fitter_comparison.md): the
// solvers issue's 5-D problem (5000 patterns, 200 isotropic neurons on the first patterns,
// sigma 0.1), or smaller ones via the neuron-count argument.
//
// A Ceres "iteration" here is CeresTrainer::Train with max_iterations = 1 from the same start,
// so it includes building the Ceres problem (small next to the solve) and two evaluations.
// BM_Fit_* time whole fits (the 2 s target): run them with --benchmark_repetitions=5.

#include <cmath>
#include <map>
#include <string>

#include <benchmark/benchmark.h>

#include "vfa/random.h"
#include "vfa/rbf_fit_objective.h"
#include "vfa/rbf_network.h"
#include "vfa/solvers/ceres_trainer.h"
#include "vfa/solvers/levenberg_marquardt_trainer.h"
#include "vfa/solvers/make_trainer.h"
#include "vfa/structure_adaptation.h"

namespace {

constexpr int kDim = 5;
constexpr int kPatterns = 5000;

struct Problem {
  Eigen::MatrixXd points;
  Eigen::VectorXd targets;
  Eigen::MatrixXd held_out;  // the next 5000 draws, as vfa compare-fitters makes them
  Eigen::VectorXd held_out_targets;
  vfa::RbfNetwork start{kDim};
};

const Problem& GetProblem(int neurons) {
  static std::map<int, Problem> cache;
  auto it = cache.find(neurons);
  if (it != cache.end()) return it->second;
  Problem p;
  vfa::Rng rng(1);
  p.points = vfa::UniformPoints(vfa::Box(Eigen::VectorXd::Zero(kDim), Eigen::VectorXd::Ones(kDim)),
                                kPatterns, &rng);
  p.held_out = vfa::UniformPoints(
      vfa::Box(Eigen::VectorXd::Zero(kDim), Eigen::VectorXd::Ones(kDim)), kPatterns, &rng);
  auto target = [](const Eigen::VectorXd& z) {
    return std::exp(-3 * (z.array() - 0.5).square().sum()) * (1 + 0.5 * std::sin(6 * z(0)));
  };
  p.targets.resize(kPatterns);
  p.held_out_targets.resize(kPatterns);
  for (int j = 0; j < kPatterns; ++j) {
    p.targets(j) = target(p.points.col(j));
    p.held_out_targets(j) = target(p.held_out.col(j));
  }
  vfa::NeuronPlacement placement;
  placement.selection = vfa::NeuronPlacement::Selection::kFirst;
  placement.count = neurons;
  placement.sigma = 0.1;
  vfa::PlaceNeuronsOnPatterns(placement, p.points, p.targets, &p.start);
  return cache.emplace(neurons, std::move(p)).first->second;
}

void BM_RpropEpoch(benchmark::State& state) {
  const Problem& p = GetProblem(static_cast<int>(state.range(0)));
  const vfa::RbfFitObjective objective(p.start, p.points, p.targets);
  const Eigen::VectorXd theta = vfa::RbfFitObjective::ThetaFromNetwork(p.start);
  Eigen::VectorXd gradient;
  double cost = 0;
  // An Rprop epoch is one cost-and-gradient evaluation plus an O(P) update.
  for (auto _ : state) {
    benchmark::DoNotOptimize(objective.EvaluateCostAndGradient(theta, &cost, &gradient));
    benchmark::DoNotOptimize(gradient.data());
  }
  state.counters["parameters"] = objective.num_parameters();
}

void CeresIteration(benchmark::State& state, vfa::solvers::CeresTrainer::LinearSolver solver,
                    vfa::solvers::CeresTrainer::Layout layout) {
  const Problem& p = GetProblem(static_cast<int>(state.range(0)));
  vfa::RbfFitObjective objective(p.start, p.points, p.targets);
  objective.set_separate_thresholds(layout == vfa::solvers::CeresTrainer::Layout::kSparse);
  vfa::solvers::CeresTrainer::Options options;
  options.max_iterations = 1;
  options.linear_solver = solver;
  options.layout = layout;
  const vfa::solvers::CeresTrainer trainer(options);
  for (auto _ : state) {
    Eigen::VectorXd theta = vfa::RbfFitObjective::ThetaFromNetwork(p.start);
    benchmark::DoNotOptimize(trainer.Train(objective, &theta));
  }
  state.counters["parameters"] = objective.num_parameters();
}

// vfa's own LM: one step = the sparse normal equations, a CG solve and a trial evaluation.
void BM_VfaLm(benchmark::State& state) {
  const Problem& p = GetProblem(static_cast<int>(state.range(0)));
  const vfa::RbfFitObjective objective(p.start, p.points, p.targets);
  vfa::solvers::LevenbergMarquardtTrainer::Options options;
  options.max_iterations = 1;
  const vfa::solvers::LevenbergMarquardtTrainer trainer(options);
  for (auto _ : state) {
    Eigen::VectorXd theta = vfa::RbfFitObjective::ThetaFromNetwork(p.start);
    benchmark::DoNotOptimize(trainer.Train(objective, &theta));
  }
  state.counters["parameters"] = objective.num_parameters();
}

// A whole fit from the start, by MakeTrainer name, single-threaded: the 2 s target
// (docs/fitter_comparison.md). "irprop+" with 500 epochs is the configuration measured before;
// "rprop-lm" the one that meets the target. CPU time per fit; the held-out RMSE is a counter.
void WholeFit(benchmark::State& state, const std::string& name, int max_iterations) {
  const Problem& p = GetProblem(200);
  vfa::RbfFitObjective objective(p.start, p.points, p.targets);
  objective.set_support_cutoff(1e-3);  // vfa compare-fitters' default (lm's normal equations)
  vfa::solvers::TrainerSettings settings;
  settings.max_iterations = max_iterations;
  const auto trainer = vfa::solvers::MakeTrainer(name, settings);
  Eigen::VectorXd theta;
  for (auto _ : state) {
    theta = vfa::RbfFitObjective::ThetaFromNetwork(p.start);
    benchmark::DoNotOptimize(trainer->Train(objective, &theta));
  }
  vfa::RbfNetwork fitted = p.start;
  objective.ApplyTheta(theta, &fitted);
  state.counters["held_out_rmse"] =
      std::sqrt(2 * fitted.SquaredError(p.held_out, p.held_out_targets) / kPatterns);
}
void BM_Fit_Irprop500(benchmark::State& state) { WholeFit(state, "irprop+", 500); }
void BM_Fit_RpropLm(benchmark::State& state) { WholeFit(state, "rprop-lm", 0); }

using LinearSolver = vfa::solvers::CeresTrainer::LinearSolver;
using Layout = vfa::solvers::CeresTrainer::Layout;

void BM_CeresLm_DenseNormalCholesky(benchmark::State& state) {
  CeresIteration(state, LinearSolver::kDenseNormalCholesky, Layout::kDenseBlock);
}
void BM_CeresLm_Cgnr(benchmark::State& state) {
  CeresIteration(state, LinearSolver::kCgnr, Layout::kDenseBlock);
}
void BM_CeresLm_CgnrSparse(benchmark::State& state) {
  CeresIteration(state, LinearSolver::kCgnr, Layout::kSparse);
}
void BM_CeresLm_SparseNormalCholeskySparse(benchmark::State& state) {
  CeresIteration(state, LinearSolver::kSparseNormalCholesky, Layout::kSparse);
}

}  // namespace

BENCHMARK(BM_RpropEpoch)->Arg(50)->Arg(200)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_VfaLm)->Arg(50)->Arg(200)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CeresLm_DenseNormalCholesky)->Arg(50)->Arg(200)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CeresLm_Cgnr)->Arg(50)->Arg(200)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CeresLm_CgnrSparse)->Arg(50)->Arg(200)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CeresLm_SparseNormalCholeskySparse)->Arg(50)->Arg(200)->Unit(benchmark::kMillisecond);

BENCHMARK(BM_Fit_Irprop500)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_Fit_RpropLm)->Unit(benchmark::kSecond)->Iterations(1);

BENCHMARK_MAIN();
