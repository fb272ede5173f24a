// Stage 3 of the autoland pipeline: the widths along d_h, d_x and V_h near the ground
// (height_width_*, distance_width_floor, sink_width_floor), and the correction beyond the target
// region's far d_x edge (edge_neurons).

#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "autoland/autoland_config.h"
#include "autoland/autoland_value_function.h"
#include "vfa/dynamics/autoland.h"
#include "vfa/structure_adaptation.h"

namespace vfa::experiments {
namespace {

// Patterns at heights 0, 0.5, 2 and 8 km (the other components spread so the box is not flat).
Eigen::MatrixXd Patterns() {
  Eigen::MatrixXd points(5, 4);
  points << 1000.0, 5000.0, 15000.0, 30000.0,  //
      0.0, 500.0, 2000.0, 8000.0,              //
      0.1, 0.0, -0.1, 0.05,                    //
      70.0, 120.0, 180.0, 220.0,               //
      -3.0, -20.0, -40.0, 10.0;
  return points;
}

RbfNetwork OnPatterns(const Eigen::MatrixXd& points, RbfNetwork::Shape shape) {
  RbfNetwork network(5, shape);
  network.set_input_scaling(Box(points.rowwise().minCoeff(), points.rowwise().maxCoeff()));
  NeuronPlacement placement;
  placement.count = static_cast<int>(points.cols());
  placement.sigma = 0.03;
  PlaceNeuronsOnPatterns(placement, points, Eigen::VectorXd::Zero(points.cols()), &network);
  return network;
}

TEST(HeightWidthsTest, NarrowTheHeightWidthNearTheGroundOnly) {
  const Eigen::MatrixXd points = Patterns();
  RbfNetwork network = OnPatterns(points, RbfNetwork::Shape::kDiagonal);
  AutolandConfig config;
  config.height_width_floor = 0.2;  // binding at the ground (the default 0.05 is not)
  config.sink_width_floor = 1.0;    // only d_h's width varies here
  SetHeightWidths(config, &network);
  // sigma * clamp((h + 0.05) / 1, 0.2, 1): 0 km -> 0.2, 0.5 km -> 0.55, 2 and 8 km -> 1.
  const double expected[] = {0.2 * 0.03, 0.55 * 0.03, 0.03, 0.03};
  for (int i = 0; i < 4; ++i) {
    const Eigen::VectorXd sigma = network.sigma(i);
    EXPECT_NEAR(sigma(1), expected[i], 1e-15) << "neuron " << i;
    for (int k : {0, 2, 3, 4}) EXPECT_EQ(sigma(k), 0.03) << "neuron " << i << ", dim " << k;
    EXPECT_EQ(network.center(i), OnPatterns(points, RbfNetwork::Shape::kDiagonal).center(i));
  }
  // The d_x and V_h widths follow the same profile, each with its own floor:
  // clamp((h + 0.05) / 1, 0.3, 1) for d_x and clamp((h + 0.05) / 1, 0.6, 1) for V_h.
  RbfNetwork both = OnPatterns(points, RbfNetwork::Shape::kDiagonal);
  config.distance_width_floor = 0.3;
  config.sink_width_floor = 0.6;
  SetHeightWidths(config, &both);
  const double expected_distance[] = {0.3 * 0.03, 0.55 * 0.03, 0.03, 0.03};
  const double expected_sink[] = {0.6 * 0.03, 0.6 * 0.03, 0.03, 0.03};
  for (int i = 0; i < 4; ++i) {
    const Eigen::VectorXd sigma = both.sigma(i);
    EXPECT_NEAR(sigma(0), expected_distance[i], 1e-15) << "neuron " << i;
    EXPECT_NEAR(sigma(1), expected[i], 1e-15) << "neuron " << i;
    EXPECT_NEAR(sigma(4), expected_sink[i], 1e-15) << "neuron " << i;
    for (int k : {2, 3}) EXPECT_EQ(sigma(k), 0.03) << "neuron " << i << ", dim " << k;
    EXPECT_EQ(both.center(i), OnPatterns(points, RbfNetwork::Shape::kDiagonal).center(i));
  }
  // The defaults (floor 0.05, scale 1 km, offset 0.05 km): 0 km -> 0.05 along d_h.
  RbfNetwork defaults = OnPatterns(points, RbfNetwork::Shape::kDiagonal);
  SetHeightWidths(AutolandConfig(), &defaults);
  EXPECT_NEAR(defaults.sigma(0)(1), 0.05 * 0.03, 1e-15);
  EXPECT_NEAR(defaults.sigma(1)(1), 0.55 * 0.03, 1e-15);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(defaults.sigma(i)(0), 0.03);  // distance_width_floor 1
  // sink_width_floor 0.3: 0 km -> 0.3, 0.5 km -> 0.55, 2 and 8 km -> 1.
  const double expected_default_sink[] = {0.3 * 0.03, 0.55 * 0.03, 0.03, 0.03};
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(defaults.sigma(i)(4), expected_default_sink[i], 1e-15);
  config.height_width_floor = 1.0;  // off: every width stays sigma
  config.distance_width_floor = 1.0;
  config.sink_width_floor = 1.0;
  RbfNetwork unchanged = OnPatterns(points, RbfNetwork::Shape::kDiagonal);
  SetHeightWidths(config, &unchanged);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(unchanged.sigma(i)(1), 0.03);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(unchanged.sigma(i)(0), 0.03);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(unchanged.sigma(i)(4), 0.03);

  RbfNetwork isotropic = OnPatterns(points, RbfNetwork::Shape::kIsotropic);
  EXPECT_THROW(SetHeightWidths(config, &isotropic), std::invalid_argument);
  EXPECT_THROW(SetHeightWidths(config, nullptr), std::invalid_argument);
}

TEST(HeightWidthsTest, BadKeysAreRejectedNamingThem) {
  std::string error;
  AutolandConfig config;
  EXPECT_TRUE(config.IsValid(&error)) << error;
  config.height_width_floor = 0.0;
  EXPECT_FALSE(config.IsValid(&error));
  EXPECT_NE(error.find("height_width_floor"), std::string::npos) << error;
  config = AutolandConfig();
  config.height_width_scale = -1.0;
  EXPECT_FALSE(config.IsValid(&error));
  EXPECT_NE(error.find("height_width_scale"), std::string::npos) << error;
  config = AutolandConfig();
  config.distance_width_floor = 1.5;
  EXPECT_FALSE(config.IsValid(&error));
  EXPECT_NE(error.find("distance_width_floor"), std::string::npos) << error;
  config = AutolandConfig();
  config.sink_width_floor = 0.0;
  EXPECT_FALSE(config.IsValid(&error));
  EXPECT_NE(error.find("sink_width_floor is 0, expected in (0, 1]"), std::string::npos) << error;
  config = AutolandConfig();
  config.height_width_offset = -0.1;
  EXPECT_FALSE(config.IsValid(&error));
  EXPECT_NE(error.find("height_width_offset"), std::string::npos) << error;
}

TEST(EdgeCorrectionTest, CancelsVAtTouchdownsMirroredBeyondTheFarEdge) {
  // Touchdowns (level 0) at d_x 1.0 km (near half of [0, 3] km: not mirrored) and 2.6 km (far
  // half: mirrored to 3.4 km), and a flying pattern over the far half (level 4: not mirrored).
  Eigen::MatrixXd points(5, 3);
  points << 1000.0, 2600.0, 2800.0,  //
      -1.0, -0.5, 30.0,              //
      0.2, 0.25, 0.2,                //
      75.0, 72.0, 78.0,              //
      -3.0, -4.0, -5.0;
  const std::vector<int> levels = {0, 0, 4};
  const dynamics::AutolandTask task;
  AutolandConfig config;
  config.sigma = 0.3;  // wide enough that V at 3.4 km is far from 0 before the correction
  config.edge_neurons = 10;
  RbfNetwork network(5, RbfNetwork::Shape::kDiagonal);
  network.set_input_scaling(Box(points.rowwise().minCoeff(), points.rowwise().maxCoeff()));
  NeuronPlacement placement;
  placement.count = 3;
  placement.sigma = config.sigma;
  PlaceNeuronsOnPatterns(placement, points, Eigen::VectorXd::Ones(3), &network);
  SetHeightWidths(config, &network);
  const RbfNetwork original = network;
  Eigen::VectorXd mirrored = points.col(1);
  mirrored(0) = 3400.0;
  const double before = original.Evaluate(mirrored);
  ASSERT_GT(before, 0.1);

  nlohmann::json info;
  AddEdgeCorrection(config, task, points, levels, &network, &info);
  ASSERT_EQ(network.num_neurons(), 4);
  EXPECT_EQ(info["neurons"], 1);
  EXPECT_NEAR(info["mean_value_before"].get<double>(), before, 1e-12);
  // One correction neuron on the mirrored touchdown, shaped like a pattern neuron there (the
  // same height widths), weighted so that V there is 0: its own density there is 1.
  EXPECT_LT((network.center(3) - network.ToFeatureSpace(mirrored)).norm(), 1e-12);
  EXPECT_EQ(network.sigma(3), network.sigma(1));
  EXPECT_NEAR(network.weight(3), -before, 1e-12);
  EXPECT_NEAR(network.Evaluate(mirrored), 0.0, 1e-12);
  EXPECT_NEAR(info["mean_value_after"].get<double>(), 0.0, 1e-12);
  // Inside the region V falls too, less the further the touchdown is from the edge.
  EXPECT_LT(network.Evaluate(points.col(1)), original.Evaluate(points.col(1)));
  EXPECT_GT(network.Evaluate(points.col(0)) / original.Evaluate(points.col(0)),
            network.Evaluate(points.col(1)) / original.Evaluate(points.col(1)));

  RbfNetwork unchanged = original;  // edge_neurons = 0: nothing added, no report
  nlohmann::json none;
  config.edge_neurons = 0;
  AddEdgeCorrection(config, task, points, levels, &unchanged, &none);
  EXPECT_EQ(unchanged.num_neurons(), 3);
  EXPECT_TRUE(none.is_null());
  EXPECT_THROW(AddEdgeCorrection(config, task, points, {0, 0}, &unchanged, &none),
               std::invalid_argument);
  config.edge_neurons = 10;  // no touchdown in the far half: nothing added, counted as 0
  AddEdgeCorrection(config, task, points, {0, 4, 4}, &unchanged, &none);
  EXPECT_EQ(unchanged.num_neurons(), 3);
  EXPECT_EQ(none["neurons"], 0);
}

TEST(EdgeCorrectionTest, NeedsTheUntrainedSum) {
  std::string error;
  AutolandConfig config;
  config.edge_neurons = 100;
  EXPECT_TRUE(config.IsValid(&error)) << error;
  config.value_average = "normalized";
  EXPECT_FALSE(config.IsValid(&error));
  EXPECT_NE(error.find("edge_neurons"), std::string::npos) << error;
  config = AutolandConfig();
  config.edge_neurons = -1;
  EXPECT_FALSE(config.IsValid(&error));
  EXPECT_NE(error.find("edge_neurons"), std::string::npos) << error;
}

}  // namespace
}  // namespace vfa::experiments
