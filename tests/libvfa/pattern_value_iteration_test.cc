#include "vfa/pattern_value_iteration.h"

#include <cmath>

#include <gtest/gtest.h>

#include "vfa/random.h"
#include "vfa/structure_adaptation.h"

namespace vfa {
namespace {

// x+ = x + a on a line; the episode ends with reward 1 when x+ <= 0.5 (the goal), with 0 when
// x+ > 10.5 (off the end).
class Line final : public Dynamics {
 public:
  Line() : Dynamics(1, 1, 1.0, Box(Eigen::VectorXd::Constant(1, -1.0), Eigen::VectorXd::Ones(1))) {}
  std::unique_ptr<Dynamics> Clone() const override { return std::make_unique<Line>(); }

 private:
  void DoStep(CRef state, CRef action, Eigen::VectorXd* next) const override {
    *next = state + action;
  }
};

bool LineEnding(CRef z, double* reward) {
  if (z(0) <= 0.5) {
    *reward = 1.0;
    return true;
  }
  if (z(0) > 10.5) {
    *reward = 0.0;
    return true;
  }
  return false;
}

struct Problem {
  Eigen::MatrixXd states;
  Eigen::MatrixXd actions;
  std::vector<int> levels;
  RbfNetwork network{1};
};

// Patterns on x = 1 .. 10, neurons of width `sigma` (feature space: [1, 10] -> [0, 1]).
Problem MakeLine(double sigma, RbfNetwork::Shape shape = RbfNetwork::Shape::kIsotropic) {
  Problem p;
  p.states.resize(1, 10);
  for (int j = 0; j < 10; ++j) p.states(0, j) = j + 1.0;
  p.actions.resize(1, 3);
  p.actions << -1.0, 0.0, 1.0;
  p.levels.assign(10, 0);
  p.network = RbfNetwork(1, shape);
  p.network.set_input_scaling(Box(Eigen::VectorXd::Constant(1, 1.0), Eigen::VectorXd::Constant(1, 10.0)));
  NeuronPlacement placement;
  placement.count = 10;
  placement.sigma = sigma;
  PlaceNeuronsOnPatterns(placement, p.states, Eigen::VectorXd::Zero(10), &p.network);
  return p;
}

TEST(PatternValueIterationTest, SeparatedPatternsGetGammaToTheStepsToGo) {
  // Neurons 0.111 apart with width 0.01: each pattern sees only itself, so V(k) = gamma^(k-1).
  Problem p = MakeLine(0.01);
  PatternValueIteration::Options options;
  options.reading.kind = ValueReading::Kind::kSum;
  options.gamma = 0.9;
  options.max_sweeps = 20;
  options.tolerance = 1e-12;
  Eigen::VectorXd values = Eigen::VectorXd::Zero(10);
  const auto summary = PatternValueIteration(options).Run(Line(), p.actions, LineEnding, p.states,
                                                          p.levels, &values, &p.network);
  for (int j = 0; j < 10; ++j) {
    EXPECT_NEAR(values(j), std::pow(0.9, j), 1e-12) << "x = " << j + 1;
    // The network carries the values: w_i = V_i / D_i with D_i = 1 here.
    EXPECT_NEAR(p.network.Evaluate(p.states.col(j)), std::pow(0.9, j), 1e-9);
  }
  EXPECT_TRUE(summary.converged);
  // Jacobi-like (one level): the goal's value travels one pattern per sweep, 9 to reach x = 10.
  EXPECT_GE(summary.sweeps, 10);
  EXPECT_EQ(summary.terminal_successors, 2);  // x = 1 with a = -1, x = 10 with a = +1
  EXPECT_EQ(summary.rewarded_successors, 1);
}

TEST(PatternValueIterationTest, LevelsInStepOrderConvergeInOneSweep) {
  Problem p = MakeLine(0.01);
  for (int j = 0; j < 10; ++j) p.levels[j] = j;  // steps to go
  PatternValueIteration::Options options;
  options.gamma = 0.9;
  options.max_sweeps = 1;
  Eigen::VectorXd values = Eigen::VectorXd::Zero(10);
  PatternValueIteration(options).Run(Line(), p.actions, LineEnding, p.states, p.levels, &values,
                                     &p.network);
  // Normalised (the default): a lone neuron's centre has D = 1 = the floor, so V = its value.
  for (int j = 0; j < 10; ++j) EXPECT_NEAR(values(j), std::pow(0.9, j), 1e-12);
  // The network holds the values themselves (w_i = V_i).
  for (int j = 0; j < 10; ++j) EXPECT_NEAR(p.network.weight(j), values(j), 1e-15);
}

TEST(PatternValueIterationTest, OverlappingNeuronsDiagonalEqualsIsotropicAndThreadsAgree) {
  // Wide neurons overlap, so the normalised average and the isotropic kernel matter; a diagonal
  // network with the same widths takes the diagonal kernel.
  PatternValueIteration::Options options;
  options.gamma = 0.95;
  options.max_sweeps = 500;
  options.tolerance = 1e-13;
  options.cutoff_sigmas = 12.0;  // no truncation (exp(-72)), so the fixed point is exact
  Eigen::VectorXd iso_values = Eigen::VectorXd::Zero(10), diag_values = iso_values;
  Problem iso = MakeLine(0.15), diag = MakeLine(0.15, RbfNetwork::Shape::kDiagonal);
  const auto summary = PatternValueIteration(options).Run(Line(), iso.actions, LineEnding,
                                                          iso.states, iso.levels, &iso_values,
                                                          &iso.network);
  EXPECT_TRUE(summary.converged) << summary.BriefReport();
  // A contraction: far fewer sweeps than the 500 allowed.
  EXPECT_LT(summary.sweeps, 400) << summary.BriefReport();
  options.threads = 2;
  PatternValueIteration(options).Run(Line(), diag.actions, LineEnding, diag.states, diag.levels,
                                     &diag_values, &diag.network);
  EXPECT_LT((iso_values - diag_values).cwiseAbs().maxCoeff(), 1e-12);
  // Values fall with the distance to the goal, and each one is a backup of its successors:
  // V_j = max_a gamma V(x_j + a) with V the network (density-weighted).
  for (int j = 1; j < 10; ++j) EXPECT_LT(iso_values(j), iso_values(j - 1));
  const RbfNetwork density = DensityNetwork(iso.network);
  for (int j = 1; j < 10; ++j) {
    double best = 0.0;
    for (double a : {-1.0, 0.0, 1.0}) {
      const Eigen::VectorXd x = Eigen::VectorXd::Constant(1, j + 1.0 + a);
      const double v =
          iso.network.Evaluate(x) / std::max(options.reading.density_floor, density.Evaluate(x));
      best = std::max(best, x(0) > 10.5 ? 0.0 : 0.95 * v);
    }
    EXPECT_NEAR(iso_values(j), std::min(best, 1.0), 1e-9) << "x = " << j + 1;
  }
  options.threads = 1;
  Eigen::VectorXd one_thread = Eigen::VectorXd::Zero(10);
  Problem again = MakeLine(0.15);
  PatternValueIteration(options).Run(Line(), again.actions, LineEnding, again.states,
                                     again.levels, &one_thread, &again.network);
  options.threads = 2;
  Eigen::VectorXd two_threads = Eigen::VectorXd::Zero(10);
  Problem again2 = MakeLine(0.15);
  PatternValueIteration(options).Run(Line(), again2.actions, LineEnding, again2.states,
                                     again2.levels, &two_threads, &again2.network);
  EXPECT_EQ(one_thread, two_threads);
}

// x+ = x + a, y+ = 0.9 y in the plane; the episode ends with reward 1 when x+ <= 0.5.
class Plane final : public Dynamics {
 public:
  Plane() : Dynamics(2, 1, 1.0, Box(Eigen::VectorXd::Constant(1, -1.0), Eigen::VectorXd::Ones(1))) {}
  std::unique_ptr<Dynamics> Clone() const override { return std::make_unique<Plane>(); }

 private:
  void DoStep(CRef state, CRef action, Eigen::VectorXd* next) const override {
    *next = Eigen::Vector2d(state(0) + action(0), 0.9 * state(1));
  }
};

// The reference backup of `state` computed here: the max over the actions of the ending's
// reward, or of value(next, u) at a successor `next` (u its feature-space point) that does not
// end the episode.
template <typename Value>
double ReferenceBackup(const Dynamics& model, const RbfNetwork& network,
                       const Eigen::MatrixXd& actions, const TerminalTest& ending, CRef state,
                       const Value& value) {
  double best = 0.0;
  for (int a = 0; a < actions.cols(); ++a) {
    Eigen::VectorXd next;
    model.Step(state, actions.col(a), &next);
    double reward = 0.0;
    if (ending(next, &reward)) {
      best = std::max(best, reward);
      continue;
    }
    best = std::max(best, value(next, network.ToFeatureSpace(next)));
  }
  return best;
}

// Twelve ellipsoidal neurons with a width per neuron and dimension (the diagonal kernel) on
// states in the plane, their start values, and the goal x <= 0.5 worth 1.
struct EllipsoidCloud {
  static constexpr int n = 12;
  Eigen::MatrixXd states{2, n};
  Eigen::VectorXd start{n};
  RbfNetwork network{2, RbfNetwork::Shape::kDiagonal};
  Eigen::MatrixXd actions{1, 3};
  TerminalTest ending = [](CRef z, double* reward) {
    if (z(0) > 0.5) return false;
    *reward = 1.0;
    return true;
  };
  EllipsoidCloud() {
    for (int j = 0; j < n; ++j) {
      states.col(j) << 1.0 + j, 0.3 * (j % 3);
      start(j) = 0.1 * (j % 7);
    }
    network.set_input_scaling(Box(Eigen::Vector2d(1.0, 0.0), Eigen::Vector2d(12.0, 0.6)));
    for (int j = 0; j < n; ++j) {
      network.AddNeuron(network.ToFeatureSpace(states.col(j)),
                        Eigen::Vector2d(0.05 + 0.02 * (j % 4), 0.2 + 0.15 * (j % 3)), 0.0, 0.0);
    }
    actions << -1.0, 0.0, 1.0;
  }
  // The largest start value among the neurons whose Gaussian at u is >= exp(-2) (clip 2).
  double Top(const Eigen::VectorXd& u) const {
    double top = 0.0;
    for (int i = 0; i < n; ++i) {
      const double e = ((u - network.center(i)).array() / network.sigma(i).array()).square().sum();
      if (std::exp(-0.5 * e) >= std::exp(-2.0)) top = std::max(top, start(i));
    }
    return top;
  }
  // One Jacobi sweep (every pattern on one level) with clip 2 and no truncation.
  Eigen::VectorXd Sweep(const ValueReading& reading, RbfNetwork* backed_up) const {
    PatternValueIteration::Options options;
    options.reading = reading;
    options.clip_sigmas = 2.0;
    options.gamma = 0.9;
    options.max_sweeps = 1;
    options.cutoff_sigmas = 12.0;
    Eigen::VectorXd values = start;
    *backed_up = network;
    PatternValueIteration(options).Run(Plane(), actions, ending, states, std::vector<int>(n, 0),
                                       &values, backed_up);
    return values;
  }
};

// One Jacobi sweep with the clipped density-weighted sum equals the backup computed here from
// the network itself.
TEST(PatternValueIterationTest, DiagonalWidthsPerNeuronGiveTheBackupOfTheNetwork) {
  const EllipsoidCloud cloud;
  const int n = cloud.n;
  ValueReading sum;
  sum.kind = ValueReading::Kind::kSum;
  RbfNetwork backed_up(2);
  const Eigen::VectorXd values = cloud.Sweep(sum, &backed_up);
  // The reference: w = V / D on the start values, read at each successor, clipped at the best
  // start value among the neurons whose Gaussian there is >= exp(-2).
  const Eigen::VectorXd density = NeuronDensity(cloud.network, cloud.states);
  RbfNetwork weighted = cloud.network;
  weighted.set_weights(cloud.start.cwiseQuotient(density));
  for (int j = 0; j < n; ++j) {
    const double best = ReferenceBackup(
        Plane(), cloud.network, cloud.actions, cloud.ending, cloud.states.col(j),
        [&](const Eigen::VectorXd& next, const Eigen::VectorXd& u) {
          return 0.9 * std::min(weighted.Evaluate(next), cloud.Top(u));
        });
    EXPECT_NEAR(values(j), std::min(best, 1.0), 1e-12) << "pattern " << j;
  }
  EXPECT_NEAR(values(0), 1.0, 1e-12);  // x = 1 steps onto the goal
  // The weights written back are the backed-up values over the density.
  for (int j = 0; j < n; ++j) EXPECT_NEAR(backed_up.weight(j), values(j) / density(j), 1e-12);
}

// The geometric reading: w_i = ln max(V_i, floor) - beta ln D_i, and a successor is worth
// exp(N / D) D^beta (clipped like the sum), with N and D summed here neuron by neuron. Start
// values of 0 (every seventh pattern) meet the log floor.
TEST(PatternValueIterationTest, GeometricReadingGivesTheBackupOfItsFormula) {
  const EllipsoidCloud cloud;
  const int n = cloud.n;
  ValueReading geometric;
  geometric.kind = ValueReading::Kind::kGeometric;
  geometric.density_exponent = 0.4;
  geometric.log_floor = 1e-3;
  RbfNetwork backed_up(2);
  const Eigen::VectorXd values = cloud.Sweep(geometric, &backed_up);
  const Eigen::VectorXd density = NeuronDensity(cloud.network, cloud.states);
  Eigen::VectorXd w(n);
  for (int i = 0; i < n; ++i) {
    w(i) = std::log(std::max(cloud.start(i), 1e-3)) - 0.4 * std::log(density(i));
  }
  for (int j = 0; j < n; ++j) {
    const double best = ReferenceBackup(
        Plane(), cloud.network, cloud.actions, cloud.ending, cloud.states.col(j),
        [&](const Eigen::VectorXd& /*next*/, const Eigen::VectorXd& u) {
          double numerator = 0.0, mass = 0.0;
          for (int i = 0; i < n; ++i) {
            const double e =
                ((u - cloud.network.center(i)).array() / cloud.network.sigma(i).array())
                    .square()
                    .sum();
            numerator += w(i) * std::exp(-0.5 * e);
            mass += std::exp(-0.5 * e);
          }
          const double v = std::exp(numerator / mass) * std::pow(mass, 0.4);
          return 0.9 * std::min(v, cloud.Top(u));
        });
    EXPECT_NEAR(values(j), std::min(best, 1.0), 1e-12) << "pattern " << j;
  }
  EXPECT_NEAR(values(0), 1.0, 1e-12);
  for (int j = 0; j < n; ++j) {
    EXPECT_NEAR(backed_up.weight(j),
                std::log(std::max(values(j), 1e-3)) - 0.4 * std::log(density(j)), 1e-12);
  }
}

// Separated neurons (each pattern sees only itself): the geometric reading backs up gamma^k
// exactly, as the sum does, and its weights are k ln gamma.
TEST(PatternValueIterationTest, GeometricReadingOfSeparatedPatternsIsGammaToTheSteps) {
  Problem p = MakeLine(0.01);
  for (int j = 0; j < 10; ++j) p.levels[j] = j;
  PatternValueIteration::Options options;
  options.reading.kind = ValueReading::Kind::kGeometric;
  options.reading.density_exponent = 0.5;
  options.gamma = 0.9;
  options.max_sweeps = 1;
  Eigen::VectorXd values = Eigen::VectorXd::Zero(10);
  PatternValueIteration(options).Run(Line(), p.actions, LineEnding, p.states, p.levels, &values,
                                     &p.network);
  for (int j = 0; j < 10; ++j) {
    EXPECT_NEAR(values(j), std::pow(0.9, j), 1e-12) << "x = " << j + 1;
    EXPECT_NEAR(p.network.weight(j), j * std::log(0.9), 1e-9);
  }
}

// The cutoff is per successor: a neuron enters a successor's backup only if it lies within
// cutoff_sigmas of its widths of that successor in every dimension, although the pattern's
// candidates (the box around all its successors) are wider. One Jacobi sweep over a cloud of
// 80 neurons with widths per neuron, both shapes, against sums computed here neuron by neuron;
// the truncation is made to matter (cutoff 1.5), and two threads give the same bits.
TEST(PatternValueIterationTest, EachSuccessorSumsTheNeuronsWithinItsOwnCutoff) {
  const int n = 80;
  Rng rng(5);
  const Eigen::MatrixXd states =
      UniformPoints(Box(Eigen::Vector2d(1.0, 0.0), Eigen::Vector2d(9.0, 1.0)), n, &rng);
  Eigen::VectorXd start(n);
  for (int j = 0; j < n; ++j) start(j) = 0.05 + 0.9 * std::abs(std::sin(3.0 * j));
  Eigen::MatrixXd actions(1, 7);
  actions << -1.0, -2.0 / 3, -1.0 / 3, 0.0, 1.0 / 3, 2.0 / 3, 1.0;
  auto ending = [](CRef z, double* reward) {
    if (z(0) > 0.5) return false;
    *reward = 1.0;
    return true;
  };
  for (const auto shape : {RbfNetwork::Shape::kIsotropic, RbfNetwork::Shape::kDiagonal}) {
    RbfNetwork network(2, shape);
    network.set_input_scaling(Box(Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(10.0, 1.0)));
    for (int j = 0; j < n; ++j) {
      const Eigen::VectorXd sigma =
          shape == RbfNetwork::Shape::kIsotropic
              ? Eigen::VectorXd::Constant(1, 0.04 + 0.01 * (j % 3))
              : Eigen::VectorXd(Eigen::Vector2d(0.03 + 0.01 * (j % 4), 0.08 + 0.04 * (j % 3)));
      network.AddNeuron(network.ToFeatureSpace(states.col(j)), sigma, 0.0, 0.0);
    }
    PatternValueIteration::Options options;
    options.reading.kind = ValueReading::Kind::kSum;
    options.gamma = 0.9;
    options.max_sweeps = 1;
    options.cutoff_sigmas = 1.5;
    Eigen::VectorXd values = start, threaded = start;
    RbfNetwork backed_up = network, backed_up2 = network;
    PatternValueIteration(options).Run(Plane(), actions, ending, states, std::vector<int>(n, 0),
                                       &values, &backed_up);
    options.threads = 2;
    PatternValueIteration(options).Run(Plane(), actions, ending, states, std::vector<int>(n, 0),
                                       &threaded, &backed_up2);
    EXPECT_EQ(values, threaded);
    const Eigen::VectorXd density = NeuronDensity(network, states);
    double largest_truncation = 0.0;
    for (int j = 0; j < n; ++j) {
      const double best = ReferenceBackup(
          Plane(), network, actions, ending, states.col(j),
          [&](const Eigen::VectorXd&, const Eigen::VectorXd& u) {
            double within = 0.0, all = 0.0;
            for (int i = 0; i < n; ++i) {
              const Eigen::ArrayXd t =
                  (u - network.center(i)).array() /
                  network.sigma(i).array().replicate(2 / network.sigma_size(), 1);
              const double term = start(i) / density(i) * std::exp(-0.5 * t.square().sum());
              all += term;
              if ((t.abs() <= 1.5).all()) within += term;
            }
            largest_truncation = std::max(largest_truncation, all - within);
            return 0.9 * within;
          });
      EXPECT_NEAR(values(j), std::min(best, 1.0), 1e-12) << "pattern " << j;
    }
    EXPECT_GT(largest_truncation, 1e-3);  // the cutoff left out neurons that matter
  }
}

TEST(PatternValueIterationTest, ClippingStopsTheDensityWeightedSumFromInflating) {
  // Overlapping neurons: the density-weighted sum's gain exceeds 1 and its values climb past
  // what any successor can deliver (gamma times the goal's reward); clipped to the best value
  // within 2 widths, no non-ending pattern exceeds gamma.
  PatternValueIteration::Options options;
  options.reading.kind = ValueReading::Kind::kSum;
  options.gamma = 0.95;
  options.max_sweeps = 60;
  Problem plain = MakeLine(0.15), clipped = MakeLine(0.15);
  Eigen::VectorXd plain_values = Eigen::VectorXd::Zero(10), clipped_values = plain_values;
  PatternValueIteration(options).Run(Line(), plain.actions, LineEnding, plain.states,
                                     plain.levels, &plain_values, &plain.network);
  options.clip_sigmas = 2.0;
  PatternValueIteration(options).Run(Line(), clipped.actions, LineEnding, clipped.states,
                                     clipped.levels, &clipped_values, &clipped.network);
  EXPECT_GT(plain_values.tail(9).maxCoeff(), 0.95 + 1e-3) << plain_values.transpose();
  EXPECT_LE(clipped_values.tail(9).maxCoeff(), 0.95 + 1e-12) << clipped_values.transpose();
  EXPECT_NEAR(clipped_values(0), 1.0, 1e-12);  // x = 1 steps onto the goal
  EXPECT_GT(clipped_values.minCoeff(), 0.0);
}

// The line with a model that cannot step past x = 10.2 (NaN successor).
class LineWithAWall final : public Dynamics {
 public:
  LineWithAWall()
      : Dynamics(1, 1, 1.0, Box(Eigen::VectorXd::Constant(1, -1.0), Eigen::VectorXd::Ones(1))) {}
  std::unique_ptr<Dynamics> Clone() const override { return std::make_unique<LineWithAWall>(); }

 private:
  void DoStep(CRef state, CRef action, Eigen::VectorXd* next) const override {
    *next = state + action;
    if ((*next)(0) > 10.2) (*next)(0) = std::nan("");
  }
};

TEST(PatternValueIterationTest, FailedStepsAreWorthNothingAndCounted) {
  Problem p = MakeLine(0.01);
  PatternValueIteration::Options options;
  options.reading.kind = ValueReading::Kind::kSum;
  options.gamma = 0.9;
  options.max_sweeps = 20;
  Eigen::VectorXd values = Eigen::VectorXd::Zero(10);
  const auto summary = PatternValueIteration(options).Run(LineWithAWall(), p.actions, LineEnding,
                                                          p.states, p.levels, &values, &p.network);
  EXPECT_EQ(summary.failed_successors, 1);    // x = 10 with a = +1
  EXPECT_EQ(summary.terminal_successors, 1);  // x = 1 with a = -1 reaches the goal
  for (int j = 0; j < 10; ++j) EXPECT_NEAR(values(j), std::pow(0.9, j), 1e-12);
}

TEST(PatternValueIterationTest, EndingPatternsKeepTheirReward) {
  Problem p = MakeLine(0.01);
  p.states(0, 0) = 0.25;  // the first pattern is a goal state itself
  p.network = RbfNetwork(1);
  p.network.set_input_scaling(Box(Eigen::VectorXd::Constant(1, 0.0), Eigen::VectorXd::Constant(1, 10.0)));
  NeuronPlacement placement;
  placement.count = 10;
  placement.sigma = 0.01;
  PlaceNeuronsOnPatterns(placement, p.states, Eigen::VectorXd::Zero(10), &p.network);
  Eigen::VectorXd values = Eigen::VectorXd::Zero(10);
  const auto summary = PatternValueIteration().Run(Line(), p.actions, LineEnding, p.states,
                                                   p.levels, &values, &p.network);
  EXPECT_EQ(summary.terminal_patterns, 1);
  EXPECT_EQ(values(0), 1.0);
}

TEST(PatternValueIterationTest, NeuronDensityCountsCrowding) {
  RbfNetwork network(1);
  for (int i = 0; i < 3; ++i) network.AddNeuron(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Ones(1), 7.0, 0.5);
  network.AddNeuron(Eigen::VectorXd::Constant(1, 100.0), Eigen::VectorXd::Ones(1), 1.0, 0.0);
  Eigen::MatrixXd points(1, 2);
  points << 0.0, 1.0;
  const Eigen::VectorXd density = NeuronDensity(network, points);
  EXPECT_NEAR(density(0), 3.0, 1e-12);
  EXPECT_NEAR(density(1), 3.0 * std::exp(-0.5), 1e-12);
}

TEST(PatternValueIterationTest, BadInputIsRejectedNamingTheProblem) {
  Problem p = MakeLine(0.01);
  Eigen::VectorXd values = Eigen::VectorXd::Zero(10);
  const PatternValueIteration vi;
  auto expect_throw = [](auto&& call, const char* needle) {
    try {
      call();
      ADD_FAILURE() << "no exception, expected one mentioning " << needle;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  Eigen::VectorXd short_values = Eigen::VectorXd::Zero(9);
  expect_throw([&] { vi.Run(Line(), p.actions, LineEnding, p.states, p.levels, &short_values, &p.network); },
               "values");
  expect_throw([&] { vi.Run(Line(), p.actions, LineEnding, p.states, p.levels, nullptr, &p.network); },
               "null");
  Eigen::VectorXd nan_values = values;
  nan_values(3) = std::nan("");
  expect_throw([&] { vi.Run(Line(), p.actions, LineEnding, p.states, p.levels, &nan_values, &p.network); },
               "finite");
  RbfNetwork thresholded = p.network;
  thresholded.AddNeuron(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Ones(1), 1.0, 0.0);
  expect_throw([&] { vi.Run(Line(), p.actions, LineEnding, p.states, p.levels, &values, &thresholded); },
               "neurons");
  Eigen::MatrixXd moved = p.states;
  moved(0, 4) += 0.5;
  expect_throw([&] { vi.Run(Line(), p.actions, LineEnding, moved, p.levels, &values, &p.network); },
               "not on state 4");
  PatternValueIteration::Options bad;
  bad.gamma = 1.5;
  expect_throw([&] { PatternValueIteration{bad}; }, "gamma");
}

}  // namespace
}  // namespace vfa
