// The vfa::Dynamics conformance suite (tests/testing/conformance/dynamics_conformance.h) for the
// aircraft with both integrators. The room is not a vfa::Dynamics (it is an episode simulator
// with obstacle state and a random generator), so it has its own tests (room_test.cc).
#include "testing/conformance/dynamics_conformance.h"

#include <random>

#include "vfa/dynamics/aircraft_dynamics.h"
#include "vfa/dynamics/autoland.h"

namespace vfa::testing {
namespace {

using dynamics::AircraftDynamics;
using dynamics::AircraftIntegrator;

// Where the aircraft is flown: table 1 starts, an approach, a flare near the ground, a slow climb,
// and uniform states in the task's state box (seeded).
std::vector<Eigen::VectorXd> AircraftSampleStates() {
  std::vector<Eigen::VectorXd> states;
  auto paper = [&](double dx_km, double dh_km, double alpha_deg, double vx_kmh, double vh_kmh) {
    Eigen::VectorXd z(5);
    z << dx_km, dh_km, alpha_deg, vx_kmh, vh_kmh;
    states.push_back(dynamics::AircraftStateFromPaperUnits(z));
  };
  paper(25.0, 7.0, 0.0, 650.0, -50.0);    // middle of the table 1 start region
  paper(30.0, 8.0, 10.0, 800.0, 100.0);   // its upper corner
  paper(8.0, 1.5, 5.0, 400.0, -140.0);    // on the glide path
  paper(3.0, 0.05, 13.0, 270.0, -20.0);   // flare
  paper(15.0, 3.0, -20.0, 300.0, 200.0);  // pitched down while climbing
  const dynamics::AutolandTask task;
  const Box& box = task.options().state_box;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int k = 0; k < 3; ++k) {
    Eigen::VectorXd z(5);
    for (int i = 0; i < 5; ++i) {
      const double low = i == dynamics::kDh ? 0.0 : box.lower[i];
      z[i] = low + (box.upper[i] - low) * unit(rng);
    }
    states.push_back(z);
  }
  return states;
}

DynamicsConformanceCase AircraftCase(AircraftIntegrator integrator) {
  DynamicsConformanceCase c;
  c.name = "aircraft_" + dynamics::ToString(integrator);
  c.make = [integrator] {
    AircraftDynamics::Options options;
    options.integrator = integrator;
    return std::unique_ptr<Dynamics>(std::make_unique<AircraftDynamics>(options));
  };
  c.states = AircraftSampleStates();
  // Typical magnitudes: 1 km, 1 km, 1 rad, 100 m/s, 100 m/s.
  c.state_scale = (Eigen::VectorXd(5) << 1e3, 1e3, 1.0, 100.0, 100.0).finished();
  // Euler's inverse is a Newton solve to 1e-14; CVODE's is a backward integration at rtol 1e-12
  // (worst round trip seen 5e-10, aircraft_dynamics_test): the 1e-9 for both.
  c.round_trip_tolerance = 1e-9;
  // The default Jacobian hook differences with 1e-6 of each bound's width, ours with 1e-4:
  // truncation error O(h^2) of a smooth step, plus CVODE's solution noise (rtol 1e-12 of 1e4 m
  // over a 1 N thrust step) for cvode. 1e-4 relative to each column's size covers both.
  c.jacobian_difference_step = 1e-4;
  c.jacobian_tolerance = 1e-4;
  return c;
}

INSTANTIATE_TEST_SUITE_P(Aircraft, DynamicsConformanceTest,
                         ::testing::Values(AircraftCase(AircraftIntegrator::kEuler),
                                           AircraftCase(AircraftIntegrator::kCvode)),
                         DynamicsConformanceCaseName);

}  // namespace
}  // namespace vfa::testing
