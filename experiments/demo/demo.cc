#include "demo/demo.h"

#include <cmath>
#include <cstdio>

#include "common/config_archive.h"
#include "common/output.h"
#include "common/svg_plot.h"
#include "common/targets.h"
#include "vfa/atomic_file.h"
#include "vfa/random.h"
#include "vfa/rbf_fitter.h"
#include "vfa/rbf_network.h"
#include "vfa/solvers/rprop_trainer.h"
#include "vfa/structure_adaptation.h"

namespace vfa::experiments {

RbfFitter::Options DemoConfig::FitterOptions() const {
  RbfFitter::Options fit;
  fit.max_rounds = rounds;
  fit.merge = fit.prune = fit.insert = adapt;
  fit.merge_distance = merge_distance;
  fit.prune_min_weight = prune_min_weight;
  fit.insert_rmse = insert_rmse;
  fit.insert_patience = insert_patience;
  fit.max_insertions_per_round = max_insertions_per_round;
  fit.insert_sigma = insert_sigma;
  return fit;
}

bool DemoConfig::IsValid(std::string* error) const {
  auto fail = [error](const std::string& why) {
    *error = why;
    return false;
  };
  if (!IsKnownTarget(target)) {
    return fail("target must be bump_sine_2d or smooth_5d, not '" + target + "'");
  }
  // The library's parsers are the one list of valid names; their messages name the choices.
  try {
    RbfShapeFromString(shape);
    solvers::RpropVariantFromString(variant);
  } catch (const std::invalid_argument& e) {
    return fail(e.what());
  }
  if (train_points < 1 || test_points < 1) return fail("train_points and test_points must be >= 1");
  if (neurons < 1) return fail("neurons must be >= 1");
  if (!(sigma > 0)) return fail("sigma must be > 0");
  if (epochs_per_round < 1 || rounds < 1) return fail("epochs_per_round and rounds must be >= 1");
  return FitterOptions().IsValid(error);
}

nlohmann::json RunDemo(const DemoConfig& config, const std::string& out_dir) {
  std::string error;
  if (!config.IsValid(&error)) throw std::invalid_argument("demo config: " + error);
  EnsureDirectory(out_dir);
  const int dim = TargetDim(config.target);
  const Box unit(Eigen::VectorXd::Zero(dim), Eigen::VectorXd::Ones(dim));
  Rng rng(config.seed);
  const Eigen::MatrixXd train = UniformPoints(unit, config.train_points, &rng);
  const Eigen::MatrixXd test = UniformPoints(unit, config.test_points, &rng);
  const Eigen::VectorXd train_v = Targets(config.target, train);
  const Eigen::VectorXd test_v = Targets(config.target, test);

  RbfNetwork network(dim, RbfShapeFromString(config.shape));
  network.set_input_scaling(unit);
  NeuronPlacement placement;
  placement.count = config.neurons;
  placement.sigma = config.sigma;
  PlaceNeuronsOnPatterns(placement, train, train_v, &network);
  const double initial_test_rmse = Rmse(network, test, test_v);

  solvers::RpropTrainer::Options rprop;
  rprop.variant = solvers::RpropVariantFromString(config.variant);
  rprop.max_iterations = config.epochs_per_round;
  rprop.callbacks.push_back(PrintProgress(100));
  const solvers::RpropTrainer trainer(rprop);
  const RbfFitter::Options fit = config.FitterOptions();
  std::fprintf(stderr, "demo: fitting %d %s neurons to %d patterns of %s (%s)\n", config.neurons,
               config.shape.c_str(), config.train_points, config.target.c_str(),
               config.variant.c_str());
  const RbfFitter::Summary summary = RbfFitter(fit).Fit(trainer, train, train_v, &network);
  const double final_test_rmse = Rmse(network, test, test_v);
  const double target_std =
      std::sqrt((test_v.array() - test_v.mean()).square().mean());  // RMSE of the best constant

  nlohmann::json results = {
      {"experiment", "demo"},
      {"target", config.target},
      {"trainer", config.variant},
      {"termination", ToString(summary.termination)},
      {"message", summary.message},
      {"train_rmse_initial", summary.initial_rmse},
      {"train_rmse_final", summary.final_rmse},
      {"test_rmse_initial", initial_test_rmse},
      {"test_rmse_final", final_test_rmse},
      {"test_rmse_of_best_constant", target_std},
      {"epochs", summary.epochs},
      {"rounds", summary.rounds},
      {"neurons_initial", summary.initial_neurons},
      {"neurons_final", summary.final_neurons},
      {"merged", summary.merged},
      {"pruned", summary.pruned},
      {"inserted", summary.inserted},
      {"seconds", summary.total_seconds},
      {"seed", config.seed}};

  nlohmann::json config_json = {{"config", ConfigToJson(config)}, {"build", BuildInfo()}};
  WriteJson(out_dir + "/config.json", config_json);
  WriteJson(out_dir + "/results.json", results);
  network.Save(out_dir + "/model.rbf");

  std::vector<std::vector<double>> rows;
  LineSeries curve{"training RMSE (" + config.variant + ")", {}, {}};
  for (std::size_t e = 0; e < summary.rmse_history.size(); ++e) {
    rows.push_back({static_cast<double>(e), summary.rmse_history[e]});
    curve.x.push_back(static_cast<double>(e));
    curve.y.push_back(summary.rmse_history[e]);
  }
  WriteCsv(out_dir + "/training_curve.csv", {"epoch", "train_rmse"}, rows);
  LineChart chart{"RBF fit of " + config.target + ": training RMSE per epoch", "epoch",
                  "RMSE (log)", true, {curve}};
  WriteFileAtomically(out_dir + "/training_curve.svg", RenderLineChart(chart));

  // A slice through dimensions 0 and 1 (the others at 0.5): target, fit and error.
  constexpr int kGrid = 40;
  Eigen::MatrixXd truth(kGrid, kGrid), fitted(kGrid, kGrid);
  Eigen::VectorXd z = Eigen::VectorXd::Constant(dim, 0.5);
  for (int r = 0; r < kGrid; ++r) {
    for (int c = 0; c < kGrid; ++c) {
      z(0) = (c + 0.5) / kGrid;
      z(1) = (r + 0.5) / kGrid;
      truth(r, c) = Target(config.target, z);
      fitted(r, c) = network.Evaluate(z);
    }
  }
  WriteFileAtomically(out_dir + "/fit_slice.svg",
                      RenderHeatmaps("target vs RBF fit (slice z_2.. = 0.5)",
                                     {{"target", truth}, {"fit", fitted}, {"fit - target", fitted - truth}},
                                     0, 1, 0, 1, "z_0", "z_1"));
  return results;
}

}  // namespace vfa::experiments
