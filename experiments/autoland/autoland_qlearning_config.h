#pragma once

// The `qlearning.*` keys of `vfa autoland` (method=q-learning, docs/q_learning.md): tabular
// Q-learning (eq. 13) over a uniform grid of the aircraft state, the discretised baseline the
// paper's related work (section 5) sets its method against. One field list.

#include <cstdint>
#include <string>

namespace vfa::experiments {

struct AutolandQLearningConfig {
  int bins = 6;                   ///< Bins per state dimension (6^5 = 7776 cells).
  /// The grid's box: regions (table 1's start and target regions' union widened by 10% of each
  /// range, d_h from 0, V_x from 0; the region landings pass through) or task (the task's state
  /// box, d_h from 0). States outside fall into the edge cells.
  std::string box = "regions";
  int actions = 36;               ///< Candidate actions: the even grid of grid-N (36 = 6 x 6).
  int episodes = 1000000;         ///< Learning episodes (about 50 s on one core, docs/q_learning.md).
  double gamma = 0.99;            ///< Discount of eq. 13 (0.99^300 = 0.05).
  std::string alpha_schedule = "constant";  ///< constant | inverse-visits.
  double alpha = 0.1;             ///< Learning rate (constant) or its scale (inverse-visits).
  double alpha_power = 0.8;       ///< inverse-visits: alpha / n^power.
  double epsilon_start = 0.1;     ///< Random-action probability at the first episode.
  double epsilon_end = 0.05;      ///< ... after the decay.
  std::string epsilon_schedule = "linear";  ///< linear | exponential.
  double epsilon_decay = 0.8;     ///< Fraction of the episodes over which epsilon decays.
  double initial_q = 1.0;         ///< Q before learning: 1 is optimistic for reward 1 (0: neutral).
  int max_table_mb = 400;         ///< Refuse tables larger than this (12 bytes per entry).

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("bins", &bins, "bins per state dimension (cells = bins^5)");
    a->Visit("box", &box, "grid box: regions (table 1 start/target union +10%) or task (state box)");
    a->Visit("actions", &actions, "candidate actions, the even grid of grid-N (36 = 6 x 6)");
    a->Visit("episodes", &episodes, "learning episodes on the true simulator");
    a->Visit("gamma", &gamma, "discount of eq. 13");
    a->Visit("alpha_schedule", &alpha_schedule, "learning rate: constant or inverse-visits");
    a->Visit("alpha", &alpha, "learning rate (constant) or its scale (inverse-visits)");
    a->Visit("alpha_power", &alpha_power, "inverse-visits: alpha / visits^power, in (0, 1]");
    a->Visit("epsilon_start", &epsilon_start, "random-action probability, first episode");
    a->Visit("epsilon_end", &epsilon_end, "random-action probability after the decay");
    a->Visit("epsilon_schedule", &epsilon_schedule, "epsilon decay: linear or exponential");
    a->Visit("epsilon_decay", &epsilon_decay, "fraction of the episodes over which epsilon decays");
    a->Visit("initial_q", &initial_q, "Q before learning (0; 1 is optimistic for reward 1)");
    a->Visit("max_table_mb", &max_table_mb, "refuse larger Q tables (12 bytes per entry)");
  }
  /// False with the reason (key names without the "qlearning." prefix) for invalid values.
  bool IsValid(std::string* error) const;
};

}  // namespace vfa::experiments
