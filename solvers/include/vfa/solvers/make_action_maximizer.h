#pragma once

#include <memory>
#include <string>

#include "vfa/action_maximizer.h"

namespace vfa::solvers {

/// Builds an action maximiser from its name, so experiments select one with
/// `--set argmax=<name>` (docs/action_selection.md lists the names):
///
///   <candidates>              grid-N | grid+previous-N | random-N; "candidates-N" is an alias
///                             of grid-N; "-N" may be left out (N = 40, the paper's number)
///   nlopt:<ALGORITHM>         NloptActionMaximizer, e.g. nlopt:LN_BOBYQA, nlopt:GN_DIRECT_L
///
/// followed by optional ",key=value" settings:
///   candidate sets: seed=<uint>                      (random only)
///   nlopt:          starts=<int> candidates=<candidate name> xtol_rel=<x> xtol_abs=<x>
///                   ftol_rel=<x> max_evaluations=<int> polish=<LN_/LD_ algorithm>|none
///                   gradient=fail|inexact seed=<uint>
///
/// Examples: "candidates-40", "grid+previous-40", "random-64,seed=3",
/// "nlopt:LD_SLSQP,gradient=inexact,starts=1", "nlopt:LN_COBYLA,candidates=grid-16".
/// @throws std::invalid_argument naming MakeActionMaximizer() and the offending part on an
/// unknown name, key or malformed value (or invalid options).
std::unique_ptr<ActionMaximizer> MakeActionMaximizer(const std::string& name);

}  // namespace vfa::solvers
