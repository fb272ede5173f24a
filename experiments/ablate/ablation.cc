#include "ablate/ablation.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "common/split.h"
#include "vfa/statistics.h"

namespace vfa::experiments {
namespace {

// The first of `paths` (dotted, e.g. "timing.training_seconds") that holds a number.
std::optional<double> Number(const nlohmann::json& object, const std::vector<const char*>& paths) {
  for (const char* path : paths) {
    const nlohmann::json* node = &object;
    for (const std::string& key : SplitList(path, '.', true)) {
      if (!node->is_object() || !node->contains(key)) {
        node = nullptr;
        break;
      }
      node = &(*node)[key];
    }
    if (node != nullptr && node->is_number()) return node->get<double>();
  }
  return std::nullopt;
}

void AddOutcomes(const nlohmann::json& object, std::map<std::string, long>* outcomes) {
  if (!object.contains("outcomes") || !object["outcomes"].is_object()) return;
  for (const auto& [name, count] : object["outcomes"].items()) {
    if (count.is_number()) (*outcomes)[name] += count.get<long>();
  }
}

std::optional<double> Mean(const std::vector<double>& values) {
  if (values.empty()) return std::nullopt;
  double sum = 0;
  for (double v : values) sum += v;
  return sum / static_cast<double>(values.size());
}

std::string Format(const std::optional<double>& value, const char* format = "%.4g") {
  if (!value) return "-";
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), format, *value);
  return buffer;
}

std::string OutcomeText(const std::map<std::string, long>& outcomes) {
  std::string text;
  for (const auto& [name, count] : outcomes) {
    text += (text.empty() ? "" : " ") + name + "=" + std::to_string(count);
  }
  return text.empty() ? "-" : text;
}

}  // namespace

GridAxis ParseGridAxis(const std::string& text) {
  const std::string::size_type eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size()) {
    throw std::invalid_argument("--grid '" + text + "': expected key=v1,v2[,...]");
  }
  // Values that contain commas themselves (e.g. argmax=nlopt:LD_SLSQP,gradient=inexact) are
  // separated by '|' instead.
  const std::string values = text.substr(eq + 1);
  const char separator = values.find('|') != std::string::npos ? '|' : ',';
  GridAxis axis{text.substr(0, eq), SplitList(values, separator, true)};
  for (const std::string& value : axis.values) {
    if (value.empty()) throw std::invalid_argument("--grid '" + text + "': empty value");
  }
  return axis;
}

std::vector<std::string> AblatableExperimentNames() { return {"autoland", "demo", "pathplan"}; }

AblatableExperiment FindAblatableExperiment(const std::string& name) {
  if (name == "demo") return {"demo", "", false};
  if (name == "autoland") return {"autoland", "--runs", true};
  if (name == "pathplan") return {"pathplan", "--trials", true};
  std::string known;
  for (const std::string& n : AblatableExperimentNames()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("ablate: unknown experiment '" + name + "', expected one of " + known);
}

std::vector<PlannedRun> ExpandGrid(const std::vector<GridAxis>& axes, int seeds,
                                   std::uint64_t first_seed) {
  if (seeds < 1) throw std::invalid_argument("ablate: --seeds must be >= 1");
  int combinations = 1;
  for (const GridAxis& axis : axes) combinations *= static_cast<int>(axis.values.size());
  std::vector<PlannedRun> runs;
  for (int c = 0; c < combinations; ++c) {
    std::vector<std::pair<std::string, std::string>> assignment;
    int rest = c;
    // The last axis varies fastest.
    std::vector<std::string> picked(axes.size());
    for (int a = static_cast<int>(axes.size()) - 1; a >= 0; --a) {
      const int size = static_cast<int>(axes[a].values.size());
      picked[a] = axes[a].values[rest % size];
      rest /= size;
    }
    for (size_t a = 0; a < axes.size(); ++a) assignment.emplace_back(axes[a].key, picked[a]);
    for (int s = 0; s < seeds; ++s) {
      PlannedRun run;
      run.index = static_cast<int>(runs.size());
      run.combination = c;
      run.assignment = assignment;
      run.seed = first_seed + static_cast<std::uint64_t>(s);
      char id[64];
      std::snprintf(id, sizeof(id), "c%03d-s%llu", c, static_cast<unsigned long long>(run.seed));
      run.id = id;
      runs.push_back(std::move(run));
    }
  }
  return runs;
}

std::pair<int, int> ParseShard(const std::string& text) {
  const std::vector<std::string> parts = SplitList(text, '/', true);
  try {
    if (parts.size() == 2) {
      size_t used_i = 0, used_n = 0;
      const int i = std::stoi(parts[0], &used_i);
      const int n = std::stoi(parts[1], &used_n);
      if (used_i == parts[0].size() && used_n == parts[1].size() && n >= 1 && i >= 0 && i < n) {
        return {i, n};
      }
    }
  } catch (const std::exception&) {
  }
  throw std::invalid_argument("--shard '" + text + "': expected i/n with 0 <= i < n");
}

std::vector<PlannedRun> SelectShard(const std::vector<PlannedRun>& runs, int shard, int shards) {
  std::vector<PlannedRun> selected;
  for (const PlannedRun& run : runs) {
    if (run.index % shards == shard) selected.push_back(run);
  }
  return selected;
}

RunMetrics ExtractMetrics(const std::string& experiment, const nlohmann::json& results) {
  RunMetrics m;
  if (experiment == "demo") {
    m.fit_error = Number(results, {"test_rmse_final"});
    m.neurons = Number(results, {"neurons_final"});
    m.training_seconds = Number(results, {"seconds"});
    return m;
  }
  auto read_rate = [&m](const nlohmann::json& object) {
    const auto successes = Number(object, {"successes"});
    const auto trials = Number(object, {"trials", "runs"});
    if (successes && trials) {
      m.successes += static_cast<long>(*successes);
      m.trials += static_cast<long>(*trials);
    }
    AddOutcomes(object, &m.outcomes);
  };
  if (results.contains("success_rate")) {
    read_rate(results);
  } else {
    // Per-mode results (path planning): pooled over the modes present.
    for (const char* mode : {"static", "dynamic"}) {
      if (results.contains(mode) && results[mode].is_object()) read_rate(results[mode]);
    }
  }
  if (m.trials > 0) m.success_rate = static_cast<double>(m.successes) / m.trials;
  m.training_seconds = Number(results, {"training_seconds", "timing.training_seconds",
                                         "training.seconds", "train_seconds"});
  m.decision_seconds = Number(results, {"decision_seconds", "timing.decision_seconds",
                                         "seconds_per_decision", "timing.seconds_per_decision"});
  m.neurons = Number(results, {"neurons", "neurons_final", "training.neurons_final",
                                "fit.neurons_final", "value_function.neurons"});
  m.fit_error = Number(results, {"fit_error", "fit_rmse", "training.rmse_final", "fit.rmse_final",
                                  "value_function.rmse"});
  return m;
}

std::vector<CombinationRow> Aggregate(const AblatableExperiment& experiment,
                                      const std::vector<PlannedRun>& runs,
                                      const std::map<std::string, RunMetrics>& finished) {
  std::map<int, CombinationRow> by_combination;
  std::map<int, std::vector<double>> rates, training, decision, neurons, fit;
  for (const PlannedRun& run : runs) {
    CombinationRow& row = by_combination[run.combination];
    row.assignment = run.assignment;
    const auto it = finished.find(run.id);
    if (it == finished.end()) continue;
    const RunMetrics& m = it->second;
    ++row.seeds;
    if (m.success_rate) rates[run.combination].push_back(*m.success_rate);
    row.successes += m.successes;
    row.trials += m.trials;
    for (const auto& [name, count] : m.outcomes) row.outcomes[name] += count;
    if (m.training_seconds) training[run.combination].push_back(*m.training_seconds);
    if (m.decision_seconds) decision[run.combination].push_back(*m.decision_seconds);
    if (m.neurons) neurons[run.combination].push_back(*m.neurons);
    if (m.fit_error) fit[run.combination].push_back(*m.fit_error);
  }
  std::vector<CombinationRow> rows;
  for (auto& [c, row] : by_combination) {
    const std::vector<double>& r = rates[c];
    row.mean_success = Mean(r);
    if (r.size() >= 2) {
      double ss = 0;
      for (double v : r) ss += (v - *row.mean_success) * (v - *row.mean_success);
      row.spread = std::sqrt(ss / static_cast<double>(r.size() - 1));
    }
    if (row.trials > 0) {
      const Interval wilson = WilsonInterval95(static_cast<int>(row.successes),
                                               static_cast<int>(row.trials));
      row.ci95_low = wilson.lower;
      row.ci95_high = wilson.upper;
    }
    row.training_seconds = Mean(training[c]);
    row.decision_seconds = Mean(decision[c]);
    row.neurons = Mean(neurons[c]);
    row.fit_error = Mean(fit[c]);
    rows.push_back(row);
  }
  int best = -1;
  for (int k = 0; k < static_cast<int>(rows.size()); ++k) {
    const auto& score = experiment.higher_is_better ? rows[k].mean_success : rows[k].fit_error;
    if (!score) continue;
    const auto& best_score =
        best < 0 ? std::optional<double>() : (experiment.higher_is_better ? rows[best].mean_success
                                                                          : rows[best].fit_error);
    if (best < 0 || (experiment.higher_is_better ? *score > *best_score : *score < *best_score)) {
      best = k;
    }
  }
  if (best >= 0) rows[best].best = true;
  return rows;
}

std::string AblationMarkdown(const std::vector<GridAxis>& axes,
                             const std::vector<CombinationRow>& rows) {
  std::ostringstream out;
  out << "|";
  for (const GridAxis& axis : axes) out << " " << axis.key << " |";
  out << " seeds | success (mean) | spread | pooled 95% CI | outcomes | training s | decision s |"
         " neurons | fit error | best |\n|";
  for (size_t k = 0; k < axes.size() + 10; ++k) out << "---|";
  out << "\n";
  for (const CombinationRow& row : rows) {
    out << "|";
    for (const auto& [key, value] : row.assignment) out << " " << value << " |";
    out << " " << row.seeds << " | " << Format(row.mean_success) << " | " << Format(row.spread)
        << " | "
        << (row.ci95_low ? "[" + Format(row.ci95_low) + ", " + Format(row.ci95_high) + "]" : "-")
        << " | " << OutcomeText(row.outcomes) << " | " << Format(row.training_seconds) << " | "
        << Format(row.decision_seconds) << " | " << Format(row.neurons) << " | "
        << Format(row.fit_error) << " | " << (row.best ? "**best**" : "") << " |\n";
  }
  return out.str();
}

std::string AblationCsv(const std::vector<GridAxis>& axes, const std::vector<CombinationRow>& rows) {
  std::ostringstream out;
  for (const GridAxis& axis : axes) out << axis.key << ",";
  out << "seeds,success_mean,success_spread,successes,trials,ci95_low,ci95_high,outcomes,"
         "training_seconds,decision_seconds,neurons,fit_error,best\n";
  auto cell = [](const std::optional<double>& v) { return v ? Format(v, "%.10g") : std::string(); };
  for (const CombinationRow& row : rows) {
    for (const auto& [key, value] : row.assignment) out << value << ",";
    out << row.seeds << "," << cell(row.mean_success) << "," << cell(row.spread) << ","
        << row.successes << "," << row.trials << "," << cell(row.ci95_low) << ","
        << cell(row.ci95_high) << "," << (row.outcomes.empty() ? "" : OutcomeText(row.outcomes))
        << "," << cell(row.training_seconds) << "," << cell(row.decision_seconds) << ","
        << cell(row.neurons) << "," << cell(row.fit_error) << "," << (row.best ? 1 : 0) << "\n";
  }
  return out.str();
}

}  // namespace vfa::experiments
