// The simulate configs: library defaults survive the paper-unit conversion, nested keys work with
// --set and JSON, and bad values are reported with the key.
#include "simulate/simulate_config.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/config_archive.h"
#include "common/room_config.h"

namespace vfa::experiments {
namespace {

using ::testing::HasSubstr;

void ExpectBoxNear(const Box& a, const Box& b) {
  EXPECT_TRUE(a.lower.isApprox(b.lower, 1e-12)) << a.lower.transpose() << " vs " << b.lower.transpose();
  EXPECT_TRUE(a.upper.isApprox(b.upper, 1e-12)) << a.upper.transpose() << " vs " << b.upper.transpose();
}

TEST(SimulateConfigTest, DefaultsAreTheLibrarysDefaults) {
  const dynamics::AutolandRunOptions library;
  const dynamics::AutolandRunOptions config = SimulateAircraftConfig().ToRunOptions();
  EXPECT_EQ(config.controller, library.controller);
  EXPECT_EQ(config.integrator, library.integrator);
  EXPECT_EQ(config.runs, library.runs);
  const dynamics::AircraftParameters& p = config.dynamics.model.parameters;
  const dynamics::AircraftParameters& q = library.dynamics.model.parameters;
  EXPECT_DOUBLE_EQ(p.max_thrust, q.max_thrust);
  EXPECT_DOUBLE_EQ(p.max_pitch_rate, q.max_pitch_rate);
  EXPECT_EQ(p.mass, q.mass);
  EXPECT_EQ(config.dynamics.model.lift_curve.ToString(), library.dynamics.model.lift_curve.ToString());
  EXPECT_EQ(config.dynamics.cvode.relative_tolerance, library.dynamics.cvode.relative_tolerance);
  ExpectBoxNear(config.task.start_region, library.task.start_region);
  ExpectBoxNear(config.task.target_region, library.task.target_region);
  ExpectBoxNear(config.task.state_box, library.task.state_box);
  EXPECT_DOUBLE_EQ(config.reference.touchdown_speed, library.reference.touchdown_speed);
  EXPECT_DOUBLE_EQ(config.reference.max_alpha, library.reference.max_alpha);
  EXPECT_DOUBLE_EQ(config.reference.flare_time_constant, library.reference.flare_time_constant);
  const dynamics::Room::Options room = SimulateRoomConfig().room.ToOptions(true);
  const dynamics::Room::Options room_library;
  EXPECT_DOUBLE_EQ(room.max_turn, room_library.max_turn);
  EXPECT_DOUBLE_EQ(room.view_half_angle, room_library.view_half_angle);
  EXPECT_EQ(room.num_obstacles, room_library.num_obstacles);
  EXPECT_EQ(room.view_range, room_library.view_range);
}

TEST(SimulateConfigTest, NestedKeysWorkWithSetAndJson) {
  SimulateAircraftConfig config;
  ResolveConfig("", {"aircraft.integrator=cvode", "aircraft.max_thrust_kn=900",
                     "reference.flare_time_constant=10", "task.max_steps=500"},
                &config);
  const dynamics::AutolandRunOptions options = config.ToRunOptions();
  EXPECT_EQ(options.integrator, "cvode");
  EXPECT_EQ(options.dynamics.integrator, dynamics::AircraftIntegrator::kCvode);
  EXPECT_DOUBLE_EQ(options.dynamics.model.parameters.max_thrust, 900e3);
  EXPECT_EQ(options.reference.flare_time_constant, 10.0);
  EXPECT_EQ(options.task.max_steps, 500);
  // JSON round trip through the same field list.
  const nlohmann::json json = ConfigToJson(config);
  EXPECT_EQ(json.at("aircraft.max_thrust_kn"), 900.0);
  SimulateAircraftConfig read;
  JsonReader reader(json, "test");
  read.Serialize(&reader);
  reader.CheckNoUnknownKeys();
  EXPECT_EQ(ConfigToJson(read), json);
  SimulateRoomConfig room;
  ResolveConfig("", {"room.view_range=3", "policy=potential-field"}, &room);
  EXPECT_EQ(room.room.ToOptions(false).view_range, 3.0);
  EXPECT_EQ(room.MakePolicy()->name(), "potential-field");
}

TEST(SimulateConfigTest, BadValuesNameTheKey) {
  SimulateAircraftConfig config;
  EXPECT_THAT([&] { ResolveConfig("", {"aircraft.no_such=1"}, &config); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("aircraft.no_such")));
  std::string error;
  config.aircraft.lift_curve = "0:1,oops";
  EXPECT_FALSE(config.IsValid(&error));
  EXPECT_THAT(error, HasSubstr("LiftCurve::FromString()"));
  config = SimulateAircraftConfig();
  config.task.state_box = "0:40,0:12";
  EXPECT_FALSE(config.IsValid(&error));
  EXPECT_THAT(error, HasSubstr("expected 5"));
  config = SimulateAircraftConfig();
  config.aircraft.cvode_method = "rk45";
  EXPECT_FALSE(config.IsValid(&error));
  EXPECT_THAT(error, HasSubstr("aircraft.cvode_method is 'rk45'"));
  config = SimulateAircraftConfig();
  config.reference.num_pitch_candidates = 1;
  EXPECT_FALSE(config.IsValid(&error));
  EXPECT_THAT(error, HasSubstr("reference"));
  SimulateRoomConfig room;
  room.obstacles = "some";
  EXPECT_FALSE(room.IsValid(&error));
  EXPECT_THAT(error, HasSubstr("obstacles is 'some'"));
  room = SimulateRoomConfig();
  room.policy = "greedy";
  EXPECT_FALSE(room.IsValid(&error));
  EXPECT_THAT(error, HasSubstr("unknown policy 'greedy'"));
  room = SimulateRoomConfig();
  room.traces = -1;
  EXPECT_FALSE(room.IsValid(&error));
  EXPECT_THAT(error, HasSubstr("traces is -1, expected >= 0"));
}

TEST(SimulateConfigTest, RoomTrialKeysNameTheFirstBadKey) {
  std::string error;
  EXPECT_TRUE(RoomTrialKeysAreValid("both", 1, 1, 0, &error)) << error;
  EXPECT_FALSE(RoomTrialKeysAreValid("some", 1, 1, 0, &error));
  EXPECT_THAT(error, HasSubstr("obstacles is 'some'"));
  EXPECT_FALSE(RoomTrialKeysAreValid("static", 0, 1, 0, &error));
  EXPECT_THAT(error, HasSubstr("trials is 0, expected >= 1"));
  EXPECT_FALSE(RoomTrialKeysAreValid("dynamic", 5, 0, 0, &error));
  EXPECT_THAT(error, HasSubstr("threads is 0, expected >= 1"));
  EXPECT_FALSE(RoomTrialKeysAreValid("dynamic", 5, 2, -3, &error));
  EXPECT_THAT(error, HasSubstr("traces is -3, expected >= 0"));
  EXPECT_FALSE(RoomTrialKeysAreValid("dynamic", 5, 2, -3, nullptr));
}

}  // namespace
}  // namespace vfa::experiments
