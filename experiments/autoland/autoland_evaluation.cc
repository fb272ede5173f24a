#include "autoland/autoland_evaluation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>
#include <thread>
#include <utility>

#include "common/progress.h"
#include "vfa/assert.h"
#include "vfa/dynamics/aircraft_model.h"
#include "vfa/held_action_dynamics.h"
#include "vfa/local_rbf_network.h"
#include "vfa/parallel_for.h"
#include "vfa/pattern_value_iteration.h"
#include "vfa/projected_value.h"
#include "vfa/random.h"
#include "vfa/solvers/make_action_maximizer.h"
#include "vfa/statistics.h"

namespace vfa::experiments {

namespace {

// q(a) = reading(N(P+(z, a)), D(P+(z, a))) from the two projected networks.
class ReadProjectedValue final : public ActionValue {
 public:
  ReadProjectedValue(const ActionValue& numerator, const ActionValue& density,
                     const ValueReading& reading)
      : numerator_(numerator), density_(density), reading_(reading) {}
  const Box& action_bounds() const override { return numerator_.action_bounds(); }

 private:
  void DoValues(const Eigen::MatrixXd& actions, Eigen::VectorXd* values) const override {
    Eigen::VectorXd mass;
    numerator_.Values(actions, values);
    density_.Values(actions, &mass);
    for (Eigen::Index j = 0; j < values->size(); ++j) {
      // A failed step stays kUndefined.
      if (std::isfinite((*values)(j))) (*values)(j) = reading_.Value((*values)(j), mass(j));
    }
  }
  bool DoHasGradient() const override { return numerator_.has_gradient(); }
  bool DoValueAndGradient(CRef action, double* value, Eigen::VectorXd* gradient) const override {
    double n = 0.0, d = 0.0;
    Eigen::VectorXd gn, gd;
    if (!numerator_.ValueAndGradient(action, &n, &gn) || !density_.ValueAndGradient(action, &d, &gd)) {
      return false;
    }
    reading_.ValueAndGradient(n, d, gn, gd, value, gradient);
    return true;
  }
  const ActionValue& numerator_;
  const ActionValue& density_;
  ValueReading reading_;
};

// q(a) = max_k q_k(a): the greedy over several value functions (draw_combine=max). The
// gradient is the largest member's, which is q's wherever the maximum is unique.
class MaxActionValue final : public ActionValue {
 public:
  explicit MaxActionValue(std::vector<const ActionValue*> members) : members_(std::move(members)) {}
  const Box& action_bounds() const override { return members_.front()->action_bounds(); }

 private:
  void DoValues(const Eigen::MatrixXd& actions, Eigen::VectorXd* values) const override {
    members_.front()->Values(actions, values);
    Eigen::VectorXd other;
    for (std::size_t k = 1; k < members_.size(); ++k) {
      members_[k]->Values(actions, &other);
      *values = values->cwiseMax(other);
    }
  }
  bool DoHasGradient() const override {
    return std::all_of(members_.begin(), members_.end(),
                       [](const ActionValue* m) { return m->has_gradient(); });
  }
  bool DoValueAndGradient(CRef action, double* value, Eigen::VectorXd* gradient) const override {
    *value = kUndefined;
    bool any = false;
    Eigen::VectorXd g;
    for (const ActionValue* m : members_) {
      double v = kUndefined;
      if (m->ValueAndGradient(action, &v, &g) && (!any || v > *value)) {
        *value = v;
        *gradient = g;
        any = true;
      }
    }
    return any;
  }
  std::vector<const ActionValue*> members_;
};

// The dimension check of `method` (GreedyController's constructor, AddValueFunction).
void CheckStateDimension(const char* method, const RbfNetwork& value_function,
                         const Dynamics& projection) {
  VFA_THROW_UNLESS(value_function.dim() == projection.state_size(),
                   method << ": the value function has dimension " << value_function.dim()
                          << ", the state has " << projection.state_size());
}

}  // namespace

GreedyController::GreedyController(std::shared_ptr<const Dynamics> projection,
                                   std::shared_ptr<const RbfNetwork> value_function,
                                   std::string argmax, int local_neurons, ValueReading reading)
    : AircraftController(projection ? projection->action_bounds() : Box()),
      projection_(std::move(projection)),
      value_functions_{std::move(value_function)},
      reading_(reading),
      argmax_name_(std::move(argmax)),
      local_neurons_(local_neurons) {
  const RbfNetwork* first = value_functions_.front().get();
  VFA_THROW_UNLESS(projection_ != nullptr && first != nullptr,
                   "GreedyController(): null projection or value function");
  std::string error;
  VFA_THROW_UNLESS(reading_.IsValid(&error), "GreedyController(): reading: " << error);
  if (reading_.needs_density()) density_ = std::make_shared<RbfNetwork>(DensityNetwork(*first));
  CheckStateDimension("GreedyController()", *first, *projection_);
  argmax_ = solvers::MakeActionMaximizer(argmax_name_);
  local_indexes_.push_back(LocalIndexFor(value_functions_.front()));
  if (density_ != nullptr && local_indexes_.front() != nullptr) {
    local_density_index_ = std::make_shared<const LocalRbfIndex>(density_);
  }
}

std::shared_ptr<const LocalRbfIndex> GreedyController::LocalIndexFor(
    const std::shared_ptr<const RbfNetwork>& value_function) const {
  if (local_neurons_ <= 0 || value_function->num_neurons() < local_neurons_) return nullptr;
  return std::make_shared<const LocalRbfIndex>(value_function);
}

void GreedyController::set_terminal(TerminalTest terminal, double gamma) {
  VFA_THROW_UNLESS(!terminal || !reading_.needs_density(),
                   "GreedyController::set_terminal(): available only for the plain sum "
                   "(value_average=sum)");
  VFA_THROW_UNLESS(gamma > 0.0 && gamma <= 1.0,
                   "GreedyController::set_terminal(): gamma is " << gamma << ", expected in (0, 1]");
  terminal_ = std::move(terminal);
  gamma_ = gamma;
}

void GreedyController::AddValueFunction(std::shared_ptr<const RbfNetwork> value_function) {
  VFA_THROW_UNLESS(value_function != nullptr, "GreedyController::AddValueFunction(): null network");
  VFA_THROW_UNLESS(!reading_.needs_density(), "GreedyController::AddValueFunction(): available "
                                              "only for the plain sum (value_average=sum)");
  CheckStateDimension("GreedyController::AddValueFunction()", *value_function, *projection_);
  local_indexes_.push_back(LocalIndexFor(value_function));
  value_functions_.push_back(std::move(value_function));
}

void GreedyController::Reset() {
  has_previous_ = false;
  failed_decisions_ = 0;
}

std::unique_ptr<dynamics::AircraftController> GreedyController::Clone() const {
  // Built without local_neurons, so that no index is built again; the originals are shared.
  auto copy = std::make_unique<GreedyController>(std::shared_ptr<const Dynamics>(projection_->Clone()),
                                                 value_functions_.front(), argmax_name_);
  copy->local_neurons_ = local_neurons_;
  copy->local_indexes_ = local_indexes_;
  copy->local_density_index_ = local_density_index_;
  copy->density_ = density_;  // shared, not rebuilt per clone
  copy->reading_ = reading_;
  copy->terminal_ = terminal_;
  copy->gamma_ = gamma_;
  copy->value_functions_ = value_functions_;
  return copy;
}

void GreedyController::DoAct(CRef state, std::mt19937_64* /*rng*/, Eigen::VectorXd* action) {
  const Box& bounds = action_bounds();
  if (!has_previous_) previous_ = 0.5 * (bounds.lower + bounds.upper);
  // Networks this large (those with an index) are evaluated through their local network over
  // the successors' region.
  Box region;
  const bool has_region =
      std::any_of(local_indexes_.begin(), local_indexes_.end(),
                  [](const std::shared_ptr<const LocalRbfIndex>& index) { return index != nullptr; }) &&
      SuccessorRegion(*projection_, state, &region);
  // One q per value function (several under draw_combine=max), each with its local network;
  // the locals are all built before any q points at one.
  std::vector<RbfNetwork> locals;
  for (std::size_t k = 0; k < value_functions_.size(); ++k) {
    locals.push_back(has_region && local_indexes_[k] ? local_indexes_[k]->Local(region)
                                                     : RbfNetwork(value_functions_[k]->dim()));
  }
  std::vector<std::unique_ptr<ProjectedValue>> qs;
  std::vector<const ActionValue*> members;
  for (std::size_t k = 0; k < value_functions_.size(); ++k) {
    qs.push_back(std::make_unique<ProjectedValue>(*projection_, *value_functions_[k], state));
    if (terminal_) qs.back()->set_terminal(terminal_, gamma_);
    if (has_region && local_indexes_[k]) qs.back()->set_local(&locals[k], region);
    members.push_back(qs.back().get());
  }
  // A reading of N and D (one value function only: AddValueFunction refuses it).
  RbfNetwork local_density(projection_->state_size());
  std::unique_ptr<ProjectedValue> mass;
  std::unique_ptr<ReadProjectedValue> read_value;
  if (density_ != nullptr) {
    mass = std::make_unique<ProjectedValue>(*projection_, *density_, state);
    if (has_region && local_density_index_) {
      local_density = local_density_index_->Local(region);
      mass->set_local(&local_density, region);
    }
    read_value = std::make_unique<ReadProjectedValue>(*qs.front(), *mass, reading_);
  }
  std::unique_ptr<MaxActionValue> maximum;
  if (members.size() > 1) maximum = std::make_unique<MaxActionValue>(members);
  const ActionValue& value = read_value ? static_cast<const ActionValue&>(*read_value)
                             : maximum  ? static_cast<const ActionValue&>(*maximum)
                                        : *qs.front();
  const ActionChoice choice = argmax_->Maximize(value, has_previous_ ? &previous_ : nullptr);
  if (choice.ok) {
    *action = choice.action;
  } else {
    *action = previous_;
    ++failed_decisions_;
  }
  previous_ = *action;
  has_previous_ = true;
}

double LandingReward::operator()(CRef touchdown, const Box& target) const {
  if (preferred.dim() == 0) return 1.0;
  VFA_THROW_UNLESS(preferred.dim() == touchdown.size() && target.dim() == touchdown.size(),
                   "LandingReward(): preferred region of dimension "
                       << preferred.dim() << ", state of " << touchdown.size());
  double way_to_edge = 0;  // 0 inside the preferred box, 1 on the target region's edge
  for (int i : {dynamics::kDx, dynamics::kAlpha, dynamics::kVx, dynamics::kVh}) {
    const double x = touchdown[i];
    double part = 0;
    if (x < preferred.lower[i] && preferred.lower[i] > target.lower[i]) {
      part = (preferred.lower[i] - x) / (preferred.lower[i] - target.lower[i]);
    } else if (x > preferred.upper[i] && preferred.upper[i] < target.upper[i]) {
      part = (x - preferred.upper[i]) / (target.upper[i] - preferred.upper[i]);
    }
    way_to_edge = std::max(way_to_edge, std::min(part, 1.0));
  }
  return 1.0 - (1.0 - edge_reward) * way_to_edge;
}

TerminalTest TaskEndings(const dynamics::AutolandTask& task, LandingReward landing) {
  // Shared, so that copying the test (once per greedy decision) does not copy the task's boxes.
  auto shared = std::make_shared<const dynamics::AutolandTask>(task);
  return [shared, landing = std::move(landing)](CRef z, double* reward) {
    const dynamics::AutolandOutcome outcome = shared->Classify(z, 1);
    *reward = outcome == dynamics::AutolandOutcome::kLanded
                  ? landing(z, shared->options().target_region)
                  : 0.0;
    return outcome != dynamics::AutolandOutcome::kInFlight;
  };
}

TerminalTest TaskFailures(const dynamics::AutolandTask& task) {
  const TerminalTest endings = TaskEndings(task);
  // A landing answers "goes on", so that q there stays V(P+(z, a)) like every flying successor.
  return [endings](CRef z, double* reward) { return endings(z, reward) && *reward == 0.0; };
}

std::unique_ptr<GreedyController> MakeGreedy(const AutolandConfig& config,
                                             const dynamics::AutolandTask& task,
                                             std::shared_ptr<const Dynamics> forward,
                                             std::shared_ptr<const RbfNetwork> value_function) {
  std::string error;
  VFA_THROW_UNLESS(config.IsValid(&error), "MakeGreedy(): " << error);
  VFA_THROW_UNLESS(forward != nullptr, "MakeGreedy(): null forward model");
  if (config.greedy_hold > 1) {
    forward = std::make_shared<HeldActionDynamics>(*forward, config.greedy_hold);
  }
  auto greedy = std::make_unique<GreedyController>(std::move(forward), std::move(value_function),
                                                   config.argmax, config.local_neurons,
                                                   config.value_reading());
  if (config.greedy_backup == "bellman") {
    greedy->set_terminal(TaskEndings(task, ConfiguredLandingReward(config)),
                         std::pow(config.gamma, config.greedy_hold));
  } else if (config.greedy_backup == "veto") {
    greedy->set_terminal(TaskFailures(task), 1.0);
  }
  return greedy;
}

std::unique_ptr<GreedyController> MakeGreedy(
    const AutolandConfig& config, const dynamics::AutolandTask& task,
    std::shared_ptr<const Dynamics> forward,
    const std::vector<std::shared_ptr<const RbfNetwork>>& value_functions) {
  VFA_THROW_UNLESS(!value_functions.empty(), "MakeGreedy(): no value function");
  std::unique_ptr<GreedyController> greedy =
      MakeGreedy(config, task, std::move(forward), value_functions.front());
  for (std::size_t k = 1; k < value_functions.size(); ++k) {
    greedy->AddValueFunction(value_functions[k]);
  }
  return greedy;
}

std::vector<Eigen::VectorXd> EvaluationStarts(const dynamics::AutolandTask& task, int runs,
                                              std::uint64_t seed) {
  return SeededStarts(task, runs, seed, 0x5eedu);
}

std::vector<Eigen::VectorXd> SeededStarts(const dynamics::AutolandTask& task, int runs,
                                          std::uint64_t seed, std::uint32_t stream) {
  std::vector<Eigen::VectorXd> starts;
  for (int k = 0; k < runs; ++k) {
    std::seed_seq seeds{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                        stream, static_cast<std::uint32_t>(k)};
    Rng rng(seeds);
    starts.push_back(task.SampleStart(&rng));
  }
  return starts;
}

std::vector<dynamics::AutolandEpisode> FlyEpisodes(const Dynamics& truth,
                                                   const dynamics::AutolandTask& task,
                                                   const dynamics::AircraftController& controller,
                                                   const std::vector<Eigen::VectorXd>& starts,
                                                   std::uint64_t seed, int threads, int traces,
                                                   const std::string& label) {
  const int runs = static_cast<int>(starts.size());
  const int workers =
      threads > 0 ? threads : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  std::vector<dynamics::AutolandEpisode> episodes(starts.size());
  ProgressReporter progress(label + " episodes", runs);
  struct Worker {
    std::unique_ptr<Dynamics> model;
    std::unique_ptr<dynamics::AircraftController> policy;
  };
  try {
    ParallelFor(
        runs, workers, [&] { return Worker{truth.Clone(), controller.Clone()}; },
        [&](Worker& worker, int k) {
          std::seed_seq seeds{static_cast<std::uint32_t>(seed),
                              static_cast<std::uint32_t>(seed >> 32), 0xe1u,
                              static_cast<std::uint32_t>(k)};
          Rng rng(seeds);
          episodes[k] = dynamics::RunAutolandEpisode(*worker.model, task, worker.policy.get(),
                                                     starts[k], &rng, k < traces);
          progress.Tick();
        });
  } catch (const std::exception& e) {
    throw std::runtime_error("FlyEpisodes(" + label + "): " + e.what());
  }
  return episodes;
}

nlohmann::json FlyBaselines(const dynamics::AircraftDynamics& truth,
                            const dynamics::AutolandTask& task,
                            const std::vector<Eigen::VectorXd>& starts, std::uint64_t seed,
                            int threads, std::vector<std::string>* names,
                            std::vector<std::vector<dynamics::AutolandEpisode>>* episodes) {
  VFA_THROW_UNLESS(names != nullptr && episodes != nullptr, "FlyBaselines(): null output");
  const Box& bounds = truth.action_bounds();
  std::vector<std::pair<std::string, std::unique_ptr<dynamics::AircraftController>>> policies;
  policies.emplace_back("random", std::make_unique<dynamics::RandomController>(bounds));
  policies.emplace_back("constant", std::make_unique<dynamics::ConstantController>(
                                        bounds, Eigen::VectorXd::Zero(2)));
  policies.emplace_back("reference", std::make_unique<dynamics::ReferenceController>(truth.model()));
  nlohmann::json baselines = nlohmann::json::object();
  for (auto& [name, policy] : policies) {
    episodes->push_back(FlyEpisodes(truth, task, *policy, starts, seed, threads, 0, name));
    names->push_back(name);
    baselines[name] = EpisodeStatistics(episodes->back());
  }
  return baselines;
}

std::string SuccessRateLine(const std::string& name, const nlohmann::json& s) {
  char line[512];
  std::snprintf(line, sizeof(line), "  %-10s %4d / %-4d = %.3f  (95%% Wilson [%.3f, %.3f])",
                name.c_str(), s["successes"].get<int>(), s["runs"].get<int>(),
                s["success_rate"].get<double>(), s["ci95_low"].get<double>(),
                s["ci95_high"].get<double>());
  std::string text = line;
  text += "  outcomes:";
  for (const auto& [k, v] : s["outcomes"].items()) {
    if (v.get<int>() > 0) text += " " + k + " " + std::to_string(v.get<int>());
  }
  return text + "\n";
}

std::string StageTimesLine(const nlohmann::json& seconds) {
  std::string text = "stage times [s]:";
  char item[128];
  for (const auto& [k, v] : seconds.items()) {
    std::snprintf(item, sizeof(item), " %s %.1f", k.c_str(), v.get<double>());
    text += item;
  }
  return text + "\n";
}

nlohmann::json EpisodeStatistics(const std::vector<dynamics::AutolandEpisode>& episodes) {
  const int runs = static_cast<int>(episodes.size());
  nlohmann::json outcomes = nlohmann::json::object();
  for (const dynamics::AutolandOutcome o : dynamics::kAutolandEndings) outcomes[ToString(o)] = 0;
  int successes = 0;
  double steps = 0, landed_steps = 0;
  int min_landed = std::numeric_limits<int>::max(), max_landed = -1;
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(5);
  Eigen::VectorXd low = Eigen::VectorXd::Constant(5, std::numeric_limits<double>::infinity());
  Eigen::VectorXd high = -low;
  int touchdowns = 0;
  for (const dynamics::AutolandEpisode& e : episodes) {
    const std::string name = ToString(e.outcome);
    outcomes[name] = outcomes[name].get<int>() + 1;
    steps += e.steps;
    if (e.outcome == dynamics::AutolandOutcome::kLanded) {
      ++successes;
      landed_steps += e.steps;
      min_landed = std::min(min_landed, e.steps);
      max_landed = std::max(max_landed, e.steps);
    }
    if (e.outcome == dynamics::AutolandOutcome::kLanded ||
        e.outcome == dynamics::AutolandOutcome::kCrashed) {
      const Eigen::VectorXd paper = dynamics::AircraftStateToPaperUnits(e.final_state);
      sum += paper;
      low = low.cwiseMin(paper);
      high = high.cwiseMax(paper);
      ++touchdowns;
    }
  }
  const Interval ci = WilsonInterval95(successes, std::max(runs, 1));
  auto vec = [](const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); };
  nlohmann::json touchdown = {{"count", touchdowns},
                              {"units", {"km", "km", "deg", "km/h", "km/h"}}};
  if (touchdowns > 0) {
    touchdown["mean"] = vec(sum / touchdowns);
    touchdown["min"] = vec(low);
    touchdown["max"] = vec(high);
  }
  return {{"runs", runs},
          {"successes", successes},
          {"success_rate", runs > 0 ? static_cast<double>(successes) / runs : 0.0},
          {"ci95_low", ci.lower},
          {"ci95_high", ci.upper},
          {"outcomes", outcomes},
          {"mean_steps", runs > 0 ? steps / runs : 0.0},
          {"mean_landed_steps", successes > 0 ? landed_steps / successes : -1.0},
          {"min_landed_steps", successes > 0 ? min_landed : -1},
          {"max_landed_steps", max_landed},
          {"touchdown", touchdown}};
}

namespace {
struct RegionLimit {
  int component;     // index of the state (paper units: km, km, deg, km/h, km/h)
  const char* name;  // the results.json key's stem
  const char* shown; // in the summary line
  const char* unit;
};
// d_h is not a limit of the target region (a touchdown is d_h <= 0 by definition).
constexpr RegionLimit kRegionLimits[] = {{0, "d_x", "d_x", "km"},
                                         {2, "alpha", "alpha", "deg"},
                                         {3, "v_x", "V_x", "km/h"},
                                         {4, "v_h", "V_h", "km/h"}};
}  // namespace

nlohmann::json CrashLimits(const std::vector<dynamics::AutolandEpisode>& episodes,
                           const dynamics::AutolandTask& task) {
  const Box& region = task.options().target_region;
  const Eigen::VectorXd low = dynamics::AircraftStateToPaperUnits(region.lower);
  const Eigen::VectorXd high = dynamics::AircraftStateToPaperUnits(region.upper);
  nlohmann::json counts = nlohmann::json::object(), limits = nlohmann::json::object();
  for (const RegionLimit& l : kRegionLimits) {
    counts[std::string(l.name) + "_low"] = 0;
    counts[std::string(l.name) + "_high"] = 0;
    limits[l.name] = {low(l.component), high(l.component)};
  }
  int crashed = 0;
  for (const dynamics::AutolandEpisode& e : episodes) {
    if (e.outcome != dynamics::AutolandOutcome::kCrashed) continue;
    ++crashed;
    const Eigen::VectorXd paper = dynamics::AircraftStateToPaperUnits(e.final_state);
    for (const RegionLimit& l : kRegionLimits) {
      const int k = l.component;
      for (const bool below : {true, false}) {
        if (below ? !(paper(k) < low(k)) : !(paper(k) > high(k))) continue;
        nlohmann::json& n = counts[std::string(l.name) + (below ? "_low" : "_high")];
        n = n.get<int>() + 1;
      }
    }
  }
  counts["crashed"] = crashed;
  counts["limits"] = limits;
  return counts;
}

std::string CrashLimitsLine(const nlohmann::json& c) {
  if (c.value("crashed", 0) == 0) return "";
  std::string text = "crashes (" + std::to_string(c["crashed"].get<int>()) +
                     ") miss the target region's limits:";
  char item[128];
  for (const RegionLimit& l : kRegionLimits) {
    const nlohmann::json& range = c["limits"][l.name];
    for (int side = 0; side < 2; ++side) {
      const int n = c[std::string(l.name) + (side == 0 ? "_low" : "_high")].get<int>();
      if (n == 0) continue;
      std::snprintf(item, sizeof(item), " %s %s %g %s %d", l.shown, side == 0 ? "<" : ">",
                    range[side].get<double>(), l.unit, n);
      text += item;
    }
  }
  return text + "\n";
}

}  // namespace vfa::experiments
