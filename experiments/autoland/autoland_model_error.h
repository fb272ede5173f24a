#pragma once

// The method's model error where the greedy actually flies (docs/autoland_sessions.md, "The true model
// with today's defaults"): held-out errors of P+ and P- are measured on their training
// distribution, which is not where the evaluation's aircraft go.

#include <vector>

#include <nlohmann/json.hpp>

#include "vfa/dynamics.h"
#include "vfa/dynamics/autoland_episodes.h"

namespace vfa::experiments {

/// The lower edges (m) of the height bands ModelErrorAlongFlights sorts steps into; the last
/// band is open above.
inline constexpr double kModelErrorBandsM[] = {0.0, 50.0, 250.0, 1000.0, 3000.0};

/// For every step t of every traced episode (states and actions recorded; the others are
/// skipped): forward's error P+(z_t, a_t) - z_{t+1} against the simulator's successor, and, if
/// `inverse` is not null, P-(z_{t+1}, a_t) - z_t (steps it finds no predecessor for are
/// counted, not averaged). Grouped by the episode's outcome and z_t's height band, each group
/// gives its steps and, per state dimension in paper units (km, km, deg, km/h, km/h), the mean
/// signed error and the median absolute error. Heights below the first edge go to the first
/// band. Returns {"traced_episodes", "steps", "units", "bands_m", "p_plus", "p_minus"}, where
/// p_plus and p_minus map an outcome to a list of bands (empty bands left out); p_minus is
/// null without an inverse.
/// @throws std::invalid_argument if a traced episode's states and actions do not match.
nlohmann::json ModelErrorAlongFlights(const Dynamics& forward, const Dynamics* inverse,
                                      const std::vector<dynamics::AutolandEpisode>& episodes);

}  // namespace vfa::experiments
