#pragma once

// The reduced V1 training configuration of the path-planning tests (about a second in Release).

#include <string>

#include "pathplan/v1_training.h"

namespace vfa::experiments::pathplan {

inline V1DataOptions SmallV1Data(const std::string& labels = "best-of") {
  V1DataOptions data;
  data.labels = labels;
  data.start_states = 600;
  data.rollouts = 4;
  data.iterations = 1;  // greedy relabelling rounds (unused by the other label modes)
  return data;
}

inline V1FitOptions SmallV1Fit() {
  V1FitOptions fit;
  fit.neurons = 40;
  fit.epochs = 150;
  fit.rounds = 2;
  fit.refit_epochs = 150;
  return fit;
}

}  // namespace vfa::experiments::pathplan
