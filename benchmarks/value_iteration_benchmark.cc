// PatternValueIteration sweeps on a synthetic tube of patterns shaped like the autoland's
// (docs/benchmarks.md, "Value iteration").
//
// The problem: 5-D states, patterns scattered around a line from the goal (x0 = 0) outwards, one
// diagonal neuron of width 0.03 (feature space) on each; the model drifts one step down the line
// per second and the 36 grid actions push the other coordinates by up to 0.1, so a pattern's
// successors spread over several widths, as the aircraft's do. Endings: x0 <= 0 (reward 1).
//
// BM_ValueIteration_Sweeps runs the library's value iteration (setup once per run, then `sweeps`
// Gauss-Seidel sweeps); BM_PlainLoop_Sweep is the baseline: one sweep of the same backups written
// as a plain loop over every neuron with one std::exp each, the same cutoff box per successor, and
// the successors precomputed (so it times the sums only). The speed-up is the ratio of a plain-loop
// sweep to the difference between the 4- and 1-sweep rows.

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include <benchmark/benchmark.h>

#include "vfa/dynamics.h"
#include "vfa/pattern_value_iteration.h"
#include "vfa/random.h"
#include "vfa/rbf_network.h"
#include "vfa/structure_adaptation.h"

namespace {

constexpr int kDim = 5;
constexpr double kSigma = 0.03;
constexpr double kCutoff = 3.0;  // the autoland default (value_iteration_cutoff)
constexpr double kClip = 2.0;    // value_iteration_clip

// z+ = z + drift + B a: one step of 0.01 down x0, the two actions moving x2..x4.
class Drift final : public vfa::Dynamics {
 public:
  Drift()
      : Dynamics(kDim, 2, 1.0,
                 vfa::Box(Eigen::VectorXd::Constant(2, -1.0), Eigen::VectorXd::Ones(2))) {}
  std::unique_ptr<Dynamics> Clone() const override { return std::make_unique<Drift>(); }

 private:
  void DoStep(vfa::CRef state, vfa::CRef action, Eigen::VectorXd* next) const override {
    *next = state;
    (*next)(0) -= 0.01;
    (*next)(2) += 0.1 * action(0);
    (*next)(3) += 0.1 * action(1);
    (*next)(4) += 0.05 * (action(0) - action(1));
  }
};

bool Goal(vfa::CRef z, double* reward) {
  if (z(0) > 0.0) return false;
  *reward = 1.0;
  return true;
}

struct Problem {
  Eigen::MatrixXd states, actions;
  std::vector<int> levels;
  Eigen::VectorXd values;
  vfa::RbfNetwork network{kDim, vfa::RbfNetwork::Shape::kDiagonal};
};

// `n` patterns along x0 in (0, 1], the other coordinates within 0.05 of 0.5: about 300 neurons per
// backup at n = 4000 (the autoland's default run has about 1400, over 49836 patterns).
Problem MakeTube(int n) {
  Problem p;
  vfa::Rng rng(11);
  p.states = vfa::UniformPoints(
      vfa::Box(Eigen::VectorXd::Constant(kDim, 0.45), Eigen::VectorXd::Constant(kDim, 0.55)), n,
      &rng);
  p.states.row(0) = vfa::UniformPoints(
      vfa::Box(Eigen::VectorXd::Constant(1, 0.001), Eigen::VectorXd::Ones(1)), n, &rng);
  p.actions.resize(2, 36);
  for (int a = 0; a < 36; ++a) p.actions.col(a) << -1.0 + 0.4 * (a % 6), -1.0 + 0.4 * (a / 6);
  p.levels.resize(n);
  p.values.resize(n);
  for (int j = 0; j < n; ++j) {
    p.levels[j] = static_cast<int>(std::ceil(p.states(0, j) / 0.01));
    p.values(j) = std::pow(0.985, p.levels[j]);
  }
  p.network.set_input_scaling(vfa::Box(Eigen::VectorXd::Zero(kDim), Eigen::VectorXd::Ones(kDim)));
  vfa::NeuronPlacement placement;
  placement.count = n;
  placement.sigma = kSigma;
  vfa::PlaceNeuronsOnPatterns(placement, p.states, Eigen::VectorXd::Zero(n), &p.network);
  return p;
}

vfa::PatternValueIteration::Options Options(int sweeps) {
  vfa::PatternValueIteration::Options o;
  o.max_sweeps = sweeps;
  o.tolerance = 0.0;
  o.cutoff_sigmas = kCutoff;
  o.reading.kind = vfa::ValueReading::Kind::kSum;
  o.clip_sigmas = kClip;
  o.threads = 1;
  return o;
}

void BM_ValueIteration_Sweeps(benchmark::State& state) {
  const Problem problem = MakeTube(static_cast<int>(state.range(0)));
  const vfa::PatternValueIteration iteration(Options(static_cast<int>(state.range(1))));
  const Drift model;
  double neighbours = 0.0;
  for (auto _ : state) {
    Eigen::VectorXd values = problem.values;
    vfa::RbfNetwork network = problem.network;
    const auto summary = iteration.Run(model, problem.actions, Goal, problem.states, problem.levels,
                                       &values, &network);
    neighbours = summary.mean_neighbours;
    benchmark::DoNotOptimize(values.data());
  }
  state.counters["neurons_per_backup"] = neighbours;
}
BENCHMARK(BM_ValueIteration_Sweeps)
    ->ArgNames({"patterns", "sweeps"})
    ->Args({4000, 1})
    ->Args({4000, 4})
    ->Unit(benchmark::kMillisecond);

// The baseline: one sweep over all patterns (in index order: the order changes the values, not the
// work) as a plain loop over all neurons, testing each against the successor's cutoff box.
void BM_PlainLoop_Sweep(benchmark::State& state) {
  const Problem problem = MakeTube(static_cast<int>(state.range(0)));
  const int n = static_cast<int>(problem.states.cols());
  const int m = static_cast<int>(problem.actions.cols());
  const Drift model;
  const vfa::RbfNetwork density_network = vfa::DensityNetwork(problem.network);
  Eigen::VectorXd density;
  density_network.EvaluateBatch(problem.states, &density);
  // The input scaling is the identity (the tube lies in [0, 1]^5), so states are features.
  std::vector<Eigen::MatrixXd> successors(n);
  for (int j = 0; j < n; ++j)
    model.StepMany(problem.states.col(j), problem.actions, &successors[j]);
  std::vector<double> centers(static_cast<std::size_t>(n) * kDim);  // neuron-major
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < kDim; ++k)
      centers[static_cast<std::size_t>(i) * kDim + k] = problem.states(k, i);
  }
  const double clip_gaussian = std::exp(-0.5 * kClip * kClip);
  Eigen::VectorXd values = problem.values;
  for (auto _ : state) {
    for (int j = 0; j < n; ++j) {
      double best = 0.0;
      for (int a = 0; a < m; ++a) {
        const double* u = successors[j].col(a).data();
        double reward = 0.0;
        if (Goal(successors[j].col(a), &reward)) {
          best = std::max(best, reward);
          continue;
        }
        double sum = 0.0, top = 0.0;
        for (int i = 0; i < n; ++i) {
          double q = 0.0;
          bool inside = true;
          for (int k = 0; k < kDim; ++k) {
            const double t = (u[k] - centers[static_cast<std::size_t>(i) * kDim + k]) / kSigma;
            inside = inside && std::abs(t) <= kCutoff;
            q += 0.5 * t * t;
          }
          if (!inside) continue;
          const double g = std::exp(-q);
          sum += values(i) / density(i) * g;
          if (g >= clip_gaussian) top = std::max(top, values(i));
        }
        best = std::max(best, 0.985 * std::min(sum, top));
      }
      values(j) = std::min(best, 1.0);
    }
    benchmark::DoNotOptimize(values.data());
  }
}
BENCHMARK(BM_PlainLoop_Sweep)->ArgNames({"patterns"})->Arg(4000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
