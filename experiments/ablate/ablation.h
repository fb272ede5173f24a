#pragma once

// `vfa ablate`: sweeps over an experiment's own configuration keys (docs/ablation.md). This
// header is the part without processes: the grid, shards, the manifest and the aggregation.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace vfa::experiments {

/// One `--grid key=v1,v2,...` axis.
struct GridAxis {
  std::string key;
  std::vector<std::string> values;
};
/// Parses "key=v1,v2[,...]", or "key=v1|v2[|...]" when values contain commas.
/// @throws std::invalid_argument naming the text if malformed.
GridAxis ParseGridAxis(const std::string& text);

/// How the ablated experiment is run as a subcommand and how its results are read.
struct AblatableExperiment {
  std::string name;        ///< The subcommand, e.g. "demo".
  std::string runs_flag;   ///< Flag for the evaluation budget (e.g. "--runs"), or empty.
  /// Higher is better for the ranking metric (success rate) or lower (a fit error).
  bool higher_is_better = true;
};
/// The experiments `vfa ablate` knows. @throws std::invalid_argument naming the known ones.
AblatableExperiment FindAblatableExperiment(const std::string& name);
std::vector<std::string> AblatableExperimentNames();

/// One run of a sweep: a combination of grid values and a seed.
struct PlannedRun {
  int index = 0;        ///< Position in the full sweep (combination-major, then seed).
  int combination = 0;  ///< Index of the combination.
  std::vector<std::pair<std::string, std::string>> assignment;  ///< key, value per axis.
  std::uint64_t seed = 0;
  std::string id;       ///< Directory name, e.g. "c003-s2".
};

/// The full sweep: every combination of the axes' values (the first axis varies slowest) times
/// seeds first_seed .. first_seed + seeds - 1.
std::vector<PlannedRun> ExpandGrid(const std::vector<GridAxis>& axes, int seeds,
                                   std::uint64_t first_seed);

/// Parses "i/n" (0 <= i < n). @throws std::invalid_argument.
std::pair<int, int> ParseShard(const std::string& text);
/// The runs of shard i of n: those whose index is i modulo n.
std::vector<PlannedRun> SelectShard(const std::vector<PlannedRun>& runs, int shard, int shards);

/// What one finished run measured, read from its results.json.
struct RunMetrics {
  std::optional<double> success_rate;
  long successes = 0;
  long trials = 0;
  std::map<std::string, long> outcomes;
  std::optional<double> training_seconds;
  std::optional<double> decision_seconds;  ///< Per decision (step).
  std::optional<double> neurons;
  std::optional<double> fit_error;
};
/// Reads the metrics an experiment's results.json reports. Known layouts: a top-level
/// `success_rate`/`successes`/`trials`/`outcomes` (autoland, simulate), per-mode objects
/// (`static`/`dynamic`, summed), and the demo's fit keys. Missing keys stay empty.
RunMetrics ExtractMetrics(const std::string& experiment, const nlohmann::json& results);

/// One row of the table: a combination, over its finished seeds.
struct CombinationRow {
  std::vector<std::pair<std::string, std::string>> assignment;
  int seeds = 0;                      ///< Finished runs in this row.
  std::optional<double> mean_success; ///< Mean of the per-seed success rates.
  std::optional<double> spread;       ///< Sample standard deviation of them (seeds >= 2).
  long successes = 0, trials = 0;     ///< Pooled over seeds.
  std::optional<double> ci95_low, ci95_high;  ///< Pooled Wilson interval.
  std::map<std::string, long> outcomes;       ///< Summed over seeds.
  std::optional<double> training_seconds, decision_seconds, neurons, fit_error;  ///< Means.
  bool best = false;
};
/// Groups finished runs by combination (in sweep order) and marks the best row: highest mean
/// success rate, or, for experiments without one, the best fit error.
std::vector<CombinationRow> Aggregate(const AblatableExperiment& experiment,
                                      const std::vector<PlannedRun>& runs,
                                      const std::map<std::string, RunMetrics>& finished);

/// The table as Markdown and as CSV (one row per combination).
std::string AblationMarkdown(const std::vector<GridAxis>& axes,
                             const std::vector<CombinationRow>& rows);
std::string AblationCsv(const std::vector<GridAxis>& axes, const std::vector<CombinationRow>& rows);

}  // namespace vfa::experiments
