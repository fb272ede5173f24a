#pragma once

// The configs of `vfa simulate aircraft` and `vfa simulate room` (one field list each; nested
// configs under "aircraft.", "task.", "reference.", "room.").

#include <cstdint>
#include <string>

#include "common/aircraft_config.h"
#include "common/prefixed_archive.h"
#include "common/room_config.h"
#include "vfa/dynamics/autoland_episodes.h"
#include "vfa/dynamics/room_episodes.h"

namespace vfa::experiments {

struct SimulateAircraftConfig {
  std::string controller = "reference";
  int runs = 1000;
  std::uint64_t seed = 1;
  int traces = 3;
  double constant_p_kn = 0.0;
  double constant_r_deg = 0.0;
  AircraftConfig aircraft;
  AutolandTaskConfig task;
  ReferenceControllerConfig reference;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("controller", &controller, "reference, random or constant");
    a->Visit("runs", &runs, "episodes from seeded table-1 starts");
    a->Visit("seed", &seed, "episode k uses seed_seq{seed, k}");
    a->Visit("traces", &traces, "the first episodes written as episode_K.csv");
    a->Visit("constant_p_kn", &constant_p_kn, "the constant controller's thrust [kN]");
    a->Visit("constant_r_deg", &constant_r_deg, "the constant controller's pitch rate [deg/step]");
    SerializeNested(a, "aircraft", &aircraft);
    SerializeNested(a, "task", &task);
    SerializeNested(a, "reference", &reference);
  }
  bool IsValid(std::string* error) const;
  /// @throws std::invalid_argument unless IsValid().
  dynamics::AutolandRunOptions ToRunOptions() const;
};

struct SimulateRoomConfig {
  std::string policy = "straight";
  std::string obstacles = "static";
  int trials = 1000;
  std::uint64_t seed = 1;
  int threads = 1;
  int traces = 3;
  double exploration_change_probability = dynamics::ExplorationPolicy::Options().change_probability;
  double potential_field_range = dynamics::PotentialFieldPolicy::Options().influence_range;
  double potential_field_gain = dynamics::PotentialFieldPolicy::Options().gain;
  RoomConfig room;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("policy", &policy, "exploration, straight or potential-field");
    a->Visit("obstacles", &obstacles, "static, dynamic or both");
    a->Visit("trials", &trials, "episodes per obstacle mode");
    a->Visit("seed", &seed, "trial k's room, start, goal and obstacle motion come from (seed, k)");
    a->Visit("threads", &threads, "trials run in parallel (results do not depend on it)");
    a->Visit("traces", &traces, "the first trials' paths written as path_MODE_K.csv");
    a->Visit("exploration_change_probability", &exploration_change_probability,
             "exploration: chance of a random turn per cycle");
    a->Visit("potential_field_range", &potential_field_range,
             "potential field: obstacles with a larger gap are ignored [m]");
    a->Visit("potential_field_gain", &potential_field_gain, "potential field: repulsion gain [m]");
    SerializeNested(a, "room", &room);
  }
  bool IsValid(std::string* error) const;
  /// The policy these fields describe. @throws std::invalid_argument on an unknown name.
  std::unique_ptr<dynamics::RoomPolicy> MakePolicy() const;
};

}  // namespace vfa::experiments
