// One decision of the greedy policy (eq. 3): the paper's 40 candidates vs NLopt, on the same q.
//
// Problems (each q has a known or reference maximum, so the counters show the value gap):
// - bump2d:    a Gaussian bump (height 1, width 0.3) at (0.37, 1.61) in [-1, 2] x [0, 3]; max 1.
// - bound2d:   -(a0 - 3)^2 - (a1 - 0.37)^2 on [0, 1]^2; max -4 at (1, 0.37) on a bound.
// - twobumps:  a wide bump (0.6, width 0.3) at (0.2, 0.2) plus a narrow one (1, width 0.06) at
//              (0.83, 0.71) that falls between the 6 x 6 grid nodes; reference max from a
//              BOBYQA polish of the narrow peak.
// - aircraft:  q(a) = V(P+(z, a)) with the Euler AircraftDynamics (action <thrust, pitch rate>)
//              at a typical approach state and a seeded random 30-neuron RBF placed around the
//              reachable successors (needs no run; see `trained`), neuron widths
//              0.005-0.02 in the [0, 1]^5 feature space: deliberately rugged over the actions;
//              aircraft-smooth: the same with widths 0.03-0.08. Reference max from
//              a 201 x 201 grid polished by BOBYQA. Gradients through P+ are finite differences
//              (the model has no analytic action Jacobian), so LD_* run with gradient=inexact and
//              each gradient costs 5 model steps although it counts as 1 evaluation.
// - trained:   only when the environment variable VFA_BENCH_AUTOLAND_DIR names a `vfa autoland
//              --out DIR`: q(a) = V(P+(z, a)) with DIR/value_function.txt, DIR/p_plus.txt as a
//              LearnedProjection if it exists (exact action Jacobian, so LD_* run as they are)
//              or else the Euler AircraftDynamics, at the same approach state as `aircraft`.
//              Reference as for `aircraft`. (`vfa compare-argmax --load DIR` compares the
//              maximisers over many states; this times one decision side by side.)
// Counters: evals = q evaluations per decision, value = q reached, gap = reference - value.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "vfa/action_maximizer.h"
#include "vfa/dynamics/aircraft_dynamics.h"
#include "vfa/dynamics/autoland.h"
#include "vfa/learned_projection.h"
#include "vfa/projected_value.h"
#include "vfa/random.h"
#include "vfa/rbf_network.h"
#include "vfa/solvers/make_action_maximizer.h"

namespace {

using vfa::ActionChoice;
using vfa::ActionValue;
using vfa::Box;

// q from plain functions with their exact gradients (the benchmark's own copy; benchmarks do
// not depend on tests/).
class FunctionValue final : public ActionValue {
 public:
  using Value = std::function<double(const Eigen::VectorXd&)>;
  using Gradient = std::function<Eigen::VectorXd(const Eigen::VectorXd&)>;
  FunctionValue(Box bounds, Value value, Gradient gradient)
      : bounds_(std::move(bounds)), value_(std::move(value)), gradient_(std::move(gradient)) {}
  const Box& action_bounds() const override { return bounds_; }

 private:
  void DoValues(const Eigen::MatrixXd& actions, Eigen::VectorXd* values) const override {
    for (Eigen::Index j = 0; j < actions.cols(); ++j) (*values)(j) = value_(actions.col(j));
  }
  bool DoHasGradient() const override { return true; }
  bool DoValueAndGradient(vfa::CRef action, double* value, Eigen::VectorXd* gradient) const override {
    const Eigen::VectorXd a = action;
    *value = value_(a);
    *gradient = gradient_(a);
    return true;
  }
  Box bounds_;
  Value value_;
  Gradient gradient_;
};

Eigen::VectorXd Vec2(double x, double y) {
  Eigen::VectorXd v(2);
  v << x, y;
  return v;
}

double Bump(const Eigen::VectorXd& a, const Eigen::VectorXd& c, double s, double h) {
  return h * std::exp(-(a - c).squaredNorm() / (2 * s * s));
}
Eigen::VectorXd BumpGradient(const Eigen::VectorXd& a, const Eigen::VectorXd& c, double s, double h) {
  return -Bump(a, c, s, h) * (a - c) / (s * s);
}

// A problem: q plus its reference maximum.
struct Problem {
  std::unique_ptr<ActionValue> q;
  double reference = 0.0;
};

// The best of a fine polish from `start` and `value_at_start`.
double Polish(const ActionValue& q, const Eigen::VectorXd& start) {
  const auto polish = vfa::solvers::MakeActionMaximizer(
      "nlopt:LN_BOBYQA,starts=1,candidates=grid+previous-2,xtol_rel=0,xtol_abs=1e-12,ftol_rel=0,"
      "max_evaluations=5000");
  return polish->Maximize(q, &start).value;
}

struct Aircraft {
  vfa::dynamics::AircraftDynamics model;
  vfa::RbfNetwork value{5};
  Eigen::VectorXd state{5};
  // Neuron widths uniform in [sigma_low, sigma_high] (feature space, state box -> [0, 1]^5).
  Aircraft(double sigma_low, double sigma_high) {
    // 25 km out, 7 km up, alpha 0.05 rad, 180 m/s, sinking 20 m/s (dynamics_benchmark.cc).
    state << 25000.0, 7000.0, 0.05, 180.0, -20.0;
    value.set_input_scaling(vfa::dynamics::AutolandTask::DefaultStateBox());
    vfa::Rng rng(7);
    const Eigen::MatrixXd actions = vfa::UniformPoints(model.action_bounds(), 30, &rng);
    Eigen::MatrixXd successors;
    model.StepMany(state, actions, &successors);
    for (Eigen::Index j = 0; j < actions.cols(); ++j) {
      Eigen::VectorXd mu = value.ToFeatureSpace(successors.col(j));
      for (Eigen::Index k = 0; k < mu.size(); ++k) mu(k) += vfa::Uniform(-0.01, 0.01, &rng);
      value.AddNeuron(mu, Eigen::VectorXd::Constant(1, vfa::Uniform(sigma_low, sigma_high, &rng)),
                      vfa::Uniform(0.2, 1.0, &rng), 0.0);
    }
  }
};

// A trained autoland value function and its P+ (learned if DIR has p_plus.txt, else the true
// Euler model), at the `aircraft` approach state.
struct Trained {
  std::unique_ptr<vfa::Dynamics> model;
  vfa::RbfNetwork value;
  Eigen::VectorXd state{5};
  explicit Trained(const std::string& dir)
      : value(vfa::RbfNetwork::Load(dir + "/value_function.txt")) {
    if (std::filesystem::exists(dir + "/p_plus.txt")) {
      model = std::make_unique<vfa::LearnedProjection>(
          vfa::LearnedProjection::Load(dir + "/p_plus.txt"));
    } else {
      model = std::make_unique<vfa::dynamics::AircraftDynamics>();
    }
    state << 25000.0, 7000.0, 0.05, 180.0, -20.0;
  }
};

Problem MakeProblem(const std::string& name) {
  Problem p;
  if (name == "bump2d") {
    const Eigen::VectorXd c = Vec2(0.37, 1.61);
    p.q = std::make_unique<FunctionValue>(
        Box(Vec2(-1, 0), Vec2(2, 3)), [c](const Eigen::VectorXd& a) { return Bump(a, c, 0.3, 1); },
        [c](const Eigen::VectorXd& a) { return BumpGradient(a, c, 0.3, 1); });
    p.reference = 1.0;
  } else if (name == "bound2d") {
    p.q = std::make_unique<FunctionValue>(Box(Vec2(0, 0), Vec2(1, 1)), [](const Eigen::VectorXd& a) {
      return -(a(0) - 3) * (a(0) - 3) - (a(1) - 0.37) * (a(1) - 0.37);
    }, [](const Eigen::VectorXd& a) { return Vec2(-2 * (a(0) - 3), -2 * (a(1) - 0.37)); });
    p.reference = -4.0;
  } else if (name == "twobumps") {
    p.q = std::make_unique<FunctionValue>(Box(Vec2(0, 0), Vec2(1, 1)), [](const Eigen::VectorXd& a) {
      return Bump(a, Vec2(0.2, 0.2), 0.3, 0.6) + Bump(a, Vec2(0.83, 0.71), 0.06, 1.0);
    }, [](const Eigen::VectorXd& a) {
      return Eigen::VectorXd(BumpGradient(a, Vec2(0.2, 0.2), 0.3, 0.6) +
                             BumpGradient(a, Vec2(0.83, 0.71), 0.06, 1.0));
    });
    p.reference = Polish(*p.q, Vec2(0.83, 0.71));
  } else if (name == "trained") {
    // Shared, immutable, never freed; built only if the environment names a DIR.
    static const Trained* trained = new Trained(std::getenv("VFA_BENCH_AUTOLAND_DIR"));
    p.q = std::make_unique<vfa::ProjectedValue>(*trained->model, trained->value, trained->state);
    const ActionChoice dense = vfa::solvers::MakeActionMaximizer("grid-40401")->Maximize(*p.q);
    p.reference = std::max(dense.value, Polish(*p.q, dense.action));
  } else {
    // Shared, immutable, never freed (benchmark registration outlives any scope).
    static const Aircraft* rugged = new Aircraft(0.005, 0.02);
    static const Aircraft* smooth = new Aircraft(0.03, 0.08);
    const Aircraft* aircraft = name == "aircraft-smooth" ? smooth : rugged;
    p.q = std::make_unique<vfa::ProjectedValue>(aircraft->model, aircraft->value, aircraft->state);
    const ActionChoice dense = vfa::solvers::MakeActionMaximizer("grid-40401")->Maximize(*p.q);
    p.reference = std::max(dense.value, Polish(*p.q, dense.action));
  }
  return p;
}

void Decide(benchmark::State& state, const std::string& problem_name, const std::string& method) {
  Problem problem;
  try {
    problem = MakeProblem(problem_name);
  } catch (const std::exception& e) {  // e.g. a VFA_BENCH_AUTOLAND_DIR without value_function.txt
    state.SkipWithError(e.what());
    return;
  }
  std::string spec = method;
  // The aircraft's gradient is a finite-difference estimate: say so explicitly.
  if (problem_name.rfind("aircraft", 0) == 0 && method.rfind("nlopt:LD_", 0) == 0) spec += ",gradient=inexact";
  if (problem_name == "trained" && method.rfind("nlopt:LD_", 0) == 0 && !problem.q->has_gradient()) {
    spec += ",gradient=inexact";
  }
  const auto maximizer = vfa::solvers::MakeActionMaximizer(spec);
  ActionChoice choice;
  for (auto _ : state) {
    choice = maximizer->Maximize(*problem.q);
    benchmark::DoNotOptimize(choice.value);
  }
  if (!choice.ok) {
    state.SkipWithError(choice.message.c_str());
    return;
  }
  state.counters["evals"] = choice.evaluations;
  state.counters["value"] = choice.value;
  state.counters["gap"] = problem.reference - choice.value;
  state.SetItemsProcessed(state.iterations());  // decisions
  state.SetLabel(choice.message);
}

const std::vector<std::string> kMethods = {
    "grid-40",          "random-40",          "nlopt:LN_BOBYQA",
    "nlopt:LN_BOBYQA,starts=1", "nlopt:LN_COBYLA", "nlopt:LN_SBPLX",
    "nlopt:LN_NELDERMEAD", "nlopt:LD_SLSQP",  "nlopt:LD_MMA",
    "nlopt:GN_DIRECT_L", "nlopt:GN_DIRECT_L,polish=none", "nlopt:GN_CRS2_LM"};

const bool kRegistered = [] {
  std::vector<std::string> problems = {"bump2d", "bound2d", "twobumps", "aircraft", "aircraft-smooth"};
  const char* dir = std::getenv("VFA_BENCH_AUTOLAND_DIR");
  if (dir != nullptr && *dir != '\0') problems.push_back("trained");
  for (const std::string& problem : problems) {
    for (const std::string& method : kMethods) {
      const std::string name = "BM_ActionMaximizer_Decide/" + problem + "/" + method;
      benchmark::RegisterBenchmark(name.c_str(), [problem, method](benchmark::State& state) {
        Decide(state, problem, method);
      });
    }
  }
  return true;
}();

}  // namespace
