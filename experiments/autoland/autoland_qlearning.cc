#include "autoland/autoland_qlearning.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "autoland/autoland_evaluation.h"
#include "autoland/autoland_exploration.h"
#include "autoland/autoland_report.h"
#include "common/config_archive.h"
#include "common/output.h"
#include "vfa/assert.h"
#include "vfa/atomic_file.h"
#include "vfa/dynamics/aircraft_dynamics.h"
#include "vfa/dynamics/aircraft_model.h"
#include "vfa/dynamics/autoland.h"
#include "vfa/solvers/candidate_set_maximizer.h"

namespace vfa::experiments {
namespace {

using Clock = std::chrono::steady_clock;
using dynamics::AircraftStateFromPaperUnits;
using dynamics::AircraftStateToPaperUnits;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

constexpr double kBytesPerEntry = 12.0;  // A double of Q and a 32-bit visit count.

TabularQLearning::Options LearnerOptions(const AutolandConfig& config,
                                         const dynamics::AutolandTask& task) {
  const AutolandQLearningConfig& q = config.qlearning;
  TabularQLearning::Options o;
  o.episodes = q.episodes;
  // One step more than the task's limit, so the task's own kStepLimit ending (terminal,
  // reward 0) ends every long episode rather than the learner's cut.
  o.max_steps = task.options().max_steps + 1;
  o.gamma = q.gamma;
  o.learning_rate_schedule = LearningRateScheduleFromString(q.alpha_schedule);
  o.learning_rate = q.alpha;
  o.learning_rate_power = q.alpha_power;
  o.epsilon_start = q.epsilon_start;
  o.epsilon_end = q.epsilon_end;
  o.epsilon_schedule = ExplorationScheduleFromString(q.epsilon_schedule);
  o.epsilon_decay_fraction = q.epsilon_decay;
  o.initial_value = q.initial_q;
  o.failed_step_reward = 0.0;  // As every ending but a landing.
  o.max_table_entries = static_cast<std::int64_t>(q.max_table_mb * 1e6 / kBytesPerEntry);
  o.seed = config.seed;  // The training seed; the evaluation starts come from eval_seed.
  return o;
}

// learning.csv: the learning curve in 100 blocks of episodes.
std::string LearningCsv(const TabularQLearning::Summary& s) {
  std::ostringstream out;
  out << "first_episode,episodes,successes,mean_steps\n";
  const int n = static_cast<int>(s.records.size());
  const int block = std::max(1, n / 100);
  for (int first = 0; first < n; first += block) {
    const int last = std::min(n, first + block);
    int successes = 0;
    double steps = 0;
    for (int e = first; e < last; ++e) {
      successes += s.records[e].success;
      steps += s.records[e].steps;
    }
    out << first << ',' << last - first << ',' << successes << ',' << steps / (last - first) << '\n';
  }
  return out.str();
}

}  // namespace

bool AutolandQLearningConfig::IsValid(std::string* error) const {
  std::ostringstream out;
  if (bins < 1) {
    out << "bins is " << bins << ", expected >= 1";
  } else if (box != "regions" && box != "task") {
    out << "box is '" << box << "', expected regions or task";
  } else if (actions < 1) {
    out << "actions is " << actions << ", expected >= 1";
  } else if (max_table_mb < 1) {
    out << "max_table_mb is " << max_table_mb << ", expected >= 1";
  } else if (bins > 64 || static_cast<double>(actions) * std::pow(bins, 5) * kBytesPerEntry >
                              max_table_mb * 1e6) {
    // bins^5 cells (the aircraft state has five dimensions); at most `actions` candidates.
    out << "max_table_mb is " << max_table_mb << ", but the table of " << bins << "^5 cells x "
        << actions << " actions needs "
        << static_cast<double>(actions) * std::pow(bins, 5) * kBytesPerEntry / 1e6
        << " MB (12 bytes per entry); use fewer bins or actions";
  } else if (alpha_schedule != "constant" && alpha_schedule != "inverse-visits") {
    out << "alpha_schedule is '" << alpha_schedule << "', expected constant or inverse-visits";
  } else if (epsilon_schedule != "linear" && epsilon_schedule != "exponential") {
    out << "epsilon_schedule is '" << epsilon_schedule << "', expected linear or exponential";
  } else {
    // The learner's own ranges (episodes, gamma, alpha, epsilon, ...), under this config's names.
    TabularQLearning::Options o;
    o.episodes = episodes;
    o.gamma = gamma;
    o.learning_rate = alpha;
    o.learning_rate_power = alpha_power;
    o.epsilon_start = epsilon_start;
    o.epsilon_end = epsilon_end;
    o.epsilon_decay_fraction = epsilon_decay;
    o.initial_value = initial_q;
    std::string detail;
    if (o.IsValid(&detail)) return true;
    static const std::pair<const char*, const char*> kNames[] = {
        {"learning_rate_power", "alpha_power"}, {"learning_rate", "alpha"},
        {"epsilon_decay_fraction", "epsilon_decay"}, {"initial_value", "initial_q"}};
    for (const auto& [from, to] : kNames) {
      const size_t at = detail.find(from);
      if (at != std::string::npos) {
        detail.replace(at, std::string(from).size(), to);
        break;
      }
    }
    out << detail;
  }
  if (error != nullptr) *error = out.str();
  return false;
}

QTableController::QTableController(std::shared_ptr<const TabularQLearning> table, Box action_bounds)
    : AircraftController(std::move(action_bounds)), table_(std::move(table)),
      counters_(std::make_shared<Counters>()) {
  VFA_THROW_UNLESS(table_ != nullptr, "QTableController(): null table");
  VFA_THROW_UNLESS(table_->actions().rows() == 2, "QTableController(): actions have size "
                                                      << table_->actions().rows() << ", expected 2");
}

std::unique_ptr<dynamics::AircraftController> QTableController::Clone() const {
  auto copy = std::make_unique<QTableController>(table_, action_bounds());
  copy->counters_ = counters_;  // Shared: the totals are over all clones.
  return copy;
}

void QTableController::DoAct(CRef state, std::mt19937_64* /*rng*/, Eigen::VectorXd* action) {
  ++counters_->decisions;
  if (!table_->IsVisited(state)) ++counters_->unvisited;
  *action = table_->GreedyAction(state);
}

Box QLearningGridBox(const AutolandConfig& config) {
  const dynamics::AutolandTask task(config.task.ToOptions());
  if (config.qlearning.box == "task") {
    Box box = task.options().state_box;
    box.lower(dynamics::kDh) = 0.0;  // Airborne states only; the task box's lower d_h is unused.
    return box;
  }
  VFA_THROW_UNLESS(config.qlearning.box == "regions",
                   "QLearningGridBox(): box is '" << config.qlearning.box
                                                  << "', expected regions or task");
  return StartTargetHull(task);
}

nlohmann::json RunAutolandQLearning(const AutolandConfig& config, const std::string& out_dir,
                                    const std::string& load_dir) {
  std::string error;
  if (!config.IsValid(&error)) throw std::invalid_argument("autoland: invalid config: " + error);
  VFA_THROW_UNLESS(load_dir.empty(), "autoland: method=q-learning cannot --load "
                                         << load_dir << ": the Q table is not saved; rerun it");
  EnsureDirectory(out_dir);
  const Clock::time_point begin = Clock::now();
  nlohmann::json seconds = nlohmann::json::object();
  const dynamics::AutolandTask task(config.task.ToOptions());
  WriteJson(out_dir + "/config.json",
            {{"config", ConfigToJson(config)}, {"load", load_dir}, {"build", BuildInfo()}});

  const std::unique_ptr<dynamics::AircraftDynamics> truth =
      dynamics::MakeAircraftDynamics(config.integrator);
  solvers::CandidateSetMaximizer::Options candidates;
  candidates.count = config.qlearning.actions;
  const Eigen::MatrixXd actions =
      solvers::CandidateSetMaximizer(candidates).Candidates(truth->action_bounds(), nullptr);
  const UniformGrid grid(QLearningGridBox(config), config.qlearning.bins);
  auto learner = std::make_shared<TabularQLearning>(grid, actions, LearnerOptions(config, task));

  // Learning: forward episodes on the true simulator from table 1 starts (the learner's
  // generator, seeded by `seed`); reward 1 for a landing, 0 for every other ending.
  std::fprintf(stderr,
               "[1/2] q-learning: %lld cells (%d bins per dimension, box %s) x %d actions, %d "
               "episodes on the true simulator (%s)\n",
               static_cast<long long>(grid.num_cells()), config.qlearning.bins,
               config.qlearning.box.c_str(), learner->num_actions(), config.qlearning.episodes,
               config.integrator.c_str());
  std::array<long, std::size(dynamics::kAutolandEndings) + 1> endings{};
  QLearningTask q_task;
  q_task.sample_start = [&task](Rng* rng) { return task.SampleStart(rng); };
  q_task.feedback = [&task, &endings](CRef, CRef, CRef next, int steps) {
    const dynamics::AutolandOutcome outcome = task.Classify(next, steps);
    QLearningFeedback f;
    if (outcome != dynamics::AutolandOutcome::kInFlight) {
      ++endings[static_cast<size_t>(outcome)];
      f.terminal = true;
      f.success = outcome == dynamics::AutolandOutcome::kLanded;
      f.reward = f.success ? 1.0 : 0.0;
    }
    return f;
  };
  Clock::time_point t0 = Clock::now();
  const TabularQLearning::Summary learned = learner->Learn(*truth, q_task);
  seconds["q_learning"] = Seconds(t0);
  std::fprintf(stderr, "  %s\n", learned.BriefReport().c_str());
  WriteFileAtomically(out_dir + "/learning.csv", LearningCsv(learned));
  nlohmann::json learning_outcomes = nlohmann::json::object();
  for (const dynamics::AutolandOutcome o : dynamics::kAutolandEndings) {
    learning_outcomes[ToString(o)] = endings[static_cast<size_t>(o)];
  }
  learning_outcomes["step-failed"] = learning_outcomes["step-failed"].get<long>() + learned.failed_steps;

  // Evaluation: the same starts, episodes and statistics as the RBF method.
  t0 = Clock::now();
  std::fprintf(stderr, "[2/2] greedy table policy on the true simulator (%s), %d runs\n",
               config.integrator.c_str(), config.runs);
  const std::vector<Eigen::VectorXd> starts = EvaluationStarts(task, config.runs, config.eval_seed);
  const QTableController policy(learner, truth->action_bounds());
  const std::vector<dynamics::AutolandEpisode> episodes = FlyEpisodes(
      *truth, task, policy, starts, config.eval_seed, config.threads, config.traces, "q-learning");
  seconds["evaluation"] = Seconds(t0);

  nlohmann::json results = EpisodeStatistics(episodes);
  results["method"] = "q-learning";
  results["paper_claim"] = "section 5: in a discretised state space \"the number of states becomes "
                           "huge, especially in high dimensional spaces\"";
  std::vector<std::string> baseline_names;
  std::vector<std::vector<dynamics::AutolandEpisode>> baseline_episodes;
  if (config.baselines) {
    t0 = Clock::now();
    results["baselines"] = FlyBaselines(*truth, task, starts, config.eval_seed, config.threads,
                                        &baseline_names, &baseline_episodes);
    seconds["baselines"] = Seconds(t0);
  }
  const long decisions = policy.counters().decisions;
  const long unvisited = policy.counters().unvisited;
  const Eigen::VectorXd box_lower = AircraftStateToPaperUnits(grid.box().lower);
  const Eigen::VectorXd box_upper = AircraftStateToPaperUnits(grid.box().upper);
  results["q_learning"] = {
      {"bins", config.qlearning.bins},
      {"box", config.qlearning.box},
      {"box_lower_paper_units", std::vector<double>(box_lower.data(), box_lower.data() + 5)},
      {"box_upper_paper_units", std::vector<double>(box_upper.data(), box_upper.data() + 5)},
      {"cells", grid.num_cells()},
      {"actions", learner->num_actions()},
      {"table_entries", grid.num_cells() * learner->num_actions()},
      {"table_mb", grid.num_cells() * learner->num_actions() * kBytesPerEntry / 1e6},
      {"visited_cells", learned.visited_cells},
      {"visited_fraction", static_cast<double>(learned.visited_cells) / grid.num_cells()},
      {"visited_pairs", learned.visited_pairs},
      {"episodes", learned.episodes},
      {"steps", learned.steps},
      {"same_cell_fraction",
       learned.steps > 0 ? static_cast<double>(learned.same_cell_steps) / learned.steps : 0.0},
      {"learning_successes", learned.successes},
      {"first_success_episode", learned.first_success_episode},
      {"learning_outcomes", learning_outcomes},
      {"final_epsilon", learned.final_epsilon},
      {"seconds", learned.seconds},
      {"evaluation_decisions", decisions},
      {"evaluation_unvisited_fraction",
       decisions > 0 ? static_cast<double>(unvisited) / decisions : 0.0},
      {"report", learned.BriefReport()}};
  results["training_seconds"] = learned.seconds;
  results["integrator"] = config.integrator;
  results["eval_seed"] = config.eval_seed;
  results["seed"] = config.seed;

  WriteEpisodeFiles(out_dir, episodes, baseline_names, baseline_episodes, config.traces);
  WriteTrajectoryPlots(out_dir, episodes, nullptr);
  seconds["total"] = Seconds(begin);
  results["seconds"] = seconds;
  WriteJson(out_dir + "/results.json", results);
  return results;
}

std::string AutolandQLearningSummaryText(const nlohmann::json& r) {
  std::ostringstream out;
  char line[512];
  const nlohmann::json& q = r["q_learning"];
  out << "vfa autoland: tabular Q-learning (eq. 13), " << q["bins"].get<int>()
      << " bins per dimension (" << q["cells"].get<long long>() << " cells) x "
      << q["actions"].get<int>() << " actions, greedy table policy on the true simulator ("
      << r["integrator"].get<std::string>() << "), eval seed " << r["eval_seed"].get<std::uint64_t>()
      << "\n";
  out << SuccessRateLine("q-learning", r);
  std::snprintf(line, sizeof(line),
                "  learning: %d episodes, %lld steps, %d landings; visited %lld of %lld cells "
                "(%.1f%%); %.1f%% of steps stay in their cell; %.1f%% of evaluation decisions "
                "in unvisited cells\n",
                q["episodes"].get<int>(), q["steps"].get<long long>(),
                q["learning_successes"].get<int>(), q["visited_cells"].get<long long>(),
                q["cells"].get<long long>(), 100.0 * q["visited_fraction"].get<double>(),
                100.0 * q["same_cell_fraction"].get<double>(),
                100.0 * q["evaluation_unvisited_fraction"].get<double>());
  out << line;
  if (r.contains("baselines")) {
    out << "baselines on the same starts:\n";
    for (const auto& [name, s] : r["baselines"].items()) out << SuccessRateLine(name.c_str(), s);
  }
  out << StageTimesLine(r["seconds"]);
  return out.str();
}

}  // namespace vfa::experiments
