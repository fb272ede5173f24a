#include "pathplan/v1_training.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "pathplan/planner_policy.h"
#include "pathplan/v1_room_labels.h"
#include "vfa/assert.h"
#include "vfa/solvers/make_trainer.h"
#include "vfa/structure_adaptation.h"

namespace vfa::experiments::pathplan {
namespace {

using dynamics::kPi;

double Wrap(double angle) {
  angle = std::remainder(angle, 2.0 * kPi);
  return angle <= -kPi ? angle + 2.0 * kPi : angle;
}

bool Perceived(const dynamics::Room::Options& room, double gap, double angle) {
  return gap <= room.near_range ||
         (gap <= room.view_range && std::abs(angle) <= room.view_half_angle);
}

// The robot alone with one static obstacle, in a room so large that no wall or goal is met: the
// real room's Step (continuous collision check) and Perceive.
class SingleObstacleWorld {
 public:
  explicit SingleObstacleWorld(const dynamics::Room::Options& room, int horizon) : base_(room) {
    dynamics::Room::Options o = room;
    o.room_size = 1000.0;
    o.num_obstacles = 1;
    o.moving_obstacles = false;
    o.max_steps = horizon + 1;
    world_ = dynamics::Room(o);
    radii_ = 0.5 * (room.robot_diameter + room.obstacle_diameter);
  }
  void Start(double gap, double angle) {
    const Eigen::Vector2d robot(500.0, 500.0);
    const Eigen::Vector2d obstacle =
        robot + (gap + radii_) * Eigen::Vector2d(std::cos(angle), std::sin(angle));
    world_.SetState(robot, 0.0, Eigen::Vector2d(1.0, 1.0), {obstacle}, {obstacle});
  }
  // One cycle; returns the swept gap of the cycle (< 0: collision).
  double Step(double turn, std::mt19937_64* rng) {
    const double heading = world_.robot_heading() + turn;
    const Eigen::Vector2d start = world_.robot_position();
    const Eigen::Vector2d end =
        start + base_.step_length * Eigen::Vector2d(std::cos(heading), std::sin(heading));
    const Eigen::Vector2d obstacle = world_.obstacles()[0];
    const double swept =
        dynamics::ComputeClosestApproach(start, end, obstacle, obstacle).distance - radii_;
    world_.Step(turn, rng);
    return swept;
  }
  // The successor of `turn` without stepping: the swept gap of the cycle (< 0: collision) and
  // <d, alpha> of the obstacle from the successor pose.
  double Look(double turn, Eigen::Vector2d* relative) const {
    const double heading = world_.robot_heading() + turn;
    const Eigen::Vector2d start = world_.robot_position();
    const Eigen::Vector2d end =
        start + base_.step_length * Eigen::Vector2d(std::cos(heading), std::sin(heading));
    const Eigen::Vector2d obstacle = world_.obstacles()[0];
    const Eigen::Vector2d offset = obstacle - end;
    *relative = {offset.norm() - radii_, Wrap(std::atan2(offset.y(), offset.x()) - heading)};
    return dynamics::ComputeClosestApproach(start, end, obstacle, obstacle).distance - radii_;
  }
  const dynamics::Room& room() const { return world_; }
  // <d, alpha> of the obstacle from the robot, perceived or not.
  Eigen::Vector2d Relative() const {
    const Eigen::Vector2d offset = world_.obstacles()[0] - world_.robot_position();
    return {offset.norm() - radii_,
            Wrap(std::atan2(offset.y(), offset.x()) - world_.robot_heading())};
  }

 private:
  dynamics::Room::Options base_;
  dynamics::Room world_;
  double radii_ = 1.0;
};

// RbfFitter with the named trainer, `epochs` per round, on the labels of `data`.
RbfFitter::Summary RunV1Fitter(const V1FitOptions& options, int epochs, int rounds,
                               const V1Data& data, RbfNetwork* network) {
  solvers::TrainerSettings settings;
  settings.max_iterations = epochs;
  const std::unique_ptr<Trainer> trainer = solvers::MakeTrainer(options.trainer, settings);
  RbfFitter::Options fit;
  fit.max_rounds = rounds;
  fit.max_neurons = options.max_neurons;
  return RbfFitter(fit).Fit(*trainer, data.points, data.labels, network);
}

}  // namespace

bool V1DataOptions::IsValid(std::string* error) const {
  std::ostringstream out;
  if (labels != "best-of" && labels != "trajectory" && labels != "greedy" &&
      labels != "mean-of") {
    out << "labels is '" << labels << "', expected best-of, mean-of, trajectory or greedy";
  } else if (start_states < 1 || rollouts < 1 || horizon < 1) {
    out << "start_states, rollouts and horizon must be >= 1";
  } else if (!(gamma > 0.0 && gamma < 1.0)) {
    out << "gamma is " << gamma << ", expected in (0, 1)";
  } else if (!std::isfinite(min_start_gap)) {
    out << "min_start_gap must be finite";
  } else if (!(clearance >= 0.0 && clearance < 2.0)) {
    out << "clearance is " << clearance << ", expected in [0, 2) m";
  } else if (room_episodes < 0 || room_depth < 1 || room_depth > 4 || room_patterns < 1) {
    out << "room_episodes must be >= 0, room_depth in [1, 4] and room_patterns >= 1";
  } else if (iterations < 0 || greedy_candidates < 2) {
    out << "iterations must be >= 0 and greedy_candidates >= 2";
  } else if (!(greedy_epsilon >= 0.0 && greedy_epsilon <= 1.0)) {
    out << "greedy_epsilon is " << greedy_epsilon << ", expected in [0, 1]";
  } else {
    return true;
  }
  if (error != nullptr) *error = out.str();
  return false;
}

V1Data MakeV1Data(const dynamics::Room::Options& room, const V1DataOptions& options) {
  std::string error;
  VFA_THROW_UNLESS(options.IsValid(&error), "MakeV1Data(): invalid options: " << error);
  VFA_THROW_UNLESS(room.IsValid(&error), "MakeV1Data(): invalid room: " << error);
  VFA_THROW_UNLESS(options.min_start_gap < room.view_range,
                   "MakeV1Data(): min_start_gap " << options.min_start_gap
                                                  << " must be below view_range " << room.view_range);
  SingleObstacleWorld world(room, options.horizon);
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> gap_dist(options.min_start_gap, room.view_range);
  std::uniform_real_distribution<double> angle_dist(-kPi, kPi);
  std::uniform_real_distribution<double> turn_dist(-room.max_turn, room.max_turn);
  std::vector<Eigen::Vector2d> points;
  std::vector<double> labels;
  V1Data data;
  const bool best_of = options.labels != "trajectory";
  std::vector<Eigen::Vector2d> starts;
  for (int s = 0; s < options.start_states; ++s) {
    double gap = 0.0;
    double angle = 0.0;
    do {
      gap = gap_dist(rng);
      angle = angle_dist(rng);
    } while (!Perceived(room, gap, angle));
    int best_k = -1;
    double discounted_sum = 0.0;  // sum over rollouts of gamma^k (mean-of)
    bool collision_recorded = false;
    bool target_recorded = false;
    for (int r = 0; r < options.rollouts; ++r) {
      world.Start(gap, angle);
      std::vector<Eigen::Vector2d> visited{Eigen::Vector2d(gap, angle)};
      int reached_at = -1;
      for (int k = 1; k <= options.horizon; ++k) {
        const double swept = world.Step(turn_dist(rng), &rng);
        if (world.room().outcome() == dynamics::RoomOutcome::kCollision ||
            swept < options.clearance) {
          if (options.collision_patterns && (!best_of || !collision_recorded)) {
            // A collision is worth 0 whatever the bearing: the angle is drawn at random so V1
            // learns "negative gap -> 0" over the whole angle range.
            // (With a clearance, the swept gap is below it: every state closer than the
            // clearance has failed already, since a cycle's swept gap is at most its start gap.)
            points.emplace_back(swept, Wrap(angle_dist(rng)));
            labels.push_back(0.0);
            collision_recorded = true;
          }
          break;
        }
        const std::vector<dynamics::PerceivedObstacle> seen = world.room().Perceive();
        if (seen.empty()) {
          reached_at = k;
          if (options.target_patterns && (!best_of || !target_recorded)) {
            points.push_back(world.Relative());  // The target state itself: V = +1 (eq. 2).
            labels.push_back(1.0);
            target_recorded = true;
          }
          break;
        }
        visited.emplace_back(seen[0].distance, seen[0].angle);
      }
      ++data.rollouts;
      if (reached_at > 0) {
        ++data.rollouts_reaching_target;
        if (best_k < 0 || reached_at < best_k) best_k = reached_at;
        discounted_sum += std::pow(options.gamma, reached_at);
      }
      if (!best_of) {
        for (size_t i = 0; i < visited.size(); ++i) {
          points.push_back(visited[i]);
          labels.push_back(reached_at > 0 ? std::pow(options.gamma, reached_at - static_cast<int>(i))
                                          : 0.0);
        }
      }
    }
    if (best_of) {
      data.start_columns.push_back(static_cast<int>(points.size()));
      data.best_steps.push_back(best_k > 0 ? best_k : -1);
      starts.emplace_back(gap, angle);
      points.emplace_back(gap, angle);
      labels.push_back(options.labels == "mean-of" ? discounted_sum / options.rollouts
                       : best_k > 0                ? std::pow(options.gamma, best_k)
                                                   : 0.0);
    }
  }
  const size_t base = points.size();
  const size_t total = options.mirror ? 2 * base : base;
  data.points.resize(2, static_cast<Eigen::Index>(total));
  data.labels.resize(static_cast<Eigen::Index>(total));
  for (size_t i = 0; i < base; ++i) {
    data.points.col(static_cast<Eigen::Index>(i)) = points[i];
    data.labels(static_cast<Eigen::Index>(i)) = labels[i];
    if (options.mirror) {
      const auto j = static_cast<Eigen::Index>(base + i);
      data.points(0, j) = points[i].x();
      data.points(1, j) = Wrap(-points[i].y());
      data.labels(j) = labels[i];
    }
  }
  data.fixed_patterns = static_cast<Eigen::Index>(total);
  data.start_points.resize(2, static_cast<Eigen::Index>(starts.size()));
  for (size_t i = 0; i < starts.size(); ++i) {
    data.start_points.col(static_cast<Eigen::Index>(i)) = starts[i];
    data.mirror_columns.push_back(options.mirror ? static_cast<int>(base) + data.start_columns[i]
                                                 : -1);
  }
  return data;
}

bool V1FitOptions::IsValid(std::string* error) const {
  std::ostringstream out;
  if (neurons < 1 || epochs < 1 || rounds < 1 || max_neurons < neurons) {
    out << "neurons, epochs and rounds must be >= 1 and max_neurons >= neurons";
  } else if (!(sigma > 0.0)) {
    out << "sigma is " << sigma << ", expected > 0";
  } else if (refit != "warm" && refit != "fresh") {
    out << "refit is '" << refit << "', expected warm or fresh";
  } else if (refit_epochs < 1 || refit_rounds < 1) {
    out << "refit_epochs and refit_rounds must be >= 1";
  } else {
    return true;
  }
  if (error != nullptr) *error = out.str();
  return false;
}

Box V1InputBox(const dynamics::Room::Options& room) {
  return Box(Eigen::Vector2d(-1.0, -kPi),
             Eigen::Vector2d(std::max(room.near_range, room.view_range) + 0.5, kPi));
}

V1Model FitV1(const dynamics::Room::Options& room, const V1Data& data,
              const V1FitOptions& options) {
  std::string error;
  VFA_THROW_UNLESS(options.IsValid(&error), "FitV1(): invalid options: " << error);
  VFA_THROW_UNLESS(data.points.cols() > 0 && data.points.rows() == 2 &&
                       data.labels.size() == data.points.cols(),
                   "FitV1(): expected 2 x p points with p labels, p >= 1");
  V1Model model;
  model.network = RbfNetwork(2);
  model.network.set_input_scaling(V1InputBox(room));
  NeuronPlacement placement;
  placement.count = std::min<int>(options.neurons, static_cast<int>(data.points.cols()));
  placement.sigma = options.sigma;
  PlaceNeuronsOnPatterns(placement, data.points, data.labels, &model.network);
  model.fit = RunV1Fitter(options, options.epochs, options.rounds, data, &model.network);
  model.label_mean = data.labels.mean();
  return model;
}

V1RelabelRound RelabelV1Greedy(const dynamics::Room::Options& room, const V1DataOptions& options,
                               const RbfNetwork& v1, int round, V1Data* data) {
  std::string error;
  VFA_THROW_UNLESS(options.IsValid(&error), "RelabelV1Greedy(): invalid options: " << error);
  VFA_THROW_UNLESS(room.IsValid(&error), "RelabelV1Greedy(): invalid room: " << error);
  VFA_THROW_UNLESS(data != nullptr && data->start_points.cols() > 0 &&
                       data->start_columns.size() ==
                           static_cast<size_t>(data->start_points.cols()) &&
                       data->fixed_patterns <= data->points.cols(),
                   "RelabelV1Greedy(): data must come from MakeV1Data with best-of or greedy labels");
  VFA_THROW_UNLESS(v1.dim() == 2 && v1.num_neurons() > 0,
                   "RelabelV1Greedy(): V1 must be a non-empty 2-D network");
  const auto start_time = std::chrono::steady_clock::now();
  // The planner's own table: thousands of V1 evaluations per start state.
  const V1Table table(v1, -1.0, std::max(room.near_range, room.view_range) + 2.0 * room.step_length,
                      V1Table::kDistanceStep, dynamics::DegreesToRadians(V1Table::kAngleStepDegrees));
  std::vector<double> turns;
  for (int i = 0; i < options.greedy_candidates; ++i) {
    turns.push_back(-room.max_turn + 2.0 * room.max_turn * i / (options.greedy_candidates - 1));
  }
  SingleObstacleWorld world(room, options.horizon);
  std::seed_seq seq{options.seed, options.seed >> 32, static_cast<std::uint64_t>(round),
                    std::uint64_t{7}};
  std::mt19937_64 rng(seq);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_real_distribution<double> random_turn(-room.max_turn, room.max_turn);
  auto greedy_turn = [&]() {
    double best_turn = 0.0;
    double best = -2.0;
    for (double turn : turns) {
      Eigen::Vector2d next;
      double value = -1.0;  // A collision: below every V1 value.
      if (world.Look(turn, &next) >= options.clearance) {
        value = Perceived(room, next.x(), next.y()) ? table(next.x(), next.y()) : 1.0;
      }
      if (value > best) {
        best = value;
        best_turn = turn;
      }
    }
    return best_turn;
  };
  V1RelabelRound summary;
  std::vector<Eigen::Vector2d> extra_points;
  std::vector<double> extra_labels;
  const auto starts = static_cast<size_t>(data->start_points.cols());
  double label_sum = 0.0;
  for (size_t s = 0; s < starts; ++s) {
    const double gap = data->start_points(0, static_cast<Eigen::Index>(s));
    const double angle = data->start_points(1, static_cast<Eigen::Index>(s));
    int best_k = -1;
    for (int r = 0; r < options.rollouts; ++r) {
      world.Start(gap, angle);
      std::vector<Eigen::Vector2d> visited;
      int reached_at = -1;
      for (int k = 1; k <= options.horizon; ++k) {
        const bool explore = r > 0 && unit(rng) < options.greedy_epsilon;
        const double swept = world.Step(explore ? random_turn(rng) : greedy_turn(), &rng);
        if (world.room().outcome() == dynamics::RoomOutcome::kCollision ||
            swept < options.clearance) {
          break;
        }
        const std::vector<dynamics::PerceivedObstacle> seen = world.room().Perceive();
        if (seen.empty()) {
          reached_at = k;
          break;
        }
        visited.emplace_back(seen[0].distance, seen[0].angle);
      }
      if (reached_at < 0) continue;
      if (best_k < 0 || reached_at < best_k) best_k = reached_at;
      if (options.greedy_trajectory_patterns) {
        for (size_t i = 0; i < visited.size(); ++i) {
          extra_points.push_back(visited[i]);
          extra_labels.push_back(std::pow(options.gamma, reached_at - 1 - static_cast<int>(i)));
        }
      }
    }
    if (best_k > 0) ++summary.reached;
    int& kept = data->best_steps[s];
    const int old_k = kept;
    if (options.keep_best) {
      if (best_k > 0 && (kept < 0 || best_k < kept)) kept = best_k;
    } else {
      kept = best_k;
    }
    if (kept > 0 && (old_k < 0 || kept < old_k)) ++summary.improved;
    const double label = kept > 0 ? std::pow(options.gamma, kept) : 0.0;
    label_sum += label;
    data->labels(data->start_columns[s]) = label;
    if (data->mirror_columns[s] >= 0) data->labels(data->mirror_columns[s]) = label;
  }
  // The patterns: the fixed ones, then this round's trajectory patterns (and their mirrors).
  const Eigen::Index fixed = data->fixed_patterns;
  const auto extra = static_cast<Eigen::Index>(extra_points.size());
  const Eigen::Index total = fixed + (options.mirror ? 2 * extra : extra);
  data->points.conservativeResize(2, total);
  data->labels.conservativeResize(total);
  for (Eigen::Index i = 0; i < extra; ++i) {
    data->points.col(fixed + i) = extra_points[static_cast<size_t>(i)];
    data->labels(fixed + i) = extra_labels[static_cast<size_t>(i)];
    if (options.mirror) {
      data->points(0, fixed + extra + i) = extra_points[static_cast<size_t>(i)].x();
      data->points(1, fixed + extra + i) = Wrap(-extra_points[static_cast<size_t>(i)].y());
      data->labels(fixed + extra + i) = extra_labels[static_cast<size_t>(i)];
    }
  }
  summary.label_mean = label_sum / static_cast<double>(starts);
  summary.patterns = total;
  summary.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  return summary;
}

V1Model TrainV1(const dynamics::Room::Options& room, const V1DataOptions& data_options,
                const V1FitOptions& fit_options, V1Data* data_out,
                std::vector<V1RelabelRound>* rounds) {
  std::string error;
  VFA_THROW_UNLESS(fit_options.IsValid(&error), "TrainV1(): invalid fit options: " << error);
  V1Data data = MakeV1Data(room, data_options);
  V1Model model = FitV1(room, data, fit_options);
  if (rounds != nullptr) rounds->clear();
  const bool greedy = data_options.labels == "greedy";
  const int iterations = greedy || data_options.room_episodes > 0 ? data_options.iterations : 0;
  for (int round = 1; round <= iterations; ++round) {
    V1RelabelRound record;
    if (greedy) record = RelabelV1Greedy(room, data_options, model.network, round, &data);
    if (data_options.room_episodes > 0) {
      if (!greedy) {
        data.points.conservativeResize(2, data.fixed_patterns);
        data.labels.conservativeResize(data.fixed_patterns);
      }
      const V1RoomPatterns added = AddV1RoomPatterns(room, data_options, model.network, round, &data);
      record.room_patterns = added.patterns;
      record.room_success = added.success_rate;
      record.seconds += added.seconds;
      record.patterns = data.points.cols();
    }
    const auto fit_start = std::chrono::steady_clock::now();
    if (fit_options.refit == "fresh") {
      model = FitV1(room, data, fit_options);
    } else {
      // Warm: the current centres, widths and weights are the start; the labels moved a little.
      model.fit = RunV1Fitter(fit_options, fit_options.refit_epochs, fit_options.refit_rounds,
                              data, &model.network);
    }
    record.rmse = model.fit.final_rmse;
    record.neurons = model.network.num_neurons();
    record.seconds +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - fit_start).count();
    if (rounds != nullptr) rounds->push_back(record);
  }
  model.label_mean = data.labels.mean();
  if (data_out != nullptr) *data_out = std::move(data);
  return model;
}

double EvaluateV1Unwrapped(const RbfNetwork& v1, double distance, double angle) {
  const double value =
      0.5 * (v1.Evaluate(Eigen::Vector2d(distance, angle)) +
             v1.Evaluate(Eigen::Vector2d(distance, -angle)));
  return std::clamp(value, 0.0, 1.0);
}

double EvaluateV1(const RbfNetwork& v1, double distance, double angle) {
  return EvaluateV1Unwrapped(v1, distance, Wrap(angle));
}

}  // namespace vfa::experiments::pathplan
