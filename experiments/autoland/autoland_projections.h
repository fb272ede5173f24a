#pragma once

// Stage 1 of `vfa autoland`: the method's P+ and P- (docs/autoland.md, pipeline item 1), learned
// from forward exploration (or the true model, an ablation), one pair or the mean of several
// (projection_members, vfa::ProjectionEnsemble).

#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "autoland/autoland_config.h"
#include "vfa/dynamics.h"
#include "vfa/learned_projection.h"

namespace vfa::experiments {

/// The forward model the greedy policy uses and the model backward exploration steps back with.
struct AutolandProjections {
  std::shared_ptr<const Dynamics> forward;
  std::shared_ptr<const Dynamics> backward;
  /// Pair 0 (null for projection=true): its networks' data domain serves backward_box=domain.
  std::shared_ptr<const LearnedProjection> learned;
  nlohmann::json info = nlohmann::json::object();  ///< results.json "projections"
};

/// The method's projections for `config`: the true model (projection=true); else
/// config.ProjectionMembers() learned pairs, loaded from `load_dir` (--load) or projection_dir,
/// or trained (and cached) in out_dir/projections and out_dir/projections_<k>, pair k with
/// projections.seed + k. Every pair is saved in out_dir under ProjectionPairFile. With more
/// than one pair, forward and backward are their mean. Progress goes to stderr.
/// @throws std::runtime_error on file problems.
AutolandProjections MakeProjections(const AutolandConfig& config, const std::string& out_dir,
                                    const std::string& load_dir);

/// tube_transitions (docs/autoland_sessions.md, "Forward exploration along the backward tubes"): pair 0's
/// box data again, plus config.tube_transitions forward-exploration transitions from states
/// drawn from `tube_states` (the patterns of a scouting backward exploration; seed
/// projections.seed with a salt of its own), uniform actions; config.tube_refit's networks are
/// retrained on both, saved in out_dir as pair 0, and replace p's. Returns results.json's
/// projections "tube_data". @throws std::invalid_argument unless p holds one learned pair.
nlohmann::json RetrainOnTubeData(const AutolandConfig& config, const Eigen::MatrixXd& tube_states,
                                 const std::string& out_dir, AutolandProjections* p);

/// Where greedy flights during training fly (combined_plant, draw_plant): `simulator`, the true
/// simulator (config.integrator), else the method's own P+.
std::shared_ptr<const Dynamics> FlightPlant(const std::string& which, const AutolandConfig& config,
                                            const AutolandProjections& p);

/// How progress lines name the plant FlightPlant(which, config, ...) flies on: "simulator",
/// "true P+" (projection=true: the method's P+ is the simulator) or "learned P+".
std::string FlightPlantName(const std::string& which, const AutolandConfig& config);

/// The file pair k is saved under in a run's directory, `name` being p_plus or p_minus: pair 0
/// as p_plus.txt and p_minus.txt, pair k > 0 as p_plus_<k>.txt and p_minus_<k>.txt.
std::string ProjectionPairFile(const char* name, int k);

}  // namespace vfa::experiments
