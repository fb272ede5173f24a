#include "compare_fitters/compare_fitters.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "common/config_archive.h"
#include "common/output.h"
#include "common/patterns_csv.h"
#include "common/seeded_subset.h"
#include "common/split.h"
#include "common/svg_plot.h"
#include "common/targets.h"
#include "vfa/assert.h"
#include "vfa/atomic_file.h"
#include "vfa/random.h"
#include "vfa/rbf_fit_objective.h"
#include "vfa/rbf_network.h"
#include "vfa/solvers/make_trainer.h"
#include "vfa/structure_adaptation.h"

namespace vfa::experiments {
std::vector<std::string> CompareFittersConfig::FitterList() const { return SplitList(fitters); }

std::vector<double> CompareFittersConfig::RmseLevels() const {
  std::vector<double> levels;
  for (const std::string& part : SplitList(rmse_levels)) {
    try {
      size_t used = 0;
      levels.push_back(std::stod(part, &used));
      if (used != part.size()) throw std::invalid_argument(part);
    } catch (const std::exception&) {
      throw std::invalid_argument("rmse_levels: '" + part + "' is not a number");
    }
  }
  return levels;
}

bool CompareFittersConfig::IsValid(std::string* error) const {
  auto fail = [error](const std::string& why) {
    *error = why;
    return false;
  };
  if (problem != "patterns" && !IsKnownTarget(problem)) {
    return fail("problem must be smooth_5d, bump_sine_2d or patterns, not '" + problem + "'");
  }
  if (problem == "patterns" && patterns_file.empty()) {
    return fail("problem=patterns needs patterns_file (an autoland DIR/patterns.csv)");
  }
  if (placement != "auto" && placement != "first" && placement != "evenly-spaced" &&
      placement != "random") {
    return fail("placement must be auto, first, evenly-spaced or random, not '" + placement + "'");
  }
  if (train_points < 1 || test_points < 1) return fail("train_points and test_points must be >= 1");
  if (neurons < 1 || neurons > train_points) return fail("neurons must be in [1, train_points]");
  if (!(sigma > 0)) return fail("sigma must be > 0");
  if (shape != "isotropic" && shape != "diagonal") return fail("shape must be isotropic or diagonal");
  if (rprop_epochs < 0 || ceres_iterations < 0) return fail("iteration budgets must be >= 0");
  if (!(max_seconds > 0)) return fail("max_seconds must be > 0");
  if (threads < 1) return fail("threads must be >= 1");
  if (!(ceres_initial_radius > 0)) return fail("ceres_initial_radius must be > 0");
  if (ceres_max_cg_iterations < 1) return fail("ceres_max_cg_iterations must be >= 1");
  if (ceres_structure_update < 1) return fail("ceres_structure_update must be >= 1");
  if (!(support_cutoff >= 0 && support_cutoff < 1)) return fail("support_cutoff must be in [0, 1)");
  if (FitterList().empty()) return fail("fitters is empty");
  try {
    for (const std::string& name : FitterList()) solvers::MakeTrainer(name, {});
    for (double level : RmseLevels()) {
      if (!(level > 0)) return fail("rmse_levels must be > 0");
    }
  } catch (const std::invalid_argument& e) {
    return fail(e.what());
  }
  return true;
}

FitterProblem MakeFitterProblem(const CompareFittersConfig& config) {
  std::string error;
  if (!config.IsValid(&error)) throw std::invalid_argument("MakeFitterProblem(): " + error);
  FitterProblem p;
  Rng rng(config.seed);
  const bool patterns = config.problem == "patterns";
  if (!patterns) {
    const int dim = TargetDim(config.problem);
    const Box unit(Eigen::VectorXd::Zero(dim), Eigen::VectorXd::Ones(dim));
    p.train = UniformPoints(unit, config.train_points, &rng);
    p.test = UniformPoints(unit, config.test_points, &rng);
    p.train_values = Targets(config.problem, p.train);
    p.test_values = Targets(config.problem, p.test);
    p.description = config.problem + ", points uniform in [0, 1]^" + std::to_string(dim);
  } else {
    const LabelledPatterns all = ReadPatternsCsv(config.patterns_file);
    const int needed = config.train_points + config.test_points;
    VFA_THROW_UNLESS(all.size() >= needed,
                     "MakeFitterProblem(): " << config.patterns_file << " has " << all.size()
                                             << " patterns, fewer than train_points + test_points = "
                                             << needed);
    // A seeded partial Fisher-Yates shuffle: the first `needed` indices are a uniform random
    // subset in random order; training and held-out patterns are disjoint.
    std::vector<int> index = PartialShuffle(all.size(), needed, &rng);
    // Each part in file order, so evenly spaced placement spreads over the trajectories as it
    // does in autoland (which sorts its subset).
    std::sort(index.begin(), index.begin() + config.train_points);
    std::sort(index.begin() + config.train_points, index.begin() + needed);
    auto take = [&](int begin, int count, Eigen::MatrixXd* points, Eigen::VectorXd* values) {
      points->resize(5, count);
      values->resize(count);
      for (int j = 0; j < count; ++j) {
        points->col(j) = all.states.col(index[begin + j]);
        (*values)(j) = all.values(index[begin + j]);
      }
    };
    take(0, config.train_points, &p.train, &p.train_values);
    take(config.train_points, config.test_points, &p.test, &p.test_values);
    p.description = "patterns of " + config.patterns_file + " (" + std::to_string(all.size()) +
                    " in the file), inputs scaled to the training patterns' box";
  }
  p.start = RbfNetwork(static_cast<int>(p.train.rows()),
                       config.shape == "diagonal" ? RbfNetwork::Shape::kDiagonal
                                                  : RbfNetwork::Shape::kIsotropic);
  if (patterns) p.start.set_input_scaling(PatternScalingBox(p.train));
  NeuronPlacement placement;
  const std::string how =
      config.placement == "auto" ? (patterns ? "evenly-spaced" : "first") : config.placement;
  placement.selection = how == "first"           ? NeuronPlacement::Selection::kFirst
                        : how == "evenly-spaced" ? NeuronPlacement::Selection::kEvenlySpaced
                                                 : NeuronPlacement::Selection::kRandom;
  placement.count = config.neurons;
  placement.sigma = config.sigma;
  placement.seed = config.seed;
  PlaceNeuronsOnPatterns(placement, p.train, p.train_values, &p.start);
  p.description += "; " + std::to_string(config.neurons) + " neurons on " + how +
                   " training patterns";
  return p;
}

nlohmann::json RunCompareFitters(const CompareFittersConfig& config, const std::string& out_dir) {
  std::string error;
  if (!config.IsValid(&error)) throw std::invalid_argument("RunCompareFitters(): " + error);
  EnsureDirectory(out_dir);
  WriteJson(out_dir + "/config.json", {{"config", ConfigToJson(config)}, {"build", BuildInfo()}});

  const FitterProblem problem = MakeFitterProblem(config);
  const Eigen::MatrixXd& train = problem.train;
  const Eigen::MatrixXd& test = problem.test;
  const Eigen::VectorXd& train_v = problem.train_values;
  const Eigen::VectorXd& test_v = problem.test_values;
  const RbfNetwork& start = problem.start;
  RbfFitObjective objective(start, train, train_v);
  objective.set_support_cutoff(config.support_cutoff);  // only lm's normal equations use it
  // The sparse layout needs the thresholds (which touch every residual) in their own block.
  RbfFitObjective sparse_objective(start, train, train_v);
  sparse_objective.set_separate_thresholds(true);
  const double n_train = static_cast<double>(config.train_points);
  auto train_rmse_of_cost = [n_train](double cost) { return std::sqrt(2 * cost / n_train); };

  const std::vector<double> levels = config.RmseLevels();
  nlohmann::json rows = nlohmann::json::array();
  std::vector<std::vector<double>> curve_rows;
  LineChart chart{"Training RMSE vs wall time (" + config.problem + ")", "seconds",
                  "training RMSE", true, {}};
  std::fprintf(stderr, "compare-fitters: %s, %d train / %d held-out points, %d neurons, %d parameters\n",
               config.problem.c_str(), config.train_points, config.test_points, config.neurons,
               start.num_parameters());
  const std::vector<std::string> fitters = config.FitterList();
  for (size_t f = 0; f < fitters.size(); ++f) {
    const std::string& name = fitters[f];
    solvers::TrainerSettings settings;
    const bool is_ceres = name.rfind("ceres", 0) == 0 || name == "lm";
    settings.max_iterations = is_ceres ? config.ceres_iterations : config.rprop_epochs;
    settings.max_seconds = config.max_seconds;
    settings.num_threads = config.threads;
    settings.ceres_initial_trust_region_radius = config.ceres_initial_radius;
    settings.ceres_max_linear_solver_iterations = config.ceres_max_cg_iterations;
    settings.ceres_structure_update_iterations = config.ceres_structure_update;
    const auto trainer = solvers::MakeTrainer(name, settings);
    const bool sparse = name.size() > 7 && name.compare(name.size() - 7, 7, ":sparse") == 0;
    Eigen::VectorXd theta = RbfFitObjective::ThetaFromNetwork(start);
    const TrainerSummary summary = trainer->Train(sparse ? sparse_objective : objective, &theta);
    RbfNetwork fitted = start;
    const bool applied = summary.IsUsable() && objective.ApplyTheta(theta, &fitted);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double test_rmse = applied ? Rmse(fitted, test, test_v) : nan;
    const double train_rmse = applied ? Rmse(fitted, train, train_v) : nan;

    nlohmann::json reach = nlohmann::json::array();
    LineSeries series{name, {}, {}};
    for (const IterationRecord& record : summary.records) {
      const double rmse = train_rmse_of_cost(record.cost);
      series.x.push_back(std::max(record.elapsed_seconds, 1e-4));
      series.y.push_back(rmse);
      curve_rows.push_back({static_cast<double>(f), static_cast<double>(record.iteration),
                            record.elapsed_seconds, rmse});
    }
    for (double level : levels) {
      nlohmann::json seconds = nullptr;
      for (const IterationRecord& record : summary.records) {
        if (train_rmse_of_cost(record.cost) <= level) {
          seconds = record.elapsed_seconds;
          break;
        }
      }
      reach.push_back({{"train_rmse", level}, {"seconds", seconds}});
    }
    chart.series.push_back(std::move(series));
    nlohmann::json row = {{"fitter", name},
                          {"termination", ToString(summary.termination)},
                          {"message", summary.message},
                          {"iterations", summary.iterations},
                          {"seconds", summary.total_seconds},
                          {"seconds_per_iteration",
                           summary.iterations > 0 ? summary.total_seconds / summary.iterations : nan},
                          {"train_rmse", train_rmse},
                          {"test_rmse", test_rmse},
                          {"seconds_to_train_rmse", reach}};
    std::fprintf(stderr, "  %-36s test RMSE %.5f  train RMSE %.5f  %5d it  %7.2f s  (%s)\n",
                 name.c_str(), test_rmse, train_rmse, summary.iterations, summary.total_seconds,
                 ToString(summary.termination));
    rows.push_back(std::move(row));
  }

  RbfNetwork initial = start;
  nlohmann::json results = {{"problem", config.problem},
                            {"description", problem.description},
                            {"parameters", start.num_parameters()},
                            {"initial_test_rmse", Rmse(initial, test, test_v)},
                            // The RMSE of the best constant predictor, for scale.
                            {"test_target_std",
                             std::sqrt((test_v.array() - test_v.mean()).square().mean())},
                            {"rmse_levels", levels},
                            {"fitters", rows}};
  WriteJson(out_dir + "/results.json", results);
  std::vector<std::vector<double>> table;
  for (size_t f = 0; f < rows.size(); ++f) {
    const auto& r = rows[f];
    table.push_back({static_cast<double>(f), r["iterations"].get<double>(), r["seconds"].get<double>(),
                     r["train_rmse"].get<double>(), r["test_rmse"].get<double>()});
  }
  WriteCsv(out_dir + "/comparison.csv",
           {"fitter_index", "iterations", "seconds", "train_rmse", "test_rmse"}, table);
  WriteCsv(out_dir + "/curves.csv", {"fitter_index", "iteration", "seconds", "train_rmse"},
           curve_rows);
  WriteFileAtomically(out_dir + "/rmse_vs_time.svg", RenderLineChart(chart));
  return results;
}

}  // namespace vfa::experiments
