#include "autoland/autoland_config.h"

// The configuration's validity check, and the training task and landing reward it describes.

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <sstream>
#include <string>
#include <thread>

#include "autoland/autoland_evaluation.h"
#include "common/split.h"
#include "common/validates.h"
#include "vfa/assert.h"
#include "vfa/dynamics/aircraft_dynamics.h"
#include "vfa/solvers/make_action_maximizer.h"
#include "vfa/solvers/make_trainer.h"

namespace vfa::experiments {

dynamics::AutolandTask::Options TrainingTaskOptions(const AutolandConfig& config) {
  AutolandTaskConfig training = config.task;
  if (!config.training_target_region.empty()) {
    training.target_region = config.training_target_region;
  }
  return training.ToOptions();
}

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

Eigen::VectorXd BackwardNoise(const AutolandConfig& config) {
  if (config.backward_noise.empty()) return {};
  const std::vector<std::string> parts = SplitList(config.backward_noise, ',', true);
  VFA_THROW_UNLESS(parts.size() == 5, "BackwardNoise(): '" << config.backward_noise << "' has "
                                          << parts.size()
                                          << " entries, expected d_x,d_h,alpha,V_x,V_h");
  Eigen::VectorXd paper(5);
  for (int i = 0; i < 5; ++i) {
    std::istringstream in(parts[static_cast<std::size_t>(i)]);
    double value = 0.0;
    in >> value;
    VFA_THROW_UNLESS(in && (in >> std::ws).eof() && std::isfinite(value) && value >= 0.0,
                     "BackwardNoise(): entry '" << parts[static_cast<std::size_t>(i)]
                                                << "' is not a finite number >= 0");
    paper(i) = value;
  }
  return dynamics::AircraftStateFromPaperUnits(paper);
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
  } else if (!projection_box.empty() && projection_data != "box") {
    out << "projection_box needs projection_data=box (the box is where those data are drawn)";
  } else if (!projection_box.empty() &&
             !Validates([this] { AircraftBoxFromPaperString(projection_box); }, &detail)) {
    out << "projection_box: " << detail;
  } else if (projection_members < 1 || projection_members > 16) {
    out << "projection_members is " << projection_members << ", expected 1 to 16";
  } else if (projection_members > 1 && projection != "learned") {
    out << "projection_members is " << projection_members
        << ", but projection=" << projection << " has no learned pairs to average";
  } else if (!projection_dir.empty() &&
             ProjectionDirs().size() != SplitList(projection_dir, ':', true).size()) {
    out << "projection_dir '" << projection_dir << "' has an empty directory between its ':'";
  } else if (!projection_dir.empty() && projection_members != 1 &&
             projection_members != ProjectionMembers()) {
    out << "projection_members is " << projection_members << ", but projection_dir names "
        << ProjectionDirs().size() << " directories";
  } else if (tube_transitions < 0 || tube_transitions > 1000000) {
    out << "tube_transitions is " << tube_transitions << ", expected 0 to 1000000";
  } else if (!one_of(tube_refit, {"inverse", "both"})) {
    out << "tube_refit is '" << tube_refit << "', expected inverse or both";
  } else if (tube_transitions > 0 && (projection != "learned" || projection_data != "box" ||
                                      ProjectionMembers() != 1 || exploration == "forward")) {
    out << "tube_transitions needs projection=learned, projection_data=box, one pair and "
           "backward exploration (the tubes are P-'s backward trajectories)";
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
  } else if (!one_of(combined_starts, {"uniform", "thin"})) {
    out << "combined_starts is '" << combined_starts << "', expected uniform or thin";
  } else if (combined_start_pool < 1 || combined_start_pool > 1000) {
    out << "combined_start_pool is " << combined_start_pool << ", expected 1 to 1000";
  } else if (!(combined_fill >= 0 && std::isfinite(combined_fill))) {
    out << "combined_fill is " << combined_fill << ", expected >= 0 (0 = off)";
  } else if (draws < 1 || draw_runs < 1) {
    out << "draws is " << draws << " and draw_runs " << draw_runs << ", expected >= 1";
  } else if (!one_of(draw_plant, {"learned", "simulator"})) {
    out << "draw_plant is '" << draw_plant << "', expected learned or simulator";
  } else if (!one_of(draw_combine, {"best", "max"})) {
    out << "draw_combine is '" << draw_combine << "', expected best or max";
  } else if (!one_of(draw_inverse, {"same", "both"})) {
    out << "draw_inverse is '" << draw_inverse << "', expected same or both";
  } else if (draw_inverse == "both" && draw_combine == "max") {
    out << "draw_inverse=both needs draw_combine=best (the judge chooses the P-)";
  } else if (!one_of(draw_noise, {"all", "odd", "both", "doubt"})) {
    out << "draw_noise is '" << draw_noise << "', expected all, odd, both or doubt";
  } else if (draw_noise == "odd" && (backward_noise.empty() || draws < 2 ||
                                     draw_combine != "best" || draw_inverse != "same")) {
    out << "draw_noise=odd needs backward_noise, draws >= 2, draw_combine=best and "
           "draw_inverse=same";
  } else if (one_of(draw_noise, {"both", "doubt"}) &&
             (backward_noise.empty() || draw_combine != "best" || draw_inverse != "same" ||
              extra_draws != 0)) {
    out << "draw_noise=" << draw_noise << " needs backward_noise, draw_combine=best, "
           "draw_inverse=same and extra_draws=0";
  } else if (!one_of(draw_score, {"landings", "margin"})) {
    out << "draw_score is '" << draw_score << "', expected landings or margin";
  } else if (!(draw_margin >= 0.0 && draw_margin < 0.5)) {
    out << "draw_margin is " << draw_margin << ", expected in [0, 0.5)";
  } else if (extra_draws < 0 || extra_draws > 64) {
    out << "extra_draws is " << extra_draws << ", expected 0 to 64";
  } else if (!(extra_draws_below > 0.0 && extra_draws_below <= 1.0)) {
    out << "extra_draws_below is " << extra_draws_below << ", expected in (0, 1]";
  } else if (extra_draws > 0 && (draw_combine != "best" || draw_inverse != "same")) {
    out << "extra_draws needs draw_combine=best and draw_inverse=same";
  } else if (draw_combine == "max" && value_average != "sum") {
    out << "draw_combine=max needs value_average=sum (the greedy takes the maximum of the draws' "
           "plain sums)";
  } else if (!one_of(combined_label, {"landed", "visited"})) {
    out << "combined_label is '" << combined_label << "', expected landed or visited";
  } else if (combined_label == "visited" && (epochs != 0 || value_iteration < 1)) {
    out << "combined_label=visited needs epochs=0 and value_iteration >= 1 (value iteration "
           "gives the failed episodes' states their values)";
  } else if (!(combined_zeros_near_fill >= 0 && std::isfinite(combined_zeros_near_fill))) {
    out << "combined_zeros_near_fill is " << combined_zeros_near_fill
        << ", expected >= 0 (0 = off)";
  } else if (combined_zeros_near_fill > 0 && combined_label != "visited") {
    out << "combined_zeros_near_fill needs combined_label=visited (it filters the failed "
           "episodes' states)";
  } else if (!one_of(combined_draws, {"each", "kept"})) {
    out << "combined_draws is '" << combined_draws << "', expected each or kept";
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
  } else if (!(backward_vh_margin >= 0.0 && std::isfinite(backward_vh_margin))) {
    out << "backward_vh_margin is " << backward_vh_margin << ", expected >= 0 km/h";
  } else if (!(backward_climb_margin >= 0.0 && std::isfinite(backward_climb_margin))) {
    out << "backward_climb_margin is " << backward_climb_margin << ", expected >= 0 km/h";
  } else if (!one_of(backward_inverse, {"learned", "refined", "simulator"})) {
    out << "backward_inverse is '" << backward_inverse
        << "', expected learned, refined or simulator";
  } else if (refine_iterations < 0 || refine_iterations > 100) {
    out << "refine_iterations is " << refine_iterations << ", expected in [0, 100]";
  } else if (!(refine_tolerance > 0.0 && refine_tolerance < 1.0)) {
    out << "refine_tolerance is " << refine_tolerance << ", expected in (0, 1) state box widths";
  } else if (!Validates([this] { BackwardNoise(*this); }, &detail)) {
    out << "backward_noise: " << detail;
  } else if (!one_of(keep, {"all", "start-region"})) {
    out << "keep is '" << keep << "', expected all or start-region";
  } else if (retries < 0 || backtrack_steps < 0 || max_backtracks < 0) {
    out << "retries, backtrack_steps and max_backtracks must be >= 0";
  } else if (!(restart_probability >= 0 && restart_probability <= 1) ||
             !(bias_probability >= 0 && bias_probability <= 1)) {
    out << "restart_probability and bias_probability must lie in [0, 1]";
  } else if (local_neurons < 0) {
    out << "local_neurons is " << local_neurons << ", expected >= 0";
  } else if (!one_of(bias_aim, {"region", "point", "sparse"})) {
    out << "bias_aim is '" << bias_aim << "', expected region, point or sparse";
  } else if (!(aim_share >= 0 && aim_share <= 1)) {
    out << "aim_share is " << aim_share << ", expected in [0, 1]";
  } else if (aim_candidates < 1 || aim_bins < 1 || aim_bins > 16) {
    out << "aim_candidates is " << aim_candidates << " and aim_bins " << aim_bins
        << ", expected aim_candidates >= 1 and aim_bins in [1, 16]";
  } else if (bias_horizon < 0) {
    out << "bias_horizon is " << bias_horizon << ", expected >= 0";
  } else if (restart_tournament < 1 || bias_candidates < 1) {
    out << "restart_tournament and bias_candidates must be >= 1";
  } else if (restart_islands < 1 || restart_islands > trajectories) {
    out << "restart_islands is " << restart_islands << ", expected in [1, trajectories]";
  } else if (edge_neurons < 0) {
    out << "edge_neurons is " << edge_neurons << ", expected >= 0";
  } else if (edge_neurons > 0 && (epochs != 0 || value_average != "sum")) {
    out << "edge_neurons needs epochs=0 and value_average=sum (the untrained sum of Gaussians)";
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
  } else if (!one_of(value_average, {"sum", "normalized", "geometric"}) || !(value_floor > 0)) {
    out << "value_average is '" << value_average << "', expected sum, normalized or geometric, "
        << "and value_floor must be > 0";
  } else if (!(value_density_exponent >= 0 && std::isfinite(value_density_exponent)) ||
             !(value_log_floor > 0 && value_log_floor < 1)) {
    out << "value_density_exponent is " << value_density_exponent << " and value_log_floor "
        << value_log_floor << ", expected >= 0 and in (0, 1)";
  } else if (value_average != "sum" && (epochs != 0 || value_weights != "label")) {
    out << "value_average=" << value_average << " needs epochs=0 and value_weights=label";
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
  } else if (!(distance_width_floor > 0 && distance_width_floor <= 1)) {
    out << "distance_width_floor is " << distance_width_floor << ", expected in (0, 1]";
  } else if (!(sink_width_floor > 0 && sink_width_floor <= 1)) {
    out << "sink_width_floor is " << sink_width_floor << ", expected in (0, 1]";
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
  } else if (const double vh_range =
                 [this] {
                   const Box box = task.ToOptions().state_box;
                   return 3.6 * (box.upper(dynamics::kVh) - box.lower(dynamics::kVh));
                 }();
             !(backward_vh_margin + backward_climb_margin < vh_range)) {
    // The margins narrow the backward box's V_h range from both ends; none may be left.
    out << "backward_vh_margin " << backward_vh_margin << " + backward_climb_margin "
        << backward_climb_margin << " km/h leaves no V_h in task.state_box's " << vh_range
        << " km/h";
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

ValueReading AutolandConfig::value_reading() const {
  ValueReading reading;
  reading.kind = ValueReadingKind(value_average);
  reading.density_floor = value_floor;
  reading.density_exponent = value_density_exponent;
  reading.log_floor = value_log_floor;
  return reading;
}

std::vector<std::string> AutolandConfig::ProjectionDirs() const {
  return SplitList(projection_dir, ':');
}

int AutolandConfig::ProjectionMembers() const {
  return projection_dir.empty() ? projection_members : static_cast<int>(ProjectionDirs().size());
}

int AutolandConfig::Threads() const {
  return threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

}  // namespace vfa::experiments
