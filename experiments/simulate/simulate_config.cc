#include "simulate/simulate_config.h"

#include <stdexcept>

#include "common/validates.h"

namespace vfa::experiments {

bool SimulateAircraftConfig::IsValid(std::string* error) const {
  return Validates(
      [this] {
        std::string detail;
        if (!ToRunOptions().IsValid(&detail)) throw std::invalid_argument(detail);
      },
      error);
}

dynamics::AutolandRunOptions SimulateAircraftConfig::ToRunOptions() const {
  dynamics::AutolandRunOptions o;
  o.controller = controller;
  o.runs = runs;
  o.seed = seed;
  o.num_traces = traces;
  o.constant_action_paper = Eigen::Vector2d(constant_p_kn, constant_r_deg);
  o.dynamics = aircraft.ToOptions();
  o.integrator = aircraft.integrator;
  o.task = task.ToOptions();
  o.reference = reference.ToOptions();
  std::string error;
  if (!o.IsValid(&error)) throw std::invalid_argument(error);
  return o;
}

bool SimulateRoomConfig::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  if (!RoomTrialKeysAreValid(obstacles, trials, threads, traces, error)) return false;
  if (!room.IsValid(error)) return false;
  try {
    MakePolicy();
  } catch (const std::exception& e) {
    return fail(e.what());
  }
  return true;
}

std::unique_ptr<dynamics::RoomPolicy> SimulateRoomConfig::MakePolicy() const {
  if (policy == "exploration") {
    dynamics::ExplorationPolicy::Options o;
    o.change_probability = exploration_change_probability;
    return std::make_unique<dynamics::ExplorationPolicy>(o);
  }
  if (policy == "potential-field") {
    dynamics::PotentialFieldPolicy::Options o;
    o.influence_range = potential_field_range;
    o.gain = potential_field_gain;
    return std::make_unique<dynamics::PotentialFieldPolicy>(o);
  }
  return dynamics::MakeRoomPolicy(policy);  // straight, or the error listing the names
}

}  // namespace vfa::experiments
