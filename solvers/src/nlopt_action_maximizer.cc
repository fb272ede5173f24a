// The only NLopt user. The C API is used (nlopt.h, as shipped with Debian's libnlopt-dev, which
// libnlopt-cxx-dev depends on): its nlopt_optimize returns the result code instead of throwing
// it, and the objective trampoline below does its own exception handling, so nothing from
// NLopt's C++ wrapper (which rethrows callback exceptions from optimize()) is needed.
#include "vfa/solvers/nlopt_action_maximizer.h"

#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <numeric>
#include <sstream>
#include <utility>

#include "vfa/assert.h"

namespace vfa::solvers {

namespace {

struct AlgorithmInfo {
  const char* name;
  nlopt_algorithm algorithm;
  bool stochastic = false;  // Draws from NLopt's random number generator.
};

// Box-constrained algorithms that need neither constraints nor a subsidiary local optimiser
// (MLSL and AUGLAG would need one). The name is NLopt's, without the NLOPT_ prefix.
constexpr AlgorithmInfo kAlgorithms[] = {
    {"GN_DIRECT", NLOPT_GN_DIRECT},
    {"GN_DIRECT_L", NLOPT_GN_DIRECT_L},
    {"GN_DIRECT_L_RAND", NLOPT_GN_DIRECT_L_RAND, true},
    {"GN_ORIG_DIRECT_L", NLOPT_GN_ORIG_DIRECT_L},
    {"GN_CRS2_LM", NLOPT_GN_CRS2_LM, true},
    {"GN_ISRES", NLOPT_GN_ISRES, true},
    {"GN_ESCH", NLOPT_GN_ESCH, true},
    {"LN_BOBYQA", NLOPT_LN_BOBYQA},
    {"LN_COBYLA", NLOPT_LN_COBYLA},
    {"LN_NEWUOA_BOUND", NLOPT_LN_NEWUOA_BOUND},
    {"LN_NELDERMEAD", NLOPT_LN_NELDERMEAD},
    {"LN_SBPLX", NLOPT_LN_SBPLX},
    {"LN_PRAXIS", NLOPT_LN_PRAXIS, true},
    {"LD_SLSQP", NLOPT_LD_SLSQP},
    {"LD_MMA", NLOPT_LD_MMA},
    {"LD_CCSAQ", NLOPT_LD_CCSAQ},
    {"LD_LBFGS", NLOPT_LD_LBFGS},
    {"LD_TNEWTON_PRECOND_RESTART", NLOPT_LD_TNEWTON_PRECOND_RESTART},
    {"LD_VAR2", NLOPT_LD_VAR2},
};

std::string StripPrefix(const std::string& name) {
  const std::string prefix = "NLOPT_";
  return name.compare(0, prefix.size(), prefix) == 0 ? name.substr(prefix.size()) : name;
}

const AlgorithmInfo* FindAlgorithm(const std::string& name) {
  const std::string bare = StripPrefix(name);
  for (const AlgorithmInfo& info : kAlgorithms) {
    if (bare == info.name) return &info;
  }
  return nullptr;
}

std::string SupportedList() {
  std::string list;
  for (const AlgorithmInfo& info : kAlgorithms) {
    if (!list.empty()) list += ", ";
    list += info.name;
  }
  return list;
}

std::string ResultName(nlopt_result result) {
  const char* name = nlopt_result_to_string(result);
  return std::string("NLOPT_") + (name != nullptr ? name : "UNKNOWN_RESULT");
}

std::string ExceptionMessage(const std::exception_ptr& error) {
  try {
    std::rethrow_exception(error);
  } catch (const std::exception& e) {
    return e.what();
  } catch (...) {
    return "a non-standard exception";
  }
}

// State shared by every evaluation of one decision (candidates and all runs).
struct Decision {
  const ActionValue* q = nullptr;
  Eigen::VectorXd lower, width;  // Full action space.
  std::vector<int> free_dims;    // Dimensions with width > 0, in order.
  nlopt_opt opt = nullptr;       // The running optimiser (for nlopt_force_stop).

  int evaluations = 0;
  double best_value = ActionValue::kUndefined;
  Eigen::VectorXd best_action;
  double lowest_finite = std::numeric_limits<double>::infinity();
  std::exception_ptr error;

  // Scratch, so the callback does not allocate after the first call.
  Eigen::MatrixXd action;  // action_size x 1, fixed dimensions preset.
  Eigen::VectorXd values, gradient;

  void Record(CRef a, double value) {
    if (!std::isfinite(value)) return;
    lowest_finite = std::min(lowest_finite, value);
    if (value > best_value) {
      best_value = value;
      best_action = a;
    }
  }
  // What an undefined action looks like to NLopt: below everything seen so far.
  double Penalty() const {
    if (!std::isfinite(best_value)) return -1.0;
    return lowest_finite - std::max(1.0, best_value - lowest_finite);
  }
  // u in [0, 1]^m -> the action, clamped so round-off never leaves the bounds.
  void SetAction(const double* u) {
    for (size_t i = 0; i < free_dims.size(); ++i) {
      const int k = free_dims[i];
      const double a = lower(k) + width(k) * u[i];
      action(k, 0) = std::min(std::max(a, lower(k)), lower(k) + width(k));
    }
  }
};

// The NLopt objective. Nothing may propagate out of it into NLopt's C code: any exception is
// kept in the Decision, NLopt is told to stop, and Maximize reports it after nlopt_optimize.
double Objective(unsigned n, const double* u, double* grad, void* data) {
  auto* decision = static_cast<Decision*>(data);
  if (grad != nullptr) std::fill(grad, grad + n, 0.0);
  try {
    decision->SetAction(u);
    ++decision->evaluations;
    double value = ActionValue::kUndefined;
    if (grad != nullptr) {
      if (decision->q->ValueAndGradient(decision->action.col(0), &value,
                                        &decision->gradient)) {
        // Chain rule through a = lower + width .* u.
        for (unsigned i = 0; i < n; ++i) {
          const int k = decision->free_dims[i];
          grad[i] = decision->gradient(k) * decision->width(k);
        }
      }
    } else {
      decision->q->Values(decision->action, &decision->values);
      value = decision->values(0);
    }
    decision->Record(decision->action.col(0), value);
    if (!std::isfinite(value)) {
      if (grad != nullptr) std::fill(grad, grad + n, 0.0);
      return decision->Penalty();
    }
    return value;
  } catch (...) {
    if (!decision->error) decision->error = std::current_exception();
    nlopt_force_stop(decision->opt);
    if (grad != nullptr) std::fill(grad, grad + n, 0.0);
    return decision->Penalty();
  }
}

// NLopt's random number generator is one process-wide state (Debian's libnlopt is built without
// thread-local storage), so runs of stochastic algorithms reseed and use it under this lock;
// deterministic algorithms never touch it and run concurrently.
std::mutex& RandomStateMutex() {
  static std::mutex mutex;
  return mutex;
}

struct OptDeleter {
  void operator()(nlopt_opt opt) const { nlopt_destroy(opt); }
};
using OptPtr = std::unique_ptr<std::remove_pointer_t<nlopt_opt>, OptDeleter>;

}  // namespace

struct NloptActionMaximizer::Impl {
  const AlgorithmInfo* info;
  bool global;
  bool gradient;
  const AlgorithmInfo* polish;  // Null: no polish.
  bool polish_gradient;
};

const char* ToString(NloptActionMaximizer::GradientFallback fallback) {
  switch (fallback) {
    case NloptActionMaximizer::GradientFallback::kFail: return "fail";
    case NloptActionMaximizer::GradientFallback::kInexact: return "inexact";
  }
  return "unknown";
}

NloptActionMaximizer::GradientFallback GradientFallbackFromString(const std::string& name) {
  if (name == "fail") return NloptActionMaximizer::GradientFallback::kFail;
  if (name == "inexact") return NloptActionMaximizer::GradientFallback::kInexact;
  VFA_THROW_UNLESS(false, "GradientFallbackFromString(): unknown gradient fallback '"
                              << name << "', expected fail or inexact");
  return NloptActionMaximizer::GradientFallback::kFail;  // unreachable
}

std::vector<std::string> NloptActionMaximizer::SupportedAlgorithms() {
  std::vector<std::string> names;
  for (const AlgorithmInfo& info : kAlgorithms) names.emplace_back(info.name);
  return names;
}

bool NloptActionMaximizer::Options::IsValid(std::string* error) const {
  auto fail = [error](const std::string& why) {
    if (error != nullptr) *error = "NloptActionMaximizer::Options: " + why;
    return false;
  };
  if (FindAlgorithm(algorithm) == nullptr) {
    return fail("unknown or unsupported NLopt algorithm '" + algorithm +
                "'; supported: " + SupportedList());
  }
  std::string candidate_error;
  if (!candidates.IsValid(&candidate_error)) return fail("candidates: " + candidate_error);
  if (num_starts < 1) return fail("num_starts must be >= 1");
  for (double tol : {xtol_rel, xtol_abs, ftol_rel}) {
    if (!(tol >= 0.0) || !std::isfinite(tol)) {
      return fail("xtol_rel, xtol_abs and ftol_rel must be finite and >= 0");
    }
  }
  if (max_evaluations < 1) return fail("max_evaluations must be >= 1");
  if (polish != "none") {
    const AlgorithmInfo* info = FindAlgorithm(polish);
    if (info == nullptr || info->name[0] != 'L') {
      return fail("polish '" + polish + "' is not none or a supported local algorithm (LN_*, LD_*)");
    }
  }
  return true;
}

NloptActionMaximizer::NloptActionMaximizer() : NloptActionMaximizer(Options{}) {}

NloptActionMaximizer::NloptActionMaximizer(Options options)
    : options_(std::move(options)), candidates_([this] {
        std::string error;
        VFA_THROW_UNLESS(options_.IsValid(&error),
                         "NloptActionMaximizer::NloptActionMaximizer(): " << error);
        return options_.candidates;
      }()) {
  const AlgorithmInfo* info = FindAlgorithm(options_.algorithm);
  options_.algorithm = info->name;
  name_ = std::string("nlopt:") + info->name;
  const AlgorithmInfo* polish = options_.polish == "none" ? nullptr : FindAlgorithm(options_.polish);
  if (polish != nullptr) options_.polish = polish->name;
  impl_ = std::make_unique<Impl>(Impl{info, info->name[0] == 'G', info->name[1] == 'D',
                                      polish, polish != nullptr && polish->name[1] == 'D'});
}

NloptActionMaximizer::~NloptActionMaximizer() = default;

bool NloptActionMaximizer::needs_gradient() const {
  return impl_->gradient || (impl_->global && impl_->polish_gradient);
}

ActionChoice NloptActionMaximizer::DoMaximize(const ActionValue& q,
                                              const Eigen::VectorXd* previous_action) const {
  VFA_THROW_UNLESS(!needs_gradient() || q.has_gradient() ||
                       options_.gradient_fallback == GradientFallback::kInexact,
                   "NloptActionMaximizer::Maximize(): " << options_.algorithm
                       << (impl_->gradient ? "" : " with polish " + options_.polish)
                       << " needs an exact gradient, but the action value's has_gradient() is "
                          "false; use gradient_fallback = inexact or a derivative-free algorithm");
  const Box& bounds = q.action_bounds();
  const int d = bounds.dim();
  ActionChoice choice;

  // Phase 1: the candidate set, one batch.
  const Eigen::MatrixXd candidates = candidates_.Candidates(bounds, previous_action);
  Eigen::VectorXd values;
  choice.evaluations = static_cast<int>(candidates.cols());
  try {
    q.Values(candidates, &values);
  } catch (...) {
    choice.message = name_ + ": the action value threw: " +
                     ExceptionMessage(std::current_exception());
    return choice;
  }

  Decision decision;
  decision.q = &q;
  decision.lower = bounds.lower;
  decision.width = bounds.upper - bounds.lower;
  for (int k = 0; k < d; ++k) {
    if (decision.width(k) > 0) decision.free_dims.push_back(k);
  }
  decision.action = bounds.lower;  // Fixed dimensions keep their single value.
  decision.gradient.resize(d);
  for (Eigen::Index j = 0; j < candidates.cols(); ++j) decision.Record(candidates.col(j), values(j));
  const int m = static_cast<int>(decision.free_dims.size());

  // Starts: the best distinct finite candidates (one for a global algorithm).
  std::vector<Eigen::Index> order(candidates.cols());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&values](Eigen::Index a, Eigen::Index b) { return values(a) > values(b); });
  const int wanted = impl_->global ? 1 : options_.num_starts;
  std::vector<Eigen::Index> starts;
  for (Eigen::Index j : order) {
    if (static_cast<int>(starts.size()) == wanted || !std::isfinite(values(j))) break;
    bool duplicate = false;
    for (Eigen::Index s : starts) duplicate = duplicate || candidates.col(s) == candidates.col(j);
    if (!duplicate) starts.push_back(j);
  }
  // A global algorithm searches the whole box even if no candidate is defined; its x0 is then
  // the box centre.
  std::vector<Eigen::VectorXd> start_points;
  for (Eigen::Index s : starts) start_points.push_back(candidates.col(s));
  if (impl_->global && start_points.empty()) {
    start_points.push_back(bounds.lower + 0.5 * decision.width);
  }

  std::ostringstream message;
  message << name_ << ": ";
  if (m == 0) {
    message << "every action dimension is fixed; the candidate set decides";
  } else if (start_points.empty()) {
    message << "no candidate has a finite value, so there is no start";
  } else {
    // The initial step of the derivative-free local methods: half a grid spacing, since the
    // best candidate is within one grid cell of a local maximum it leads to.
    const std::vector<int> counts =
        CandidateSetMaximizer::GridCounts(bounds, options_.candidates.count);
    std::vector<double> lb(m, 0.0), ub(m, 1.0), step(m), u(m);
    for (int i = 0; i < m; ++i) {
      step[i] = std::min(0.25, 0.5 / std::max(1, counts[decision.free_dims[i]] - 1));
    }
    // One NLopt run from `start` (an action); returns its result code.
    auto run = [&](const AlgorithmInfo& info, const Eigen::VectorXd& start) {
      const bool global = info.name[0] == 'G', gradient = info.name[1] == 'D';
      OptPtr opt(nlopt_create(info.algorithm, static_cast<unsigned>(m)));
      if (!opt) return NLOPT_OUT_OF_MEMORY;
      decision.opt = opt.get();
      nlopt_set_lower_bounds(opt.get(), lb.data());
      nlopt_set_upper_bounds(opt.get(), ub.data());
      nlopt_set_max_objective(opt.get(), &Objective, &decision);
      nlopt_set_xtol_rel(opt.get(), options_.xtol_rel);
      nlopt_set_xtol_abs1(opt.get(), options_.xtol_abs);
      nlopt_set_ftol_rel(opt.get(), options_.ftol_rel);
      nlopt_set_maxeval(opt.get(), options_.max_evaluations);
      if (!global && !gradient) nlopt_set_initial_step(opt.get(), step.data());
      for (int i = 0; i < m; ++i) {
        const int k = decision.free_dims[i];
        u[i] = std::clamp((start(k) - decision.lower(k)) / decision.width(k), 0.0, 1.0);
      }
      double f = 0.0;
      nlopt_result result;
      if (info.stochastic) {
        const std::lock_guard<std::mutex> lock(RandomStateMutex());
        nlopt_srand(static_cast<unsigned long>(options_.seed));
        result = nlopt_optimize(opt.get(), u.data(), &f);
      } else {
        result = nlopt_optimize(opt.get(), u.data(), &f);
      }
      decision.opt = nullptr;
      return result;
    };
    message << start_points.size() << (start_points.size() == 1 ? " run" : " runs") << " (";
    for (size_t r = 0; r < start_points.size() && !decision.error; ++r) {
      message << (r > 0 ? ", " : "")
              << ResultName(run(*impl_->info, start_points[r]));
    }
    message << ")";
    if (impl_->global && impl_->polish && !decision.error && std::isfinite(decision.best_value)) {
      const Eigen::VectorXd best = decision.best_action;
      message << ", polish " << options_.polish << " ("
              << ResultName(run(*impl_->polish, best))
              << ")";
    }
  }

  choice.evaluations += decision.evaluations;
  if (decision.error) {
    choice.message = name_ + ": the action value threw: " + ExceptionMessage(decision.error) +
                     " (NLopt stopped: " + ResultName(NLOPT_FORCED_STOP) + ")";
    return choice;
  }
  if (!std::isfinite(decision.best_value)) {
    message << "; no action with a finite value was found";
    choice.message = message.str();
    return choice;
  }
  choice.ok = true;
  choice.action = decision.best_action;
  choice.value = decision.best_value;
  choice.message = message.str();
  return choice;
}

}  // namespace vfa::solvers
