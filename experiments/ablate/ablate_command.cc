#include "ablate/ablate_command.h"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include "ablate/ablation.h"
#include "common/output.h"
#include "common/process.h"
#include "vfa/atomic_file.h"
#include "vfa/parallel_for.h"


namespace vfa::experiments {
namespace {

namespace fs = std::filesystem;

struct AblateFlags {
  std::string experiment;
  std::vector<std::string> grid;
  std::vector<std::string> overrides;
  int seeds = 1;
  std::uint64_t first_seed = 1;
  std::optional<int> runs;
  int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::string out_dir;
  bool resume = false;
  std::string shard;
  std::vector<std::string> merge;
};

std::string SelfExecutable() {
  std::error_code error;
  const fs::path self = fs::read_symlink("/proc/self/exe", error);
  if (error) throw std::runtime_error("ablate: cannot find the vfa executable: " + error.message());
  return self.string();
}

std::string LastErrorLine(const std::string& log_path) {
  std::ifstream in(log_path);
  std::string line, last;
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
  }
  return last;
}

std::vector<std::string> RunArguments(const AblateFlags& flags, const AblatableExperiment& experiment,
                                      const PlannedRun& run) {
  std::vector<std::string> argv = {SelfExecutable(), experiment.name};
  for (const std::string& o : flags.overrides) argv.insert(argv.end(), {"--set", o});
  for (const auto& [key, value] : run.assignment) argv.insert(argv.end(), {"--set", key + "=" + value});
  argv.insert(argv.end(), {"--seed", std::to_string(run.seed)});
  if (flags.runs && !experiment.runs_flag.empty()) {
    argv.insert(argv.end(), {experiment.runs_flag, std::to_string(*flags.runs)});
  }
  return argv;
}

nlohmann::json PlanJson(const AblateFlags& flags, const std::vector<GridAxis>& axes) {
  nlohmann::json axes_json = nlohmann::json::array();
  for (const GridAxis& axis : axes) axes_json.push_back({{"key", axis.key}, {"values", axis.values}});
  return {{"experiment", flags.experiment}, {"axes", axes_json},       {"seeds", flags.seeds},
          {"first_seed", flags.first_seed}, {"set", flags.overrides},  {"runs", flags.runs ? nlohmann::json(*flags.runs) : nlohmann::json(nullptr)}};
}

std::optional<RunMetrics> ReadFinished(const std::string& experiment, const fs::path& run_dir) {
  const fs::path results = run_dir / "results.json";
  if (!fs::exists(results)) return std::nullopt;
  try {
    std::ifstream in(results);
    return ExtractMetrics(experiment, nlohmann::json::parse(in));
  } catch (const std::exception&) {
    return std::nullopt;  // A partial or corrupt file is not a finished run.
  }
}

std::vector<GridAxis> AxesFromPlan(const nlohmann::json& plan) {
  std::vector<GridAxis> axes;
  for (const auto& a : plan.at("axes")) axes.push_back({a.at("key"), a.at("values")});
  return axes;
}

void WriteTables(const AblatableExperiment& experiment, const std::vector<GridAxis>& axes,
                 const std::vector<PlannedRun>& runs, const fs::path& out) {
  std::map<std::string, RunMetrics> finished;
  for (const PlannedRun& run : runs) {
    if (auto m = ReadFinished(experiment.name, out / "runs" / run.id)) finished[run.id] = *m;
  }
  const std::vector<CombinationRow> rows = Aggregate(experiment, runs, finished);
  const std::string markdown = AblationMarkdown(axes, rows);
  WriteFileAtomically((out / "ablation.md").string(), markdown);
  WriteFileAtomically((out / "ablation.csv").string(), AblationCsv(axes, rows));
  std::printf("vfa ablate %s: %zu of %zu runs finished\n%s", experiment.name.c_str(), finished.size(),
              runs.size(), markdown.c_str());
  std::printf("wrote %s/{ablation.md,ablation.csv,manifest.json,runs/}\n", out.string().c_str());
}

void Merge(const AblateFlags& flags) {
  if (flags.out_dir.empty()) throw std::invalid_argument("ablate --merge: --out DIR is required");
  std::optional<nlohmann::json> plan;
  const fs::path out(flags.out_dir);
  EnsureDirectory((out / "runs").string());
  for (const std::string& source : flags.merge) {
    std::ifstream in(fs::path(source) / "manifest.json");
    if (!in) throw std::invalid_argument("ablate --merge: no manifest.json in '" + source + "'");
    const nlohmann::json manifest = nlohmann::json::parse(in);
    if (plan && manifest.at("plan") != *plan) {
      throw std::invalid_argument("ablate --merge: '" + source + "' is a different sweep");
    }
    plan = manifest.at("plan");
    for (const auto& entry : fs::directory_iterator(fs::path(source) / "runs")) {
      const fs::path target = out / "runs" / entry.path().filename();
      if (!fs::exists(entry.path() / "results.json") || fs::exists(target / "results.json")) continue;
      fs::copy(entry.path(), target, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
    }
  }
  WriteJson((out / "manifest.json").string(), {{"plan", *plan}, {"merged_from", flags.merge}});
  const AblatableExperiment experiment = FindAblatableExperiment(plan->at("experiment"));
  const std::vector<GridAxis> axes = AxesFromPlan(*plan);
  WriteTables(experiment, axes,
              ExpandGrid(axes, plan->at("seeds").get<int>(), plan->at("first_seed").get<std::uint64_t>()),
              out);
}

void Sweep(const AblateFlags& flags) {
  const AblatableExperiment experiment = FindAblatableExperiment(flags.experiment);
  std::vector<GridAxis> axes;
  for (const std::string& g : flags.grid) axes.push_back(ParseGridAxis(g));
  if (flags.jobs < 1) throw std::invalid_argument("ablate: --jobs must be >= 1");
  const std::vector<PlannedRun> all = ExpandGrid(axes, flags.seeds, flags.first_seed);
  int shard = 0, shards = 1;
  if (!flags.shard.empty()) std::tie(shard, shards) = ParseShard(flags.shard);
  const std::vector<PlannedRun> mine = SelectShard(all, shard, shards);
  const fs::path out(flags.out_dir.empty() ? "runs/ablate-" + flags.experiment : flags.out_dir);
  const nlohmann::json plan = PlanJson(flags, axes);

  // A sweep directory is never silently reused for another sweep.
  const fs::path manifest_path = out / "manifest.json";
  if (fs::exists(manifest_path)) {
    std::ifstream in(manifest_path);
    nlohmann::json existing;
    try {
      existing = nlohmann::json::parse(in);
    } catch (const std::exception&) {
      throw std::invalid_argument("ablate: '" + manifest_path.string() + "' is corrupt");
    }
    if (!flags.resume) {
      throw std::invalid_argument("ablate: '" + out.string() +
                                  "' already holds a sweep; add --resume to continue it or choose "
                                  "another --out");
    }
    if (existing.at("plan") != plan) {
      throw std::invalid_argument("ablate --resume: '" + out.string() +
                                  "' holds a different sweep (experiment, grid, seeds, --set or "
                                  "--runs differ)");
    }
  }
  // Every combination must be a valid config before anything runs or is written.
  {
    const fs::path check_log =
        fs::temp_directory_path() / ("vfa-ablate-check-" + std::to_string(getpid()) + ".log");
    std::map<int, bool> checked;
    for (const PlannedRun& run : all) {
      if (checked[run.combination]) continue;
      checked[run.combination] = true;
      std::vector<std::string> argv = RunArguments(flags, experiment, run);
      argv.push_back("--dump-config");
      if (RunLogged(argv, check_log.string()) != 0) {
        std::string combination;
        for (const auto& [key, value] : run.assignment) combination += " " + key + "=" + value;
        const std::string why = LastErrorLine(check_log.string());
        fs::remove(check_log);
        throw std::invalid_argument("ablate: combination" + combination + " is not a valid " +
                                    experiment.name + " config: " + why);
      }
    }
    fs::remove(check_log);
  }
  EnsureDirectory((out / "runs").string());

  nlohmann::json run_list = nlohmann::json::array();
  for (const PlannedRun& run : all) {
    run_list.push_back({{"id", run.id}, {"seed", run.seed}, {"assignment", run.assignment}});
  }
  WriteJson(manifest_path.string(), {{"plan", plan}, {"runs", run_list}});

  std::vector<PlannedRun> todo;
  for (const PlannedRun& run : mine) {
    if (!ReadFinished(experiment.name, out / "runs" / run.id)) todo.push_back(run);
  }
  std::fprintf(stderr, "ablate %s: %zu runs in this shard, %zu finished, %zu to run on %d jobs\n",
               experiment.name.c_str(), mine.size(), mine.size() - todo.size(), todo.size(),
               flags.jobs);
  std::atomic<int> done{0}, failed{0};
  std::mutex print;
  // Each run is a child process; a thread per job waits on one at a time.
  ParallelFor(
      static_cast<int>(todo.size()), flags.jobs, [] { return 0; },
      [&](int&, int k) {
        const PlannedRun& run = todo[static_cast<size_t>(k)];
        const fs::path dir = out / "runs" / run.id;
        EnsureDirectory(dir.string());
        std::vector<std::string> argv = RunArguments(flags, experiment, run);
        argv.insert(argv.end(), {"--out", dir.string()});
        const auto start = std::chrono::steady_clock::now();
        const int status = RunLogged(argv, (dir / "log.txt").string());
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        const bool ok = status == 0 && ReadFinished(experiment.name, dir).has_value();
        if (!ok) ++failed;
        std::lock_guard<std::mutex> lock(print);
        std::fprintf(stderr, "[%d/%zu] %s: %s (%.1f s)%s%s\n", ++done, todo.size(),
                     run.id.c_str(), ok ? "finished" : "FAILED", seconds, ok ? "" : ": ",
                     ok ? "" : LastErrorLine((dir / "log.txt").string()).c_str());
      });
  WriteTables(experiment, axes, all, out);
  if (failed > 0) {
    throw std::runtime_error("ablate: " + std::to_string(failed.load()) +
                             " runs failed (their log.txt says why); rerun with --resume");
  }
}

}  // namespace

void RegisterAblateCommand(CLI::App* app) {
  CLI::App* command = app->add_subcommand(
      "ablate", "Run an experiment over a grid of its config keys and seeds, and tabulate");
  auto flags = std::make_shared<AblateFlags>();
  command->add_option("experiment", flags->experiment, "autoland, pathplan or demo");
  command->add_option("--grid", flags->grid, "key=v1,v2[,...] (repeatable; '|' if values hold commas)");
  command->add_option("--set", flags->overrides, "key=value for every run (repeatable)");
  command->add_option("--seeds", flags->seeds, "seeds per combination");
  command->add_option("--first-seed", flags->first_seed, "first seed (then +1, +2, ...)");
  command->add_option("--runs", flags->runs, "evaluation runs (trials) per run of the experiment");
  command->add_option("--jobs", flags->jobs, "runs in parallel (default: the number of cores)");
  command->add_option("--out", flags->out_dir, "sweep directory (default runs/ablate-EXPERIMENT)");
  command->add_flag("--resume", flags->resume, "continue the sweep in --out, skipping finished runs");
  command->add_option("--shard", flags->shard, "run only shard i of n (i/n)");
  command->add_option("--merge", flags->merge, "merge finished sweep directories into --out");
  command->callback([flags] {
    if (!flags->merge.empty()) return Merge(*flags);
    if (flags->experiment.empty()) {
      throw std::invalid_argument("ablate: name an experiment (autoland, pathplan, demo) or --merge");
    }
    Sweep(*flags);
  });
}

}  // namespace vfa::experiments
