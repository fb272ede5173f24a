#pragma once

// Stage 3 of the autoland pipeline: the value function over the explored patterns (one neuron
// per pattern with value iteration, or the paper's fitted network), docs/autoland.md.

#include <vector>

#include <nlohmann/json.hpp>

#include "autoland/autoland_config.h"
#include "vfa/backward_exploration.h"
#include "vfa/dynamics.h"
#include "vfa/dynamics/autoland.h"
#include "vfa/rbf_network.h"
#include "vfa/types.h"

namespace vfa::experiments {

/// The greedy policy's candidate grid over `bounds` (the `grid-count` maximiser's candidates).
Eigen::MatrixXd GridActions(const Box& bounds, int count);

/// Option failure_patterns: adds that many touchdown states outside table 1's target region
/// with V = 0 to `patterns`, and their count to (*info)["failure_patterns"].
void AddFailurePatterns(const AutolandConfig& config, const dynamics::AutolandTask& task,
                        LabelledPatterns* patterns, nlohmann::json* info);

/// Option height_width_floor < 1 (with epochs = 0): the width of neuron i along d_h becomes
/// sigma * clamp((h_i + height_width_offset) / height_width_scale, height_width_floor, 1),
/// h_i the height of its centre (d_h in m; the keys in km). The other widths stay sigma. Why: in the pattern box d_h spans 8 km, so sigma
/// 0.03 is 240 m of altitude, and near the ground, where the flare takes the last ~100 m, V
/// cannot tell 100 m from touchdown (docs/autoland_sessions.md, "Altitude resolution near the ground").
/// Options distance_width_floor < 1 and sink_width_floor < 1 shrink the widths along d_x and
/// V_h the same way, each floored at its own key.
/// @throws std::invalid_argument unless `network` is a diagonal 5-D network.
void SetHeightWidths(const AutolandConfig& config, RbfNetwork* network);

/// Whether the untrained network's widths follow the height profile: epochs = 0 and some
/// floor (height_width_floor, distance_width_floor, sink_width_floor) below 1.
bool HeightWidths(const AutolandConfig& config);

/// The untrained value function's neurons: `count` of the columns of `points` (evenly spaced,
/// all if count = points.cols()) with weights `targets`, width config.sigma in `scaling`'s
/// feature space, widened by SetHeightWidths where HeightWidths(config); diagonal then or with
/// shape=diagonal. FitValueFunction starts from it; combined_zeros_near_fill measures where a
/// round's landed states would put neurons with it. @throws std::invalid_argument as
/// PlaceNeuronsOnPatterns.
RbfNetwork UntrainedNeurons(const AutolandConfig& config, const Eigen::MatrixXd& points,
                            const Eigen::VectorXd& targets, const Box& scaling, int count);

/// Option edge_neurons = N > 0: the touchdown patterns (level 0) among `points` whose d_x lies in
/// the far half of the task's target region, up to N of them (a seeded subset), mirrored beyond
/// the region's far d_x edge X (d_x' = 2 X - d_x), become neurons with the widths a pattern there
/// would have and weights -V(z') / D(z'), D their own density, so that V is about 0 at those
/// touchdowns, which are crashes. `network` is the untrained value function over `points`;
/// *info gets the count and V's mean there before and after.
void AddEdgeCorrection(const AutolandConfig& config, const dynamics::AutolandTask& task,
                       const Eigen::MatrixXd& points, const std::vector<int>& levels,
                       RbfNetwork* network, nlohmann::json* info);

/// The value function of the keys epochs, neurons, sigma, value_iteration*, value_average ...:
/// neurons on a seeded subset of `all`, backed up with `forward` (P+) and the task's endings, or
/// fitted by RbfFitter with the named trainer. *info gets the stage's results.json block.
RbfNetwork FitValueFunction(const AutolandConfig& config, const dynamics::AutolandTask& task,
                            const Dynamics* forward, const LabelledPatterns& all,
                            nlohmann::json* info);

}  // namespace vfa::experiments
