#include "autoland/autoland_projections.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <future>
#include <memory>
#include <string>
#include <vector>

#include "autoland/autoland_exploration.h"
#include "common/config_archive.h"
#include "common/output.h"
#include "projections/learn_projections.h"
#include "vfa/dynamics/aircraft_dynamics.h"
#include "vfa/assert.h"
#include "vfa/dynamics/aircraft_model.h"
#include "vfa/forward_exploration.h"
#include "vfa/projection_ensemble.h"
#include "vfa/transition_dataset.h"

namespace vfa::experiments {
namespace {

using dynamics::AircraftStateToPaperUnits;

bool Exists(const std::string& path) { return std::filesystem::exists(path); }

constexpr std::uint64_t kTubeDataSeedSalt = 0x70be0da7a5eedULL;

// Box data (projection_data=box): states uniform in the box, uniform actions, no policy; the
// held-out set from a seed of its own.
std::string ExploreProjectionBox(const LearnProjectionsConfig& c, const Dynamics& model,
                                 const Box& box, TransitionDataset* train, TransitionDataset* test) {
  ForwardExplorationOptions options;
  options.num_transitions = c.samples;
  options.seed = c.seed;
  options.actions_per_state = c.actions_per_state;
  const ForwardExplorationSummary train_summary = ExploreBox(model, box, options, train);
  options.num_transitions = c.test_samples;
  options.seed = c.seed ^ 0x9e3779b97f4a7c15ULL;
  ExploreBox(model, box, options, test);
  return train_summary.message;
}

// Trains one direction of a pair on `train` with learn-projections' training setup (so fitter
// and exact_pitch_update apply here too), saves it as `path` and returns its held-out RMSE per
// dimension in paper units.
std::vector<double> TrainDirection(const LearnProjectionsConfig& c, const TransitionDataset& train,
                                   const TransitionDataset& test,
                                   ProjectionNetwork::Direction direction, const std::string& path,
                                   const char* data_name) {
  const bool forward = direction == ProjectionNetwork::Direction::kForward;
  const std::unique_ptr<Trainer> fitter = c.MakeFitter();
  TrainerSummary summary;
  const ProjectionNetwork net =
      ProjectionNetwork::Train(train, direction, c.TrainingOptions(), *fitter, &summary);
  std::fprintf(stderr, "  %s (%s): %s\n", forward ? "P+" : "P-", data_name,
               summary.BriefReport().c_str());
  net.Save(path);
  Eigen::MatrixXd predicted;
  net.PredictBatch(forward ? test.states() : test.next_states(), test.actions(), &predicted);
  const Eigen::MatrixXd truth = forward ? test.next_states() : test.states();
  std::vector<double> per_dim;
  for (int k = 0; k < 5; ++k) {
    Eigen::VectorXd e = Eigen::VectorXd::Zero(5);
    e(k) = std::sqrt((predicted.row(k) - truth.row(k)).squaredNorm() /
                     std::max<Eigen::Index>(1, truth.cols()));
    per_dim.push_back(AircraftStateToPaperUnits(e)(k));
  }
  return per_dim;
}

// Trains P- into minus_path and, unless plus_path is empty, P+ into plus_path; the two are
// independent, so with `parallel` they train side by side (the same networks either way).
// Returns their held-out RMSE.
nlohmann::json TrainDirections(const LearnProjectionsConfig& c, const TransitionDataset& train,
                               const TransitionDataset& test, const std::string& plus_path,
                               const std::string& minus_path, const char* data_name,
                               bool parallel) {
  const auto inverse = [&] {
    return TrainDirection(c, train, test, ProjectionNetwork::Direction::kInverse, minus_path,
                          data_name);
  };
  nlohmann::json rmse = nlohmann::json::object();
  if (plus_path.empty()) {
    rmse["p_minus"] = inverse();
    return rmse;
  }
  std::future<std::vector<double>> minus =
      std::async(parallel ? std::launch::async : std::launch::deferred, inverse);
  rmse["p_plus"] = TrainDirection(c, train, test, ProjectionNetwork::Direction::kForward,
                                  plus_path, data_name);
  rmse["p_minus"] = minus.get();
  return rmse;
}

// Whether a pair's two networks may train on two threads: `threads` allows it and no other
// pairs train beside it.
bool TrainDirectionsInParallel(const AutolandConfig& config) {
  return config.ProjectionMembers() == 1 && config.Threads() >= 2;
}

// The box of projection_data=box: projection_box, or the start/target hull.
Box ProjectionDataBox(const AutolandConfig& config) {
  return config.projection_box.empty()
             ? StartTargetHull(dynamics::AutolandTask(config.task.ToOptions()))
             : AircraftBoxFromPaperString(config.projection_box);
}

// Trains P+ and P- on box data (projection_data=box) into dir.
nlohmann::json TrainProjectionsFromBox(const LearnProjectionsConfig& c, const Box& box,
                                       const std::string& dir, bool parallel) {
  EnsureDirectory(dir);
  const auto model = dynamics::MakeAircraftDynamics(c.integrator);
  TransitionDataset train(5, 2, model->time_step(), model->action_bounds());
  TransitionDataset test = train;
  const std::string message = ExploreProjectionBox(c, *model, box, &train, &test);
  const nlohmann::json rmse = TrainDirections(c, train, test, dir + "/p_plus.txt",
                                              dir + "/p_minus.txt", "box data", parallel);
  return {{"data", "box"}, {"train", message}, {"held_out_rmse_paper_units", rmse}};
}

// Makes sure pair k of the learned projections (projections.seed + k) is in `dir` as p_plus.txt
// and p_minus.txt: reused if a cache there was made with the same settings, else trained there.
// Returns what it did, for results.json.
nlohmann::json TrainOrReusePair(const AutolandConfig& config, int k, const std::string& dir) {
  LearnProjectionsConfig projections = config.projections;
  projections.seed += static_cast<std::uint64_t>(k);
  nlohmann::json key = {{"projection_data", config.projection_data},
                        {"projections", ConfigToJson(projections)}};
  // Box data are drawn from the task's regions (or projection_box), so they are part of what
  // the cache was made of; projection_box only when set, so caches of the hull stay valid.
  if (config.projection_data == "box") {
    key["task"] = ConfigToJson(config.task);
    if (!config.projection_box.empty()) key["projection_box"] = config.projection_box;
  }
  const std::string key_path = dir + "/autoland_cache_key.json";
  if (Exists(dir + "/p_plus.txt") && Exists(dir + "/p_minus.txt") && Exists(key_path) &&
      ReadJsonFile(key_path) == key) {
    std::fprintf(stderr, "[1/5] projections: reusing %s (same settings)\n", dir.c_str());
    return {{"source", "cache " + dir}};
  }
  std::fprintf(stderr, "[1/5] projections: forward exploration (%s) and training P+, P-\n",
               config.projection_data.c_str());
  nlohmann::json info;
  if (config.projection_data == "box") {
    const Box box = ProjectionDataBox(config);
    info = TrainProjectionsFromBox(projections, box, dir, TrainDirectionsInParallel(config));
    info["box"] = AircraftBoxToPaperString(box);
  } else {
    const nlohmann::json r = RunLearnProjections(projections, dir);
    info = {{"data", "episodes of the reference controller (learn-projections)"},
            {"one_step", r["one_step"]},
            {"landing_agreement", r["rollouts"]["landing_agreement"]}};
  }
  WriteJson(key_path, key);
  return info;
}

}  // namespace

std::shared_ptr<const Dynamics> FlightPlant(const std::string& which, const AutolandConfig& config,
                                            const AutolandProjections& p) {
  if (which == "simulator") return dynamics::MakeAircraftDynamics(config.integrator);
  return p.forward;
}

std::string FlightPlantName(const std::string& which, const AutolandConfig& config) {
  if (which == "simulator") return "simulator";
  return config.projection == "true" ? "true P+" : "learned P+";
}

std::string ProjectionPairFile(const char* name, int k) {
  return std::string(name) + (k == 0 ? "" : "_" + std::to_string(k)) + ".txt";
}

AutolandProjections MakeProjections(const AutolandConfig& config, const std::string& out_dir,
                                    const std::string& load_dir) {
  AutolandProjections p;
  if (config.projection == "true") {
    std::shared_ptr<const Dynamics> truth(dynamics::MakeAircraftDynamics(config.integrator));
    p.forward = truth;
    p.backward = truth;
    p.info = {{"source", "true model (ablation: the exact P+ and inverse)"}};
    return p;
  }
  const int members = config.ProjectionMembers();
  const std::vector<std::string> dirs = config.ProjectionDirs();
  std::vector<std::shared_ptr<const LearnedProjection>> pairs(static_cast<std::size_t>(members));
  std::vector<nlohmann::json> infos(static_cast<std::size_t>(members));
  const auto make = [&](int k) {
    const std::size_t i = static_cast<std::size_t>(k);
    // --load: the pairs the earlier run saved; projection_dir: one pair per directory; else
    // trained, or cached, in out_dir/projections (pair 0) and out_dir/projections_<k>.
    const bool saved_run = !load_dir.empty();
    std::string dir = saved_run ? load_dir : !dirs.empty() ? dirs[i] : "";
    const std::string plus = saved_run ? ProjectionPairFile("p_plus", k) : "p_plus.txt";
    const std::string minus = saved_run ? ProjectionPairFile("p_minus", k) : "p_minus.txt";
    if (dir.empty()) {
      dir = out_dir + "/projections" + (k == 0 ? "" : "_" + std::to_string(k));
      infos[i] = TrainOrReusePair(config, k, dir);
    } else {
      std::fprintf(stderr, "[1/5] projections: loading %s/%s, %s\n", dir.c_str(), plus.c_str(),
                   minus.c_str());
      infos[i] = {{"source", dir}};
    }
    pairs[i] = std::make_shared<const LearnedProjection>(
        LearnedProjection::Load(dir + "/" + plus, dir + "/" + minus));
    pairs[i]->forward().Save(out_dir + "/" + ProjectionPairFile("p_plus", k));
    pairs[i]->inverse().Save(out_dir + "/" + ProjectionPairFile("p_minus", k));
  };
  // The pairs train independently (each from its own seed), so on `threads` cores they train
  // side by side in batches, with the same networks as one after the other.
  const int workers = std::max(1, std::min(members, config.Threads()));
  for (int first = 0; first < members; first += workers) {
    std::vector<std::future<void>> batch;
    for (int k = first; k < std::min(members, first + workers); ++k) {
      batch.push_back(std::async(std::launch::async, make, k));
    }
    for (std::future<void>& done : batch) done.get();  // rethrows a pair's error
  }
  p.learned = pairs.front();
  if (members == 1) {
    p.info = infos.front();
    p.forward = p.backward = pairs.front();
  } else {
    p.info = {{"members", nlohmann::json(infos)},
              {"ensemble", "mean of " + std::to_string(members) + " pairs"}};
    p.forward = p.backward = std::make_shared<const ProjectionEnsemble>(pairs);
  }
  return p;
}

nlohmann::json RetrainOnTubeData(const AutolandConfig& config, const Eigen::MatrixXd& tube_states,
                                 const std::string& out_dir, AutolandProjections* p) {
  VFA_THROW_UNLESS(p != nullptr && p->learned != nullptr && config.ProjectionMembers() == 1,
                   "RetrainOnTubeData(): needs one learned pair");
  const LearnProjectionsConfig& c = config.projections;
  const auto model = dynamics::MakeAircraftDynamics(c.integrator);
  TransitionDataset train(5, 2, model->time_step(), model->action_bounds());
  TransitionDataset test = train;
  // The pair's own box data again (the same seeds), then the tube transitions on top.
  const std::string box_message = ExploreProjectionBox(c, *model, ProjectionDataBox(config), &train, &test);
  ForwardExplorationOptions options;
  options.num_transitions = config.tube_transitions;
  options.seed = c.seed ^ kTubeDataSeedSalt;
  const ForwardExplorationSummary tube = ExploreAtStates(*model, tube_states, options, &train);
  std::fprintf(stderr, "[1/5] tube data: %s at %d pattern states\n", tube.message.c_str(),
               static_cast<int>(tube_states.cols()));
  const std::string plus = out_dir + "/" + ProjectionPairFile("p_plus", 0);
  const std::string minus = out_dir + "/" + ProjectionPairFile("p_minus", 0);
  const nlohmann::json rmse =
      TrainDirections(c, train, test, config.tube_refit == "both" ? plus : "", minus,
                      "box + tube data", TrainDirectionsInParallel(config));
  auto pair = std::make_shared<const LearnedProjection>(LearnedProjection::Load(plus, minus));
  p->learned = pair;
  p->forward = p->backward = pair;
  return {{"tube_transitions", tube.recorded},
          {"tube_states", tube_states.cols()},
          {"refit", config.tube_refit},
          {"box_data", box_message},
          {"held_out_rmse_paper_units (box test data)", rmse}};
}

}  // namespace vfa::experiments
