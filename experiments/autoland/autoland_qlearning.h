#pragma once

// `vfa autoland --set method=q-learning` (docs/q_learning.md): the discretised Q-learning
// baseline of the paper's related work (section 5, eq. 13) on the same autoland task. Q-learning
// learns from forward episodes on the true simulator (the `integrator`) from table 1 starts drawn
// from the training `seed`; reward 1 for a landing in the target region, 0 for every other
// ending, and every ending ends the episode. Its greedy table lookup is then evaluated by the
// same code, on the same `runs` starts from `eval_seed`, as the RBF method (FlyEpisodes,
// EpisodeStatistics), with the same baselines.

#include <atomic>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "autoland/autoland_config.h"
#include "vfa/dynamics/aircraft_controllers.h"
#include "vfa/q_learning.h"
#include "vfa/types.h"

namespace vfa::experiments {

/// The greedy policy of a learned table: a = argmax_a Q(cell(z), a) (the first candidate on
/// ties, so a never-visited cell flies candidate 0). Counts its decisions, and those made in
/// cells learning never updated, in counters shared by all clones (atomic, so the totals do not
/// depend on the evaluation's thread count).
class QTableController final : public dynamics::AircraftController {
 public:
  struct Counters {
    std::atomic<long> decisions{0};
    std::atomic<long> unvisited{0};  ///< Decisions in cells without a single update.
  };
  /// @throws std::invalid_argument on a null table or an action size other than 2.
  QTableController(std::shared_ptr<const TabularQLearning> table, Box action_bounds);
  std::string name() const override { return "q-learning"; }
  std::unique_ptr<dynamics::AircraftController> Clone() const override;
  const Counters& counters() const { return *counters_; }

 private:
  void DoAct(CRef state, std::mt19937_64* rng, Eigen::VectorXd* action) override;

  std::shared_ptr<const TabularQLearning> table_;
  std::shared_ptr<Counters> counters_;
};

/// The grid box of qlearning.box (SI units): "regions" or "task" (autoland_qlearning_config.h).
/// @throws std::invalid_argument on another name.
Box QLearningGridBox(const AutolandConfig& config);

/// method=q-learning: learns, evaluates, writes config.json, results.json (the RBF method's keys
/// for the evaluation plus a `q_learning` block), episodes.csv, learning.csv, episode_K.csv and
/// trajectories.svg into out_dir, and returns results.json's content.
/// @throws std::invalid_argument on an invalid config or a non-empty load_dir (the table is not
/// saved, so there is nothing to load), std::runtime_error on file problems.
nlohmann::json RunAutolandQLearning(const AutolandConfig& config, const std::string& out_dir,
                                    const std::string& load_dir);

/// The summary `vfa autoland` prints for a q-learning run.
std::string AutolandQLearningSummaryText(const nlohmann::json& results);

}  // namespace vfa::experiments
