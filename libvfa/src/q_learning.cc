#include "vfa/q_learning.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

#include "vfa/assert.h"

namespace vfa {

const char* ToString(TabularQLearning::LearningRateSchedule schedule) {
  switch (schedule) {
    case TabularQLearning::LearningRateSchedule::kConstant: return "constant";
    case TabularQLearning::LearningRateSchedule::kInverseVisits: return "inverse-visits";
  }
  return "unknown";
}

const char* ToString(TabularQLearning::ExplorationSchedule schedule) {
  switch (schedule) {
    case TabularQLearning::ExplorationSchedule::kLinear: return "linear";
    case TabularQLearning::ExplorationSchedule::kExponential: return "exponential";
  }
  return "unknown";
}

TabularQLearning::LearningRateSchedule LearningRateScheduleFromString(const std::string& name) {
  for (auto s : {TabularQLearning::LearningRateSchedule::kConstant,
                 TabularQLearning::LearningRateSchedule::kInverseVisits}) {
    if (name == ToString(s)) return s;
  }
  VFA_THROW_UNLESS(false, "LearningRateScheduleFromString(): unknown schedule '"
                              << name << "', expected constant or inverse-visits");
  return TabularQLearning::LearningRateSchedule::kConstant;  // unreachable
}

TabularQLearning::ExplorationSchedule ExplorationScheduleFromString(const std::string& name) {
  for (auto s : {TabularQLearning::ExplorationSchedule::kLinear,
                 TabularQLearning::ExplorationSchedule::kExponential}) {
    if (name == ToString(s)) return s;
  }
  VFA_THROW_UNLESS(false, "ExplorationScheduleFromString(): unknown schedule '"
                              << name << "', expected linear or exponential");
  return TabularQLearning::ExplorationSchedule::kLinear;  // unreachable
}

bool TabularQLearning::Options::IsValid(std::string* error) const {
  std::ostringstream out;
  auto in01 = [](double x) { return x >= 0.0 && x <= 1.0; };
  if (episodes < 1) {
    out << "episodes is " << episodes << ", expected >= 1";
  } else if (max_steps < 1) {
    out << "max_steps is " << max_steps << ", expected >= 1";
  } else if (!in01(gamma)) {
    out << "gamma is " << gamma << ", expected in [0, 1]";
  } else if (!(learning_rate > 0.0 && learning_rate <= 1.0)) {
    out << "learning_rate is " << learning_rate << ", expected in (0, 1]";
  } else if (!(learning_rate_power > 0.0 && learning_rate_power <= 1.0)) {
    out << "learning_rate_power is " << learning_rate_power << ", expected in (0, 1]";
  } else if (!in01(epsilon_start) || !in01(epsilon_end)) {
    out << "epsilon_start is " << epsilon_start << " and epsilon_end " << epsilon_end
        << ", expected both in [0, 1]";
  } else if (!(epsilon_decay_fraction > 0.0 && epsilon_decay_fraction <= 1.0)) {
    out << "epsilon_decay_fraction is " << epsilon_decay_fraction << ", expected in (0, 1]";
  } else if (!std::isfinite(initial_value)) {
    out << "initial_value is " << initial_value << ", expected a finite number";
  } else if (!std::isfinite(failed_step_reward)) {
    out << "failed_step_reward is " << failed_step_reward << ", expected a finite number";
  } else if (max_table_entries < 1) {
    out << "max_table_entries is " << max_table_entries << ", expected >= 1";
  } else {
    return true;
  }
  if (error != nullptr) *error = out.str();
  return false;
}

std::string TabularQLearning::Summary::BriefReport() const {
  std::ostringstream out;
  out << episodes << " episodes, " << steps << " steps, " << successes << " successes";
  if (first_success_episode >= 0) out << " (first in episode " << first_success_episode << ")";
  out << ", visited " << visited_cells << " of " << cells << " cells (" << visited_pairs
      << " cell-action pairs), epsilon " << final_epsilon << ", " << seconds << " s";
  return out.str();
}

TabularQLearning::TabularQLearning(UniformGrid grid, Eigen::MatrixXd actions, Options options)
    : grid_(std::move(grid)), actions_(std::move(actions)), options_(std::move(options)),
      rng_(options_.seed) {
  std::string error;
  VFA_THROW_UNLESS(options_.IsValid(&error), "TabularQLearning(): invalid options: " << error);
  VFA_THROW_UNLESS(actions_.cols() >= 1 && actions_.rows() >= 1,
                   "TabularQLearning(): the action set is empty (" << actions_.rows() << " x "
                                                                   << actions_.cols() << ")");
  VFA_THROW_UNLESS(actions_.allFinite(), "TabularQLearning(): the action set is not finite");
  const std::int64_t cells = grid_.num_cells();
  // Checked as a division so cells * actions cannot overflow.
  VFA_THROW_UNLESS(cells <= options_.max_table_entries / actions_.cols(),
                   "TabularQLearning(): the table would have "
                       << cells << " cells x " << actions_.cols() << " actions, more than "
                       << "max_table_entries = " << options_.max_table_entries
                       << " (12 bytes each); use fewer bins or actions");
  q_.setConstant(actions_.cols(), cells, options_.initial_value);
  visits_.assign(static_cast<size_t>(cells * actions_.cols()), 0);
  cell_visited_.assign(static_cast<size_t>(cells), 0);
}

double TabularQLearning::Epsilon(int episode) const {
  const double horizon = options_.epsilon_decay_fraction * options_.episodes;
  const double progress = std::min(1.0, episode / horizon);
  const double gap = options_.epsilon_start - options_.epsilon_end;
  if (options_.epsilon_schedule == ExplorationSchedule::kLinear) {
    return options_.epsilon_start - gap * progress;
  }
  return options_.epsilon_end + gap * std::pow(0.01, episode / horizon);
}

// Epsilon-greedy; greedy ties are broken uniformly at random, so that an untouched cell (all
// entries equal) does not always try action 0 first.
int TabularQLearning::ExploringAction(std::int64_t cell, double epsilon) {
  const int k = num_actions();
  if (epsilon > 0.0 && Uniform01(&rng_) < epsilon) {
    return std::min(k - 1, static_cast<int>(Uniform01(&rng_) * k));
  }
  const double* q = q_.col(cell).data();
  const double best = *std::max_element(q, q + k);
  int ties = 0;
  for (int a = 0; a < k; ++a) ties += q[a] == best;
  int pick = ties == 1 ? 0 : std::min(ties - 1, static_cast<int>(Uniform01(&rng_) * ties));
  for (int a = 0; a < k; ++a) {
    if (q[a] == best && pick-- == 0) return a;
  }
  VFA_DEMAND(false);
  return 0;
}

TabularQLearning::Summary TabularQLearning::Learn(const Dynamics& dynamics,
                                                  const QLearningTask& task) {
  VFA_THROW_UNLESS(task.sample_start && task.feedback,
                   "TabularQLearning::Learn(): the task has an empty sample_start or feedback");
  VFA_THROW_UNLESS(dynamics.state_size() == grid_.dim(),
                   "TabularQLearning::Learn(): the dynamics' state has size "
                       << dynamics.state_size() << ", the grid has dimension " << grid_.dim());
  VFA_THROW_UNLESS(dynamics.action_size() == actions_.rows(),
                   "TabularQLearning::Learn(): the dynamics' action has size "
                       << dynamics.action_size() << ", the action set has " << actions_.rows()
                       << " rows");
  for (Eigen::Index a = 0; a < actions_.cols(); ++a) {
    VFA_THROW_UNLESS(dynamics.action_bounds().Contains(actions_.col(a)),
                     "TabularQLearning::Learn(): action " << a
                                                          << " lies outside the dynamics' bounds");
  }
  const auto begin = std::chrono::steady_clock::now();
  Summary s;
  s.cells = grid_.num_cells();
  s.records.reserve(static_cast<size_t>(options_.episodes));
  const int k = num_actions();
  Eigen::VectorXd state(grid_.dim()), next(grid_.dim());
  for (int episode = 0; episode < options_.episodes; ++episode) {
    const double epsilon = Epsilon(episode);
    s.final_epsilon = epsilon;
    state = task.sample_start(&rng_);
    VFA_THROW_UNLESS(state.size() == grid_.dim() && state.allFinite(),
                     "TabularQLearning::Learn(): sample_start gave a state of size "
                         << state.size() << (state.allFinite() ? "" : " (not finite)")
                         << ", expected a finite state of size " << grid_.dim());
    std::int64_t cell = grid_.CellIndex(state);
    EpisodeRecord record;
    bool ended = false;
    for (int step = 1; step <= options_.max_steps && !ended; ++step) {
      const int a = ExploringAction(cell, epsilon);
      const StepStatus status = dynamics.TryStep(state, actions_.col(a), &next);
      double target = 0.0;
      std::int64_t next_cell = -1;
      if (!status.ok) {
        target = options_.failed_step_reward;
        record.total_reward += options_.failed_step_reward;
        ++s.failed_steps;
        ended = true;
      } else {
        const QLearningFeedback f = task.feedback(state, actions_.col(a), next, step);
        record.total_reward += f.reward;
        record.success = record.success || f.success;
        target = f.reward;
        if (f.terminal) {
          ++s.terminal_episodes;
          ended = true;
        } else {
          // A cut after max_steps still bootstraps: the state is not terminal.
          next_cell = grid_.CellIndex(next);
          s.same_cell_steps += next_cell == cell;
          target += options_.gamma * q_.col(next_cell).maxCoeff();
        }
      }
      // Eq. 13.
      std::uint32_t& n = visits_[static_cast<size_t>(cell * k + a)];
      if (n < std::numeric_limits<std::uint32_t>::max()) ++n;
      const double alpha =
          options_.learning_rate_schedule == LearningRateSchedule::kConstant
              ? options_.learning_rate
              : options_.learning_rate / std::pow(static_cast<double>(n), options_.learning_rate_power);
      q_(a, cell) += alpha * (target - q_(a, cell));
      cell_visited_[static_cast<size_t>(cell)] = 1;
      ++s.steps;
      ++record.steps;
      if (!ended) {
        state.swap(next);
        cell = next_cell;
      }
    }
    if (!ended) ++s.cut_episodes;
    if (record.success) {
      if (s.first_success_episode < 0) s.first_success_episode = episode;
      ++s.successes;
    }
    s.records.push_back(record);
    ++s.episodes;
  }
  s.visited_cells = std::count(cell_visited_.begin(), cell_visited_.end(), 1);
  s.visited_pairs = static_cast<std::int64_t>(visits_.size()) -
                    std::count(visits_.begin(), visits_.end(), std::uint32_t{0});
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  s.message = "Learned for " + std::to_string(s.episodes) + " episodes.";
  return s;
}

int TabularQLearning::GreedyActionIndex(CRef state) const {
  const std::int64_t cell = grid_.CellIndex(state);
  // An explicit loop: the first maximum on ties, whatever Eigen's visitor does.
  int best = 0;
  for (int a = 1; a < num_actions(); ++a) {
    if (q_(a, cell) > q_(best, cell)) best = a;
  }
  return best;
}

Eigen::VectorXd TabularQLearning::GreedyAction(CRef state) const {
  return actions_.col(GreedyActionIndex(state));
}

double TabularQLearning::StateValue(CRef state) const {
  return q_.col(grid_.CellIndex(state)).maxCoeff();
}

bool TabularQLearning::IsVisited(CRef state) const {
  return cell_visited_[static_cast<size_t>(grid_.CellIndex(state))] != 0;
}

std::uint32_t TabularQLearning::visits(std::int64_t cell, int action) const {
  VFA_THROW_UNLESS(cell >= 0 && cell < grid_.num_cells() && action >= 0 && action < num_actions(),
                   "TabularQLearning::visits(): entry (" << cell << ", " << action
                                                         << ") outside the table");
  return visits_[static_cast<size_t>(cell * num_actions() + action)];
}

}  // namespace vfa
