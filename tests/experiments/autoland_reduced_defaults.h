#pragma once

// The default autoland pipeline with smaller budgets, on the true projections so that tests of
// what the defaults land stay fast (shared by autoland_experiment_test and
// autoland_exploration_test).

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
  return c;
}

}  // namespace vfa::experiments
