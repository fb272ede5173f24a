#pragma once

// The default autoland pipeline with smaller budgets, on the true projections so that tests of
// what the defaults land stay fast, and the tests' output directories (shared by the autoland
// experiment, draws and exploration tests).

#include <filesystem>
#include <string>

#include "autoland/autoland_config.h"

namespace vfa::experiments {

/// The defaults with `trajectories` backward trajectories in 3 restart islands and `runs`
/// evaluation runs from eval seed 5, 2 threads, no baselines, no traces, one training draw.
inline AutolandConfig ReducedDefaults(int trajectories, int runs) {
  AutolandConfig c;
  c.projection = "true";
  c.trajectories = trajectories;
  c.restart_islands = 3;
  c.runs = runs;
  c.eval_seed = 5;
  c.threads = 2;
  c.baselines = false;
  c.traces = 0;
  c.draws = 1;  // One training: the draws' selection has its own test, and 2 x 200 flights are slow.
  c.combined_episodes = 20;  // The fill's round, with a tenth of its greedy episodes.
  return c;
}

/// `c` with the draws of sessions 16-34, none with backward noise (since session 35 the default
/// draw_noise=both gives half of the candidates backward_noise), for the tests of draw keys that
/// the noise does not concern.
inline AutolandConfig NoiselessDraws(AutolandConfig c) {
  c.draw_noise = "all";
  c.backward_noise.clear();
  return c;
}

/// An empty path for a test's output, vfa_autoland_test_<name> under the system's temporary
/// directory (removed if it exists); each test uses names of its own.
inline std::string AutolandTestDir(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("vfa_autoland_test_" + name);
  std::filesystem::remove_all(dir);
  return dir.string();
}

}  // namespace vfa::experiments
