#include "compare_argmax/compare_argmax.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "autoland/autoland.h"
#include "autoland/autoland_config.h"
#include "autoland/autoland_evaluation.h"
#include "common/config_archive.h"
#include "common/output.h"
#include "common/patterns_csv.h"
#include "common/seeded_subset.h"
#include "common/split.h"
#include "vfa/assert.h"
#include "vfa/atomic_file.h"
#include "vfa/dynamics/aircraft_dynamics.h"
#include "vfa/dynamics/aircraft_model.h"
#include "vfa/dynamics/autoland.h"
#include "vfa/learned_projection.h"
#include "vfa/local_rbf_network.h"
#include "vfa/projected_value.h"
#include "vfa/random.h"
#include "vfa/solvers/make_action_maximizer.h"

namespace vfa::experiments {
namespace {

using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

// A seeded uniform subset of `count` of the indices [0, n) (partial Fisher-Yates), in order.
std::vector<int> SampleIndices(int n, int count, Rng* rng) {
  std::vector<int> index = PartialShuffle(n, count, rng);
  index.resize(std::min(count, n));
  std::sort(index.begin(), index.end());
  return index;
}

// The rows of an episode CSV (AutolandEpisodeCsv: t, 5 state and 2 action columns in paper
// units; the last row has no action) as (state, action) pairs in SI.
struct EpisodeRow {
  Eigen::VectorXd state, action;  // action empty on the final row
};

std::vector<EpisodeRow> ReadEpisodeCsv(const std::string& path) {
  std::istringstream in(ReadFile(path));
  std::string line;
  const std::string header = "t,d_x_km,d_h_km,alpha_deg,v_x_kmh,v_h_kmh,p_kn,r_deg";
  auto fail = [&path](int line_number, const std::string& why) {
    throw std::runtime_error("ReadEpisodeCsv(): " + path + ": line " + std::to_string(line_number) +
                             ": " + why);
  };
  if (!std::getline(in, line) || line != header) fail(1, "the header is not '" + header + "'");
  std::vector<EpisodeRow> rows;
  int line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    std::vector<std::string> fields = SplitList(line, ',', true);
    if (!line.empty() && line.back() == ',') fields.emplace_back();  // getline drops it
    if (fields.size() != 8u) fail(line_number, std::to_string(fields.size()) + " fields, expected 8");
    // The final state has no action: its last two fields are empty.
    const bool last = fields[6].empty() && fields[7].empty();
    Eigen::VectorXd values(last ? 5 : 7);
    for (size_t k = 1; k <= static_cast<size_t>(values.size()); ++k) {
      try {
        size_t used = 0;
        values(k - 1) = std::stod(fields[k], &used);
        if (used != fields[k].size() || !std::isfinite(values(k - 1))) throw std::out_of_range("");
      } catch (const std::exception&) {
        fail(line_number, "field " + std::to_string(k + 1) + " is not a finite number");
      }
    }
    EpisodeRow row;
    row.state = dynamics::AircraftStateFromPaperUnits(values.head(5));
    if (!last) row.action = dynamics::AircraftActionFromPaperUnits(values.tail(2));
    rows.push_back(std::move(row));
  }
  return rows;
}

AutolandConfig SavedConfig(const std::string& load_dir) {
  const nlohmann::json saved = SavedAutolandConfig(load_dir);
  AutolandConfig config;
  JsonReader reader(saved, load_dir + "/config.json");
  // Unknown keys are tolerated on purpose: only the task, projection and integrator are used,
  // and a DIR written by an older or newer autoland may differ in the method's other keys.
  config.Serialize(&reader);
  return config;
}

double Mean(const std::vector<double>& v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  double sum = 0;
  for (double x : v) sum += x;
  return sum / static_cast<double>(v.size());
}

}  // namespace

std::vector<std::string> CompareArgmaxConfig::MaximizerList() const {
  std::vector<std::string> names;
  for (const std::string& part : SplitList(maximizers)) {
    const bool setting = part.find('=') != std::string::npos && part.find(':') == std::string::npos;
    if (setting && !names.empty()) {
      names.back() += "," + part;
    } else {
      names.push_back(part);
    }
  }
  return names;
}

bool CompareArgmaxConfig::IsValid(std::string* error) const {
  std::ostringstream out;
  if (projection != "auto" && projection != "learned" && projection != "true") {
    out << "projection is '" << projection << "', expected auto, learned or true";
  } else if (pattern_states < 0 || episode_states < 0 || start_states < 0) {
    out << "pattern_states, episode_states and start_states must be >= 0";
  } else if (pattern_states + episode_states + start_states < 1) {
    out << "pattern_states + episode_states + start_states is 0, expected >= 1";
  } else if (!(tolerance >= 0)) {
    out << "tolerance is " << tolerance << ", expected >= 0";
  } else if (repeats < 1) {
    out << "repeats is " << repeats << ", expected >= 1";
  } else if (MaximizerList().empty()) {
    out << "maximizers is empty";
  } else {
    try {
      solvers::MakeActionMaximizer(reference);
    } catch (const std::invalid_argument& e) {
      out << "reference: " << e.what();
    }
    for (const std::string& name : MaximizerList()) {
      if (out.tellp() > 0) break;
      try {
        solvers::MakeActionMaximizer(name);
      } catch (const std::invalid_argument& e) {
        out << "maximizers: " << e.what();
      }
    }
    if (out.tellp() == 0) return true;
  }
  if (error != nullptr) *error = out.str();
  return false;
}

std::vector<DecisionState> SampleDecisionStates(const CompareArgmaxConfig& config,
                                                const std::string& load_dir) {
  const AutolandConfig saved = SavedConfig(load_dir);
  std::vector<DecisionState> states;
  Rng rng(config.seed);
  if (config.pattern_states > 0 && fs::exists(load_dir + "/patterns.csv")) {
    const LabelledPatterns p = ReadPatternsCsv(load_dir + "/patterns.csv");
    std::vector<int> airborne;
    for (int j = 0; j < p.size(); ++j) {
      if (p.steps(j) >= 0 && p.states(dynamics::kDh, j) > 0) airborne.push_back(j);
    }
    for (int k : SampleIndices(static_cast<int>(airborne.size()), config.pattern_states, &rng)) {
      states.push_back({p.states.col(airborne[k]), std::nullopt, "patterns"});
    }
  }
  if (config.episode_states > 0) {
    std::vector<DecisionState> rows;
    for (int e = 0; fs::exists(load_dir + "/episode_" + std::to_string(e) + ".csv"); ++e) {
      const std::vector<EpisodeRow> episode =
          ReadEpisodeCsv(load_dir + "/episode_" + std::to_string(e) + ".csv");
      for (size_t t = 0; t + 1 < episode.size(); ++t) {
        if (episode[t].action.size() == 0 || !(episode[t].state(dynamics::kDh) > 0)) continue;
        DecisionState s{episode[t].state, std::nullopt, "episodes"};
        if (t > 0) s.previous_action = episode[t - 1].action;
        rows.push_back(std::move(s));
      }
    }
    for (int k : SampleIndices(static_cast<int>(rows.size()), config.episode_states, &rng)) {
      states.push_back(rows[k]);
    }
  }
  if (config.start_states > 0) {
    const dynamics::AutolandTask task(saved.task.ToOptions());
    for (const Eigen::VectorXd& z : EvaluationStarts(task, config.start_states, config.seed)) {
      states.push_back({z, std::nullopt, "starts"});
    }
  }
  return states;
}

nlohmann::json CompareMaximizers(const CompareArgmaxConfig& config, const Dynamics& model,
                                 const RbfNetwork& value_function,
                                 const std::vector<DecisionState>& states) {
  std::string error;
  if (!config.IsValid(&error)) throw std::invalid_argument("CompareMaximizers(): " + error);
  VFA_THROW_UNLESS(!states.empty(), "CompareMaximizers(): no decision states");
  VFA_THROW_UNLESS(value_function.dim() == model.state_size(),
                   "CompareMaximizers(): the value function has dimension "
                       << value_function.dim() << ", the model's state size is "
                       << model.state_size());
  const std::vector<std::string> names = config.MaximizerList();
  const int m = static_cast<int>(names.size()), n = static_cast<int>(states.size());
  std::vector<std::unique_ptr<ActionMaximizer>> maximizers;
  for (const std::string& name : names) maximizers.push_back(solvers::MakeActionMaximizer(name));
  const std::unique_ptr<ActionMaximizer> reference = solvers::MakeActionMaximizer(config.reference);
  const Box& bounds = model.action_bounds();

  const double nan = std::numeric_limits<double>::quiet_NaN();
  Eigen::MatrixXd value = Eigen::MatrixXd::Constant(m, n, ActionValue::kUndefined);
  Eigen::MatrixXd evaluations = Eigen::MatrixXd::Zero(m, n), seconds = Eigen::MatrixXd::Zero(m, n);
  Eigen::VectorXd reference_value(n), grid_reference(n);
  std::vector<std::string> skipped(m);
  std::vector<int> failed(m, 0), out_of_bounds(m, 0);
  std::vector<std::string> last_message(m);
  for (int s = 0; s < n; ++s) {
    const DecisionState& d = states[s];
    ProjectedValue q(model, value_function, d.state);
    // Large per-pattern value functions: the same values through a local truncated network.
    RbfNetwork local(value_function.dim());
    Box region;
    if (value_function.num_neurons() >= 2000 && SuccessorRegion(model, d.state, &region)) {
      local = LocalRbfNetwork(value_function, region);
      q.set_local(&local, region);
    }
    VFA_THROW_UNLESS(d.state.size() == model.state_size(),
                     "CompareMaximizers(): state " << s << " has size " << d.state.size()
                                                   << ", expected " << model.state_size());
    // Episode CSVs round actions to 10 digits in paper units, which can put a bang-bang action
    // a rounding error outside the bounds: clamp it back.
    Eigen::VectorXd previous_action;
    if (d.previous_action) {
      VFA_THROW_UNLESS(d.previous_action->size() == model.action_size(),
                       "CompareMaximizers(): previous action " << s << " has size "
                                                               << d.previous_action->size());
      previous_action = d.previous_action->cwiseMax(bounds.lower).cwiseMin(bounds.upper);
    }
    const Eigen::VectorXd* previous = d.previous_action ? &previous_action : nullptr;
    const ActionChoice ref = reference->Maximize(q, previous);
    grid_reference(s) = ref.ok ? ref.value : ActionValue::kUndefined;
    reference_value(s) = grid_reference(s);
    for (int k = 0; k < m; ++k) {
      if (!skipped[k].empty()) continue;
      ActionChoice choice;
      const Clock::time_point begin = Clock::now();
      try {
        for (int r = 0; r < config.repeats; ++r) choice = maximizers[k]->Maximize(q, previous);
      } catch (const std::invalid_argument& e) {
        // What q cannot offer (an exact gradient for LD_*): the same for every state.
        skipped[k] = e.what();
        continue;
      }
      seconds(k, s) = std::chrono::duration<double>(Clock::now() - begin).count() / config.repeats;
      evaluations(k, s) = choice.evaluations;
      last_message[k] = choice.message;
      if (!choice.ok) {
        ++failed[k];
        continue;
      }
      if (!bounds.Contains(choice.action)) ++out_of_bounds[k];
      value(k, s) = choice.value;
      reference_value(s) = std::max(reference_value(s), choice.value);
    }
  }

  nlohmann::json rows = nlohmann::json::array();
  nlohmann::json decisions = nlohmann::json::array();
  for (int k = 0; k < m; ++k) {
    nlohmann::json row = {{"maximizer", names[k]}};
    if (!skipped[k].empty()) {
      row["skipped"] = skipped[k];
      rows.push_back(row);
      continue;
    }
    std::vector<double> values, shortfalls, evals, times;
    nlohmann::json by_source = nlohmann::json::object();
    int within = 0, compared = 0;
    for (int s = 0; s < n; ++s) {
      evals.push_back(evaluations(k, s));
      times.push_back(seconds(k, s));
      if (!std::isfinite(reference_value(s))) continue;  // nobody found a finite value
      ++compared;
      const double shortfall = std::isfinite(value(k, s)) ? reference_value(s) - value(k, s) : nan;
      const bool ok = std::isfinite(shortfall) && shortfall <= config.tolerance;
      within += ok;
      nlohmann::json& src = by_source[states[s].source];
      if (src.is_null()) src = {{"decisions", 0}, {"within_tolerance", 0}, {"shortfall_sum", 0.0}};
      src["decisions"] = src["decisions"].get<int>() + 1;
      src["within_tolerance"] = src["within_tolerance"].get<int>() + (ok ? 1 : 0);
      if (std::isfinite(shortfall)) {
        values.push_back(value(k, s));
        shortfalls.push_back(shortfall);
        src["shortfall_sum"] = src["shortfall_sum"].get<double>() + shortfall;
      }
      decisions.push_back({k, s, value(k, s), reference_value(s), evaluations(k, s), seconds(k, s)});
    }
    for (auto& [source, src] : by_source.items()) {
      src["share_within_tolerance"] = src["within_tolerance"].get<double>() / src["decisions"].get<int>();
      src["mean_shortfall"] = src["shortfall_sum"].get<double>() / src["decisions"].get<int>();
      src.erase("shortfall_sum");
    }
    row["decisions"] = compared;
    row["mean_value"] = Mean(values);
    row["mean_shortfall"] = Mean(shortfalls);
    row["max_shortfall"] =
        shortfalls.empty() ? nan : *std::max_element(shortfalls.begin(), shortfalls.end());
    row["share_within_tolerance"] = compared > 0 ? static_cast<double>(within) / compared : nan;
    row["mean_evaluations"] = Mean(evals);
    row["mean_microseconds"] = 1e6 * Mean(times);
    row["failed_decisions"] = failed[k];
    row["out_of_bounds"] = out_of_bounds[k];
    row["by_source"] = by_source;
    row["last_message"] = last_message[k];
    rows.push_back(row);
  }
  std::vector<double> finite_reference, grid_gap;
  for (int s = 0; s < n; ++s) {
    if (!std::isfinite(reference_value(s))) continue;
    finite_reference.push_back(reference_value(s));
    if (std::isfinite(grid_reference(s))) grid_gap.push_back(reference_value(s) - grid_reference(s));
  }
  nlohmann::json counts = nlohmann::json::object();
  for (const DecisionState& d : states) counts[d.source] = counts.value(d.source, 0) + 1;
  return {{"states", n},
          {"states_by_source", counts},
          {"states_without_finite_value", n - static_cast<int>(finite_reference.size())},
          {"reference", config.reference},
          {"mean_reference_value", Mean(finite_reference)},
          {"mean_reference_gain_over_reference_grid", Mean(grid_gap)},
          {"tolerance", config.tolerance},
          {"maximizers", rows},
          {"decisions", decisions}};
}

nlohmann::json RunCompareArgmax(const CompareArgmaxConfig& config, const std::string& load_dir,
                                const std::string& out_dir) {
  std::string error;
  if (!config.IsValid(&error)) throw std::invalid_argument("RunCompareArgmax(): " + error);
  VFA_THROW_UNLESS(!load_dir.empty(), "RunCompareArgmax(): no DIR to load (--load DIR)");
  const AutolandConfig saved = SavedConfig(load_dir);
  const std::string projection = config.projection == "auto" ? saved.projection : config.projection;
  const RbfNetwork value_function = RbfNetwork::Load(load_dir + "/value_function.txt");
  std::unique_ptr<Dynamics> model;
  std::string model_text;
  if (projection == "true") {
    model = dynamics::MakeAircraftDynamics(saved.integrator);
    model_text = "true model (" + saved.integrator + ")";
  } else {
    model = std::make_unique<LearnedProjection>(LearnedProjection::Load(load_dir + "/p_plus.txt"));
    model_text = "learned P+ (" + load_dir + "/p_plus.txt)";
  }
  const std::vector<DecisionState> states = SampleDecisionStates(config, load_dir);
  VFA_THROW_UNLESS(!states.empty(), "RunCompareArgmax(): " << load_dir
                                        << " gave no decision states (no patterns.csv, no "
                                           "episode_*.csv, start_states = 0)");
  EnsureDirectory(out_dir);
  WriteJson(out_dir + "/config.json", {{"config", ConfigToJson(config)},
                                       {"load", load_dir},
                                       {"projection_used", projection},
                                       {"build", BuildInfo()}});
  std::fprintf(stderr, "compare-argmax: %zu states, %zu maximizers, %s, V with %d neurons\n",
               states.size(), config.MaximizerList().size(), model_text.c_str(),
               value_function.num_neurons());
  nlohmann::json results = CompareMaximizers(config, *model, value_function, states);
  results["model"] = model_text;
  results["has_exact_gradient"] = model->has_analytic_action_jacobian();
  const nlohmann::json decisions = results["decisions"];
  results.erase("decisions");
  WriteJson(out_dir + "/results.json", results);

  std::ostringstream csv;
  csv.precision(10);
  csv << "maximizer,decisions,mean_value,mean_shortfall,max_shortfall,share_within_tolerance,"
         "mean_evaluations,mean_microseconds,failed_decisions,out_of_bounds,skipped\n";
  auto number = [](const nlohmann::json& row, const char* key) {
    return row.contains(key) && row[key].is_number() ? row[key].get<double>()
                                                     : std::numeric_limits<double>::quiet_NaN();
  };
  for (const auto& row : results["maximizers"]) {
    csv << '"' << row["maximizer"].get<std::string>() << '"';
    for (const char* key : {"decisions", "mean_value", "mean_shortfall", "max_shortfall",
                            "share_within_tolerance", "mean_evaluations", "mean_microseconds",
                            "failed_decisions", "out_of_bounds"}) {
      csv << ',' << number(row, key);
    }
    csv << ',' << (row.contains("skipped") ? 1 : 0) << '\n';
  }
  WriteFileAtomically(out_dir + "/comparison.csv", csv.str());
  std::vector<std::vector<double>> table;
  for (const auto& d : decisions) {
    std::vector<double> r;
    for (const auto& x : d) r.push_back(x.is_number() ? x.get<double>() : -INFINITY);
    table.push_back(std::move(r));
  }
  WriteCsv(out_dir + "/decisions.csv",
           {"maximizer_index", "state_index", "value", "reference", "evaluations", "seconds"},
           table);
  return results;
}

}  // namespace vfa::experiments
