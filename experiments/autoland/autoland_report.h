#pragma once

// Outputs of `vfa autoland` besides the JSON: the per-episode CSV and the SVG figures.

#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "vfa/backward_exploration.h"
#include "vfa/dynamics/autoland_episodes.h"
#include "vfa/rbf_network.h"
#include "vfa/value_reading.h"

namespace vfa::experiments {

/// Outcome codes of episodes.csv: 1 + the index in dynamics::kAutolandEndings
/// (1 landed, 2 crashed, 3 overshoot, 4 left-state-box, 5 non-finite, 6 step-failed, 7 step-limit).
int OutcomeCode(dynamics::AutolandOutcome outcome);

/// episodes.csv: run, start (paper units), greedy outcome code, steps, final state (paper units),
/// then the outcome code of each baseline (columns named by `baseline_names`).
void WriteEpisodesCsv(const std::string& path,
                      const std::vector<dynamics::AutolandEpisode>& greedy,
                      const std::vector<std::string>& baseline_names,
                      const std::vector<std::vector<dynamics::AutolandEpisode>>& baselines);

/// episodes.csv (as WriteEpisodesCsv) and episode_K.csv for the first `traces` episodes.
void WriteEpisodeFiles(const std::string& dir,
                       const std::vector<dynamics::AutolandEpisode>& episodes,
                       const std::vector<std::string>& baseline_names,
                       const std::vector<std::vector<dynamics::AutolandEpisode>>& baselines,
                       int traces);

/// value_slices.svg: V over (d_x, d_h) with (alpha, V_x, V_h) fixed at each row of `fixed`
/// (paper units), like the paper's figure 5, V read off `value_function` by `reading`. `titles`
/// name the slices.
void WriteValueSlices(const std::string& path, const RbfNetwork& value_function,
                      const ValueReading& reading, const std::vector<Eigen::VectorXd>& fixed,
                      const std::vector<std::string>& titles);

/// trajectories.svg (d_h over d_x) and landing_states.svg / landing_actions.svg (the first
/// traced episode's state and actions over time, like figure 6). Traced episodes only.
void WriteTrajectoryPlots(const std::string& dir,
                          const std::vector<dynamics::AutolandEpisode>& episodes,
                          const LabelledPatterns* backward_patterns);

/// The two PNG figures of the issue, rendered by gnuplot (Debian gnuplot-nox):
/// value_function.png (figure 5: V over (d_x, d_h) at each slice of `fixed`, as in
/// WriteValueSlices; data in value_function.dat) and landing.png (figure 6: the first traced
/// episode's state and actions over time, from episode_0.csv). Returns the PNGs written, or the
/// reason they were not (gnuplot missing or failing) in "error"; never throws for gnuplot.
nlohmann::json WritePngFigures(const std::string& dir, const RbfNetwork& value_function,
                               const ValueReading& reading,
                               const std::vector<Eigen::VectorXd>& fixed,
                               const std::vector<std::string>& titles, bool have_trace);

}  // namespace vfa::experiments
