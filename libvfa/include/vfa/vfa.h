#pragma once

/// @file
/// Umbrella header: the whole public API of vfa.

#include "vfa/action_maximizer.h"
#include "vfa/assert.h"
#include "vfa/atomic_file.h"
#include "vfa/backward_exploration.h"
#include "vfa/forward_exploration.h"
#include "vfa/learned_projection.h"
#include "vfa/least_squares_objective.h"
#include "vfa/mlp.h"
#include "vfa/mlp_fit_objective.h"
#include "vfa/projection_network.h"
#include "vfa/projected_value.h"
#include "vfa/random.h"
#include "vfa/statistics.h"
#include "vfa/rbf_fit_objective.h"
#include "vfa/rbf_fitter.h"
#include "vfa/rbf_network.h"
#include "vfa/structure_adaptation.h"
#include "vfa/trainer.h"
#include "vfa/transition_dataset.h"
#include "vfa/types.h"
#include "vfa/version.h"

#include "vfa/solvers/candidate_set_maximizer.h"
#include "vfa/solvers/ceres_trainer.h"
#include "vfa/solvers/make_action_maximizer.h"
#include "vfa/solvers/make_trainer.h"
#include "vfa/solvers/nlopt_action_maximizer.h"
#include "vfa/solvers/rprop_trainer.h"
#include "vfa/dynamics.h"
