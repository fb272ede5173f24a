#include "autoland/autoland.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>
#include <vector>

#include "autoland/autoland_evaluation.h"
#include "autoland/autoland_exploration.h"
#include "autoland/autoland_qlearning.h"
#include "autoland/autoland_report.h"
#include "autoland/autoland_value_function.h"
#include "common/config_archive.h"
#include "common/output.h"
#include "common/patterns_csv.h"
#include "common/validates.h"
#include "vfa/assert.h"
#include "vfa/atomic_file.h"
#include "vfa/backward_exploration.h"
#include "vfa/dynamics/aircraft_controllers.h"
#include "vfa/dynamics/aircraft_dynamics.h"
#include "vfa/dynamics/aircraft_model.h"
#include "vfa/forward_exploration.h"
#include "vfa/learned_projection.h"
#include "vfa/solvers/make_action_maximizer.h"
#include "vfa/solvers/make_trainer.h"
#include "vfa/version.h"

namespace vfa::experiments {
namespace {

using dynamics::AircraftStateFromPaperUnits;
using dynamics::AircraftStateToPaperUnits;
using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

bool Exists(const std::string& path) { return fs::exists(fs::path(path)); }

// The forward model the greedy policy uses and the model backward exploration steps back with.
struct Projections {
  std::shared_ptr<const Dynamics> forward;
  std::shared_ptr<const Dynamics> backward;
  std::shared_ptr<const LearnedProjection> learned;  // Null for projection=true.
  nlohmann::json info = nlohmann::json::object();
};


// Trains P+ and P- on box data (projection_data=box) into dir, learn-projections' training setup.
nlohmann::json TrainProjectionsFromBox(const LearnProjectionsConfig& c, const std::string& dir) {
  EnsureDirectory(dir);
  const auto model = dynamics::MakeAircraftDynamics(c.integrator);
  TransitionDataset train(5, 2, model->time_step(), model->action_bounds());
  TransitionDataset test = train;
  ForwardExplorationOptions options;
  options.num_transitions = c.samples;
  options.seed = c.seed;
  options.actions_per_state = c.actions_per_state;
  // projection_data=box: states uniform in the start/target hull, uniform actions, no policy.
  const Box box = StartTargetHull(dynamics::AutolandTask());
  const ForwardExplorationSummary train_summary = ExploreBox(*model, box, options, &train);
  options.num_transitions = c.test_samples;
  options.seed = c.seed ^ 0x9e3779b97f4a7c15ULL;
  ExploreBox(*model, box, options, &test);
  // The same training setup as learn-projections (so fitter and exact_pitch_update apply here too).
  const ProjectionNetwork::TrainingOptions training = c.TrainingOptions();
  const std::unique_ptr<Trainer> fitter = c.MakeFitter();
  const Trainer& trainer = *fitter;
  nlohmann::json rmse = nlohmann::json::object();
  for (const auto direction :
       {ProjectionNetwork::Direction::kForward, ProjectionNetwork::Direction::kInverse}) {
    const bool forward = direction == ProjectionNetwork::Direction::kForward;
    TrainerSummary summary;
    const ProjectionNetwork net = ProjectionNetwork::Train(train, direction, training, trainer, &summary);
    std::fprintf(stderr, "  %s (box data): %s\n", forward ? "P+" : "P-", summary.BriefReport().c_str());
    net.Save(dir + (forward ? "/p_plus.txt" : "/p_minus.txt"));
    Eigen::MatrixXd predicted;
    net.PredictBatch(forward ? test.states() : test.next_states(), test.actions(), &predicted);
    const Eigen::MatrixXd truth = forward ? test.next_states() : test.states();
    std::vector<double> per_dim;
    for (int k = 0; k < 5; ++k) {
      Eigen::VectorXd e = Eigen::VectorXd::Zero(5);
      e(k) = std::sqrt((predicted.row(k) - truth.row(k)).squaredNorm() / std::max<Eigen::Index>(1, truth.cols()));
      per_dim.push_back(AircraftStateToPaperUnits(e)(k));
    }
    rmse[forward ? "p_plus" : "p_minus"] = per_dim;
  }
  return {{"data", "box"}, {"train", train_summary.message}, {"held_out_rmse_paper_units", rmse}};
}

Projections MakeProjections(const AutolandConfig& config, const std::string& out_dir,
                            const std::string& load_dir) {
  Projections p;
  if (config.projection == "true") {
    std::shared_ptr<const Dynamics> truth(dynamics::MakeAircraftDynamics(config.integrator));
    p.forward = truth;
    p.backward = truth;
    p.info = {{"source", "true model (ablation: the exact P+ and inverse)"}};
    return p;
  }
  std::string dir = !load_dir.empty() ? load_dir : config.projection_dir;
  if (dir.empty()) {
    // Train, or reuse a cache in out_dir/projections made with the same settings.
    dir = out_dir + "/projections";
    const nlohmann::json key = {{"projection_data", config.projection_data},
                                {"projections", ConfigToJson(config.projections)}};
    const std::string key_path = dir + "/autoland_cache_key.json";
    const bool cached = Exists(dir + "/p_plus.txt") && Exists(dir + "/p_minus.txt") &&
                        Exists(key_path) && ReadJsonFile(key_path) == key;
    if (cached) {
      std::fprintf(stderr, "[1/5] projections: reusing %s (same settings)\n", dir.c_str());
      p.info = {{"source", "cache " + dir}};
    } else {
      std::fprintf(stderr, "[1/5] projections: forward exploration (%s) and training P+, P-\n",
                   config.projection_data.c_str());
      if (config.projection_data == "box") {
        p.info = TrainProjectionsFromBox(config.projections, dir);
      } else {
        const nlohmann::json r = RunLearnProjections(config.projections, dir);
        p.info = {{"data", "episodes of the reference controller (learn-projections)"},
                  {"one_step", r["one_step"]},
                  {"landing_agreement", r["rollouts"]["landing_agreement"]}};
      }
      WriteJson(key_path, key);
    }
  } else {
    std::fprintf(stderr, "[1/5] projections: loading %s/p_plus.txt, p_minus.txt\n", dir.c_str());
    p.info = {{"source", dir}};
  }
  auto learned = std::make_shared<const LearnedProjection>(
      LearnedProjection::Load(dir + "/p_plus.txt", dir + "/p_minus.txt"));
  learned->forward().Save(out_dir + "/p_plus.txt");
  learned->inverse().Save(out_dir + "/p_minus.txt");
  p.learned = learned;
  p.forward = learned;
  p.backward = learned;
  return p;
}

// The box backward (and bidirectional forward) exploration must stay in (key backward_box).
Box BackwardBox(const AutolandConfig& config, const dynamics::AutolandTask& task, const Projections& p) {
  Box box = task.options().state_box;
  box.lower(dynamics::kDh) = 0.0;
  if (config.backward_box == "hull") {
    const Box hull = StartTargetHull(task);
    box = Box(box.lower.cwiseMax(hull.lower), box.upper.cwiseMin(hull.upper));
  } else if (config.backward_box == "near") {
    // Only the hull's far d_x bound: states beyond the start region (plus 10%) serve no start.
    box.upper(dynamics::kDx) = std::min(box.upper(dynamics::kDx), StartTargetHull(task).upper(dynamics::kDx));
  } else if (config.backward_box == "domain" && p.learned != nullptr) {
    const Box& domain = p.learned->inverse().domain();
    box = Box(box.lower.cwiseMax(domain.lower), box.upper.cwiseMin(domain.upper));
  }
  // Keeps the backward trajectories off the box's sink-rate limit, where a state P- calls
  // admissible can lie beyond the limit on the true simulator.
  box.lower(dynamics::kVh) += config.backward_vh_margin / 3.6;
  return box;
}

// Stage 2. Target states: uniform in table 1's target region at touchdown, d_h in
// [V_h dt, 0] (touchdown is the first step with d_h <= 0). Predecessors must be airborne.
LabelledPatterns ExploreBackwards(const AutolandConfig& config, const dynamics::AutolandTask& task,
                                  const Projections& p, nlohmann::json* info) {
  BackwardExploration::Options o = SearchOptions(config);
  if (config.backward_actions == "grid") {
    o.action_set = GridActions(p.backward->action_bounds(), config.value_iteration_actions);
  }
  o.record_every = config.record_every;
  o.restart_probability = config.restart_probability;
  o.restart_tournament = config.restart_tournament;
  o.restart_islands = config.restart_islands;
  o.bias_probability = config.bias_probability;
  o.bias_candidates = config.bias_candidates;
  o.bias_horizon = config.bias_horizon;
  // The guide of restarts and biased steps: table 1's start region (the task's definition).
  o.bias_region = task.options().start_region;
  o.bias_aim = config.bias_aim == "point" ? BackwardExploration::BiasAim::kSampledPoint
                                          : BackwardExploration::BiasAim::kRegion;
  o.seed = config.seed;
  o.state_box = BackwardBox(config, task, p);
  if (config.keep == "start-region") {
    o.reach_region = task.options().start_region;
    o.stop_at_reach_region = true;
  }
  const Box target = task.options().target_region;
  const double dt = p.backward->time_step();
  auto sample = [target, dt](Rng* rng) {
    Eigen::VectorXd z(5);
    for (int i = 0; i < 5; ++i) z(i) = Uniform(target.lower(i), target.upper(i), rng);
    z(dynamics::kDh) = Uniform(std::min(z(dynamics::kVh) * dt, 0.0), 0.0, rng);
    return z;
  };
  auto airborne = [](CRef z) { return z(dynamics::kDh) > 0.0; };
  LabelledPatterns patterns;
  const BackwardExploration::Summary s =
      BackwardExploration(o).Run(*p.backward, sample, airborne, &patterns);
  std::fprintf(stderr, "[2/5] backward exploration: %s\n", s.message.c_str());
  const int recorded = patterns.size();
  if (config.record_high_every > 1) {
    patterns = ThinHighPatterns(patterns, 1000.0 * config.record_high_above, config.record_high_every);
    std::fprintf(stderr, "[2/5] thinned above %g km to every %d steps: %d of %d patterns kept\n",
                 config.record_high_above, config.record_high_every, patterns.size(), recorded);
  }
  // Coverage diagnostics: patterns in the start region, and those at its distance (d_x in the
  // start region's range) with their median speed and height in paper units.
  int in_start = 0;
  std::vector<double> far_vx, far_dh;
  const Box& start = task.options().start_region;
  for (int j = 0; j < patterns.size(); ++j) {
    const auto z = patterns.states.col(j);
    in_start += start.Contains(z);
    if (z(dynamics::kDx) >= start.lower(dynamics::kDx) && z(dynamics::kDx) <= start.upper(dynamics::kDx)) {
      const Eigen::VectorXd paper = AircraftStateToPaperUnits(z);
      far_vx.push_back(paper(dynamics::kVx));
      far_dh.push_back(paper(dynamics::kDh));
    }
  }
  auto median = [](std::vector<double> v) {
    if (v.empty()) return -1.0;
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  *info = {{"message", s.message},          {"trajectories", s.trajectories},
           {"kept_trajectories", s.kept_trajectories}, {"patterns", patterns.size()},
           {"recorded_patterns", recorded},
           {"steps", s.steps}, {"retries", s.retries}, {"backtracks", s.backtracks},
           {"restarts", s.restarts}, {"biased_steps", s.biased_steps},
           {"ended_no_predecessor", s.ended_no_predecessor},
           {"ended_left_box", s.ended_left_box}, {"ended_max_steps", s.ended_max_steps},
           {"ended_in_start_region", s.ended_in_reach_region},
           {"longest_kept", s.longest_kept}, {"patterns_in_start_region", in_start},
           {"start_region_roots", s.bias_region_roots},
           {"start_region_top_root_share", s.bias_region_top_root_share},
           {"patterns_at_start_distance", far_vx.size()},
           {"median_v_x_kmh_at_start_distance", median(far_vx)},
           {"median_d_h_km_at_start_distance", median(far_dh)}};
  return patterns;
}

// Medians of (alpha, V_x, V_h) in paper units over the patterns with steps in [lo, hi).
Eigen::VectorXd SliceAt(const LabelledPatterns& p, int lo, int hi) {
  Eigen::VectorXd out(3);
  for (int d = 0; d < 3; ++d) {
    std::vector<double> v;
    for (int j = 0; j < p.size(); ++j) {
      if (p.steps(j) >= lo && p.steps(j) < hi && p.steps(j) >= 0) {
        v.push_back(AircraftStateToPaperUnits(p.states.col(j))(2 + d));
      }
    }
    if (v.empty()) {
      out(d) = (d == 0 ? 5.0 : d == 1 ? 400.0 : -50.0);
      continue;
    }
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    out(d) = v[v.size() / 2];
  }
  return out;
}

// The task with training_target_region, if set, as its target region.
dynamics::AutolandTask::Options TrainingTaskOptions(const AutolandConfig& config) {
  AutolandTaskConfig training = config.task;
  if (!config.training_target_region.empty()) {
    training.target_region = config.training_target_region;
  }
  return training.ToOptions();
}

}  // namespace

// Declared beside LandingReward (autoland_evaluation.h); defined here, next to the training
// task it checks against.
LandingReward ConfiguredLandingReward(const AutolandConfig& config) {
  LandingReward landing;
  if (config.preferred_touchdown_region.empty()) return landing;
  landing.preferred = AircraftBoxFromPaperString(config.preferred_touchdown_region);
  landing.edge_reward = config.edge_landing_reward;
  const Box target = TrainingTaskOptions(config).target_region;
  for (int i : {dynamics::kDx, dynamics::kAlpha, dynamics::kVx, dynamics::kVh}) {
    VFA_THROW_UNLESS(landing.preferred.lower[i] >= target.lower[i] &&
                         landing.preferred.upper[i] <= target.upper[i],
                     "ConfiguredLandingReward(): the preferred touchdown region '"
                         << config.preferred_touchdown_region
                         << "' is not inside the training target region in dimension " << i);
  }
  return landing;
}

bool AutolandConfig::IsValid(std::string* error) const {
  std::ostringstream out;
  std::string detail;
  dynamics::AircraftIntegrator unused{};
  auto one_of = [](const std::string& v, std::initializer_list<const char*> names) {
    for (const char* n : names) {
      if (v == n) return true;
    }
    return false;
  };
  if (!one_of(method, {"rbf", "q-learning"})) {
    out << "method is '" << method << "', expected rbf or q-learning";
  } else if (!qlearning.IsValid(&detail)) {
    out << "qlearning." << detail;
  } else if (runs < 1) {
    out << "runs is " << runs << ", expected >= 1";
  } else if (!dynamics::FromString(integrator, &unused)) {
    out << "integrator is '" << integrator << "', expected euler or cvode";
  } else if (threads < 0) {
    out << "threads is " << threads << ", expected >= 0";
  } else if (traces < 0) {
    out << "traces is " << traces << ", expected >= 0";
  } else if (!one_of(projection, {"learned", "true"})) {
    out << "projection is '" << projection << "', expected learned or true";
  } else if (!one_of(projection_data, {"episodes", "box"})) {
    out << "projection_data is '" << projection_data << "', expected episodes or box";
  } else if (!projections.IsValid(&detail)) {
    out << "projections." << detail;
  } else if (!one_of(exploration, {"backward", "forward", "combined", "bidirectional"})) {
    out << "exploration is '" << exploration
        << "', expected backward, forward, combined or bidirectional";
  } else if (forward_trajectories < 1 || !(join_radius > 0 && join_radius < 1)) {
    out << "forward_trajectories must be >= 1 and join_radius in (0, 1)";
  } else if (forward_episodes < 1 || combined_rounds < 0 || combined_episodes < 1) {
    out << "forward_episodes and combined_episodes must be >= 1, combined_rounds >= 0";
  } else if (!(combined_epsilon >= 0 && combined_epsilon <= 1)) {
    out << "combined_epsilon is " << combined_epsilon << ", expected in [0, 1]";
  } else if (!one_of(combined_plant, {"learned", "simulator"})) {
    out << "combined_plant is '" << combined_plant << "', expected learned or simulator";
  } else if (!one_of(combined_label, {"landed", "visited"})) {
    out << "combined_label is '" << combined_label << "', expected landed or visited";
  } else if (combined_label == "visited" && (epochs != 0 || value_iteration < 1)) {
    out << "combined_label=visited needs epochs=0 and value_iteration >= 1 (value iteration "
           "gives the failed episodes' states their values)";
  } else if (trajectories < 1) {
    out << "trajectories is " << trajectories << ", expected >= 1";
  } else if (max_steps_back < 1) {
    out << "max_steps_back is " << max_steps_back << ", expected >= 1";
  } else if (!(gamma > 0 && gamma <= 1)) {
    out << "gamma is " << gamma << ", expected in (0, 1]";
  } else if (!one_of(backward_actions, {"continuous", "grid"})) {
    out << "backward_actions is '" << backward_actions << "', expected continuous or grid";
  } else if (backward_actions == "grid" && action_policy == "ou") {
    out << "backward_actions=grid does not go with action_policy=ou";
  } else if (!one_of(action_policy, {"random", "persistent", "ou"})) {
    out << "action_policy is '" << action_policy << "', expected random, persistent or ou";
  } else if (!(ou_theta >= 0 && ou_theta <= 1) || !(ou_sigma >= 0)) {
    out << "ou_theta must lie in [0, 1] and ou_sigma be >= 0";
  } else if (!(persistence >= 0 && persistence <= 1)) {
    out << "persistence is " << persistence << ", expected in [0, 1]";
  } else if (!one_of(backward_box, {"task", "near", "hull", "domain"})) {
    out << "backward_box is '" << backward_box << "', expected task, near, hull or domain";
  } else if (!(backward_vh_margin >= 0.0 && backward_vh_margin < 1080.0)) {
    out << "backward_vh_margin is " << backward_vh_margin << ", expected in [0, 1080) km/h";
  } else if (!one_of(keep, {"all", "start-region"})) {
    out << "keep is '" << keep << "', expected all or start-region";
  } else if (retries < 0 || backtrack_steps < 0 || max_backtracks < 0) {
    out << "retries, backtrack_steps and max_backtracks must be >= 0";
  } else if (!(restart_probability >= 0 && restart_probability <= 1) ||
             !(bias_probability >= 0 && bias_probability <= 1)) {
    out << "restart_probability and bias_probability must lie in [0, 1]";
  } else if (local_neurons < 0) {
    out << "local_neurons is " << local_neurons << ", expected >= 0";
  } else if (!one_of(bias_aim, {"region", "point"})) {
    out << "bias_aim is '" << bias_aim << "', expected region or point";
  } else if (bias_horizon < 0) {
    out << "bias_horizon is " << bias_horizon << ", expected >= 0";
  } else if (restart_tournament < 1 || bias_candidates < 1) {
    out << "restart_tournament and bias_candidates must be >= 1";
  } else if (restart_islands < 1 || restart_islands > trajectories) {
    out << "restart_islands is " << restart_islands << ", expected in [1, trajectories]";
  } else if (failure_patterns < 0) {
    out << "failure_patterns is " << failure_patterns << ", expected >= 0";
  } else if (record_every < 1) {
    out << "record_every is " << record_every << ", expected >= 1";
  } else if (record_high_every < 1 || !(record_high_above >= 0.0)) {
    out << "record_high_every is " << record_high_every << " and record_high_above "
        << record_high_above << ", expected >= 1 and >= 0";
  } else if (max_patterns < 1 || neurons < 1 || epochs < 0 || rounds < 1 || max_neurons < 1) {
    out << "max_patterns, neurons, rounds and max_neurons must be >= 1, epochs >= 0";
  } else if (!one_of(value_weights, {"label", "density"})) {
    out << "value_weights is '" << value_weights << "', expected label or density";
  } else if (!one_of(value_average, {"sum", "normalized"}) || !(value_floor > 0)) {
    out << "value_average is '" << value_average << "', expected sum or normalized, and "
        << "value_floor must be > 0";
  } else if (value_average == "normalized" && (epochs != 0 || value_weights != "label")) {
    out << "value_average=normalized needs epochs=0 and value_weights=label";
  } else if (greedy_hold < 1) {
    out << "greedy_hold is " << greedy_hold << ", expected >= 1";
  } else if (!one_of(greedy_backup, {"value", "bellman", "veto"})) {
    out << "greedy_backup is '" << greedy_backup << "', expected value, bellman or veto";
  } else if (greedy_backup != "value" && value_average != "sum") {
    out << "greedy_backup=" << greedy_backup << " needs value_average=sum";
  } else if (!(value_iteration_clip >= 0) || value_iteration_clip > value_iteration_cutoff) {
    out << "value_iteration_clip is " << value_iteration_clip << ", expected in [0, "
        << "value_iteration_cutoff]";
  } else if (value_iteration < 0 || value_iteration_actions < 1 || !(value_iteration_cutoff > 0)) {
    out << "value_iteration must be >= 0, value_iteration_actions >= 1 and "
           "value_iteration_cutoff > 0";
  } else if (!(height_width_floor > 0 && height_width_floor <= 1)) {
    out << "height_width_floor is " << height_width_floor << ", expected in (0, 1]";
  } else if (!(height_width_scale > 0 && std::isfinite(height_width_scale))) {
    out << "height_width_scale is " << height_width_scale << ", expected > 0 km";
  } else if (!(height_width_offset >= 0 && std::isfinite(height_width_offset))) {
    out << "height_width_offset is " << height_width_offset << ", expected >= 0 km";
  } else if (shape != "isotropic" && shape != "diagonal") {
    out << "shape is '" << shape << "', expected isotropic or diagonal";
  } else if (!(sigma > 0) || !(insert_sigma > 0)) {
    out << "sigma and insert_sigma must be > 0";
  } else if (!task.IsValid(&detail)) {
    out << "task." << detail;
  } else if (!Validates([this] { TrainingTaskOptions(*this); }, &detail)) {
    out << "training_target_region: " << detail;
  } else if (!(edge_landing_reward >= 0 && edge_landing_reward <= 1)) {
    out << "edge_landing_reward is " << edge_landing_reward << ", expected in [0, 1]";
  } else if (!Validates([this] { ConfiguredLandingReward(*this); }, &detail)) {
    out << "preferred_touchdown_region: " << detail;
  } else {
    try {
      solvers::MakeTrainer(fitter, {});
    } catch (const std::exception& e) {
      out << "fitter: " << e.what();
    }
    try {
      solvers::MakeActionMaximizer(argmax);
    } catch (const std::exception& e) {
      out << (out.tellp() > 0 ? "; " : "") << "argmax: " << e.what();
    }
    if (out.tellp() == 0) return true;
  }
  if (error != nullptr) *error = out.str();
  return false;
}

nlohmann::json SavedAutolandConfig(const std::string& dir) {
  const nlohmann::json saved = ReadJsonFile(dir + "/config.json");
  if (!saved.contains("config") || !saved["config"].is_object()) {
    throw std::runtime_error(dir + "/config.json has no \"config\" object");
  }
  return saved["config"];
}

nlohmann::json RunAutoland(const AutolandConfig& config, const std::string& out_dir,
                           const std::string& load_dir) {
  // The discretised eq. 13 baseline (section 5) instead of the paper's method.
  if (config.method == "q-learning") return RunAutolandQLearning(config, out_dir, load_dir);
  std::string error;
  if (!config.IsValid(&error)) throw std::invalid_argument("autoland: invalid config: " + error);
  EnsureDirectory(out_dir);
  const Clock::time_point begin = Clock::now();
  nlohmann::json seconds = nlohmann::json::object();
  const dynamics::AutolandTask task(config.task.ToOptions());
  // Backward exploration and value iteration aim at this one; evaluation judges by `task`.
  const dynamics::AutolandTask training_task(TrainingTaskOptions(config));
  AutolandConfig copy = config;
  WriteJson(out_dir + "/config.json", {{"config", ConfigToJson(copy)},
                                       {"load", load_dir},
                                       {"build", BuildInfo()}});

  Clock::time_point t0 = Clock::now();
  const Projections projections = MakeProjections(config, out_dir, load_dir);
  seconds["projections"] = Seconds(t0);

  nlohmann::json backward_info = nlohmann::json::object(), fit_info = nlohmann::json::object();
  nlohmann::json results_combined;
  LabelledPatterns patterns;
  std::shared_ptr<RbfNetwork> value_function;
  if (!load_dir.empty()) {
    std::fprintf(stderr, "[2/5] [3/5] loading %s/value_function.txt\n", load_dir.c_str());
    value_function = std::make_shared<RbfNetwork>(RbfNetwork::Load(load_dir + "/value_function.txt"));
    fit_info = {{"source", load_dir}, {"neurons", value_function->num_neurons()}};
  } else {
    t0 = Clock::now();
    if (config.exploration == "forward") {
      patterns = ExploreForwards(config, task, *projections.forward, &backward_info);
    } else {
      patterns = ExploreBackwards(config, training_task, projections, &backward_info);
    }
    if (config.exploration == "bidirectional") {
      nlohmann::json info;
      const LabelledPatterns joined = ExploreBidirectional(
          config, task, projections.forward, BackwardBox(config, task, projections), patterns, &info);
      AppendPatterns(joined, &patterns);
      backward_info["bidirectional"] = info;
    }
    AddFailurePatterns(config, task, &patterns, &backward_info);
    seconds["backward_exploration"] = Seconds(t0);
    t0 = Clock::now();
    value_function = std::make_shared<RbfNetwork>(
        FitValueFunction(config, training_task, projections.forward.get(), patterns, &fit_info));
    seconds["value_fit"] = Seconds(t0);
    if (config.exploration == "combined") {
      t0 = Clock::now();
      auto refit = [&](const LabelledPatterns& all, nlohmann::json* info) {
        return FitValueFunction(config, training_task, projections.forward.get(), all, info);
      };
      const std::unique_ptr<dynamics::AircraftDynamics> simulator =
          config.combined_plant == "simulator" ? dynamics::MakeAircraftDynamics(config.integrator)
                                               : nullptr;
      const Dynamics& plant = simulator ? static_cast<const Dynamics&>(*simulator)
                                        : *projections.forward;
      results_combined = CombineExploration(config, task, projections.forward, plant, refit,
                                            &patterns, &value_function, &fit_info);
      seconds["combined_exploration"] = Seconds(t0);
    }
    WriteFileAtomically(out_dir + "/patterns.csv", PatternsCsv(patterns));
  }
  value_function->Save(out_dir + "/value_function.txt");

  t0 = Clock::now();
  std::fprintf(stderr, "[4/5] [5/5] greedy policy (argmax %s, %s P+) on the true simulator (%s), "
               "%d runs\n", config.argmax.c_str(), config.projection.c_str(),
               config.integrator.c_str(), config.runs);
  const std::unique_ptr<dynamics::AircraftDynamics> truth =
      dynamics::MakeAircraftDynamics(config.integrator);
  const std::vector<Eigen::VectorXd> starts = EvaluationStarts(task, config.runs, config.eval_seed);
  const std::unique_ptr<GreedyController> greedy =
      MakeGreedy(config, task, projections.forward, value_function);
  const std::vector<dynamics::AutolandEpisode> episodes =
      FlyEpisodes(*truth, task, *greedy, starts, config.eval_seed, config.threads, config.traces,
                  "greedy");
  seconds["evaluation"] = Seconds(t0);

  nlohmann::json results = EpisodeStatistics(episodes);
  results["paper_claim"] = "in more than 500 runs it always attracted the aircraft and led it "
                           "towards the target (section 4.2)";
  std::vector<std::string> baseline_names;
  std::vector<std::vector<dynamics::AutolandEpisode>> baseline_episodes;
  if (config.baselines) {
    t0 = Clock::now();
    results["baselines"] = FlyBaselines(*truth, task, starts, config.eval_seed, config.threads,
                                        &baseline_names, &baseline_episodes);
    seconds["baselines"] = Seconds(t0);
  }
  results["projections"] = projections.info;
  results["exploration"] = config.exploration;
  results["backward_exploration"] = backward_info;
  if (!results_combined.is_null()) results["combined_exploration"] = results_combined;
  results["value_function"] = fit_info;
  results["neurons"] = value_function->num_neurons();
  results["patterns"] = fit_info.value("patterns", 0);
  results["argmax"] = config.argmax;
  results["projection"] = config.projection;
  results["integrator"] = config.integrator;
  results["eval_seed"] = config.eval_seed;
  results["seed"] = config.seed;
  // The ablation table's columns (docs/ablation.md): training = everything before the
  // evaluation except the projections; decision time = evaluation time per greedy step.
  double training = 0.0;
  for (const char* stage : {"backward_exploration", "value_fit", "combined_exploration"}) {
    if (seconds.contains(stage)) training += seconds[stage].get<double>();
  }
  results["training_seconds"] = training;
  long long steps = 0;
  for (const dynamics::AutolandEpisode& e : episodes) steps += e.steps;
  results["decision_seconds"] = steps > 0 ? seconds["evaluation"].get<double>() / steps : 0.0;
  if (fit_info.contains("final_rmse")) results["fit_error"] = fit_info["final_rmse"];

  WriteEpisodeFiles(out_dir, episodes, baseline_names, baseline_episodes, config.traces);
  std::vector<Eigen::VectorXd> slices;
  std::vector<std::string> titles;
  auto slice_title = [](const char* what, const Eigen::VectorXd& s) {
    char text[160];
    std::snprintf(text, sizeof(text), "%s: alpha %.1f deg, V_x %.0f km/h, V_h %.0f km/h", what,
                  s(0), s(1), s(2));
    return std::string(text);
  };
  if (patterns.size() > 0) {
    slices = {SliceAt(patterns, 0, 100), SliceAt(patterns, 150, 1 << 30)};
    titles = {slice_title("near (k < 100)", slices[0]), slice_title("far (k >= 150)", slices[1])};
  } else {
    slices = {(Eigen::VectorXd(3) << 5.0, 300.0, -30.0).finished(),
              (Eigen::VectorXd(3) << 0.0, 600.0, -50.0).finished()};
    titles = {slice_title("slice", slices[0]), slice_title("slice", slices[1])};
  }
  WriteValueSlices(out_dir + "/value_slices.svg", *value_function, slices, titles);
  WriteTrajectoryPlots(out_dir, episodes, patterns.size() > 0 ? &patterns : nullptr);
  results["figures"] = WritePngFigures(out_dir, *value_function, slices, titles,
                                       config.traces > 0 && !episodes.empty());
  seconds["total"] = Seconds(begin);
  results["seconds"] = seconds;
  WriteJson(out_dir + "/results.json", results);
  return results;
}

std::string AutolandSummaryText(const nlohmann::json& r) {
  if (r.value("method", "rbf") == "q-learning") return AutolandQLearningSummaryText(r);
  std::ostringstream out;
  char line[512];
  out << "vfa autoland: greedy policy a = argmax V(P+(z, a)) (" << r["projection"].get<std::string>()
      << " P+, argmax " << r["argmax"].get<std::string>() << ") on the true simulator ("
      << r["integrator"].get<std::string>() << "), eval seed " << r["eval_seed"].get<std::uint64_t>()
      << "\n";
  out << SuccessRateLine("greedy", r);
  out << "  paper:     " << r["paper_claim"].get<std::string>() << "\n";
  if (r.contains("baselines")) {
    out << "baselines on the same starts:\n";
    for (const auto& [name, s] : r["baselines"].items()) out << SuccessRateLine(name.c_str(), s);
  }
  const nlohmann::json& td = r["touchdown"];
  if (td["count"].get<int>() > 0) {
    out << "greedy touchdowns (" << td["count"].get<int>()
        << "), mean [min, max] in km, km, deg, km/h, km/h:";
    for (int k = 0; k < 5; ++k) {
      std::snprintf(line, sizeof(line), " %.3g [%.3g, %.3g]", td["mean"][k].get<double>(),
                    td["min"][k].get<double>(), td["max"][k].get<double>());
      out << line;
    }
    out << "\n";
  }
  std::snprintf(line, sizeof(line), "mean steps %.1f, neurons %d, patterns %d\n",
                r["mean_steps"].get<double>(), r["neurons"].get<int>(), r["patterns"].get<int>());
  out << line;
  out << StageTimesLine(r["seconds"]);
  return out.str();
}

}  // namespace vfa::experiments
