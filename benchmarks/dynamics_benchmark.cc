// Costs of the dynamics: aircraft step and inverse with each integrator, room step, perception.
#include <chrono>
#include <random>

#include <benchmark/benchmark.h>

#include "vfa/dynamics/aircraft_dynamics.h"
#include "vfa/dynamics/room.h"

namespace {

using vfa::dynamics::AircraftDynamics;
using vfa::dynamics::AircraftIntegrator;

AircraftDynamics MakeAircraft(AircraftIntegrator integrator) {
  AircraftDynamics::Options options;
  options.integrator = integrator;
  return AircraftDynamics(options);
}

// A typical approach state and action (SI): 25 km out, 7 km up, 180 m/s, sinking 20 m/s.
Eigen::VectorXd State() { return (Eigen::VectorXd(5) << 25000.0, 7000.0, 0.05, 180.0, -20.0).finished(); }
Eigen::VectorXd Action() { return (Eigen::VectorXd(2) << 400000.0, 0.01).finished(); }

void AircraftStep(benchmark::State& state, AircraftIntegrator integrator) {
  const AircraftDynamics model = MakeAircraft(integrator);
  const Eigen::VectorXd z = State();
  const Eigen::VectorXd a = Action();
  Eigen::VectorXd next(5);
  for (auto _ : state) {
    model.Step(z, a, &next);
    benchmark::DoNotOptimize(next.data());
  }
  state.SetItemsProcessed(state.iterations());
}

void AircraftStepBack(benchmark::State& state, AircraftIntegrator integrator) {
  const AircraftDynamics model = MakeAircraft(integrator);
  Eigen::VectorXd next(5);
  model.Step(State(), Action(), &next);
  const Eigen::VectorXd a = Action();
  Eigen::VectorXd back(5);
  for (auto _ : state) {
    const vfa::StepBackResult result = model.StepBack(next, a, &back);
    benchmark::DoNotOptimize(result.ok);
    benchmark::DoNotOptimize(back.data());
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_AircraftDynamics_EulerStep(benchmark::State& state) { AircraftStep(state, AircraftIntegrator::kEuler); }
void BM_AircraftDynamics_CvodeStep(benchmark::State& state) { AircraftStep(state, AircraftIntegrator::kCvode); }
void BM_AircraftDynamics_EulerStepBack(benchmark::State& state) { AircraftStepBack(state, AircraftIntegrator::kEuler); }
void BM_AircraftDynamics_CvodeStepBack(benchmark::State& state) { AircraftStepBack(state, AircraftIntegrator::kCvode); }
BENCHMARK(BM_AircraftDynamics_EulerStep);
BENCHMARK(BM_AircraftDynamics_CvodeStep);
BENCHMARK(BM_AircraftDynamics_EulerStepBack);
BENCHMARK(BM_AircraftDynamics_CvodeStepBack);

// Only Room::Step is timed (manual time): an episode in the paper's room ends after about 4
// cycles (mostly collisions), and the Reset that follows (placing 250 obstacles and a free start
// and goal) would otherwise dominate the figure.
void BM_Room_Step(benchmark::State& state) {
  vfa::dynamics::Room::Options options;
  options.num_obstacles = static_cast<int>(state.range(0));
  options.moving_obstacles = state.range(1) != 0;
  vfa::dynamics::Room room(options);
  std::mt19937_64 rng(1);
  room.Reset(&rng);
  for (auto _ : state) {
    if (room.outcome() != vfa::dynamics::RoomOutcome::kRunning) room.Reset(&rng);
    const auto start = std::chrono::steady_clock::now();
    const vfa::dynamics::RoomOutcome outcome = room.Step(0.1, &rng);
    benchmark::DoNotOptimize(outcome);
    const auto end = std::chrono::steady_clock::now();
    state.SetIterationTime(std::chrono::duration<double>(end - start).count());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Room_Step)->ArgNames({"obstacles", "moving"})->Args({250, 1})->Args({250, 0})->UseManualTime();

void BM_Room_Perceive(benchmark::State& state) {
  vfa::dynamics::Room::Options options;
  options.num_obstacles = static_cast<int>(state.range(0));
  vfa::dynamics::Room room(options);
  std::mt19937_64 rng(1);
  room.Reset(&rng);
  for (auto _ : state) {
    const std::vector<vfa::dynamics::PerceivedObstacle> perceived = room.Perceive();
    benchmark::DoNotOptimize(perceived.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Room_Perceive)->ArgNames({"obstacles"})->Arg(250);

}  // namespace
