// Stage 3 of the autoland pipeline: the widths along d_h and d_x near the ground
// (height_width_*, distance_width_floor).

#include <stdexcept>

#include <gtest/gtest.h>

#include "autoland/autoland_config.h"
#include "autoland/autoland_value_function.h"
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
  SetHeightWidths(config, &network);
  // sigma * clamp((h + 0.05) / 1, 0.2, 1): 0 km -> 0.2, 0.5 km -> 0.55, 2 and 8 km -> 1.
  const double expected[] = {0.2 * 0.03, 0.55 * 0.03, 0.03, 0.03};
  for (int i = 0; i < 4; ++i) {
    const Eigen::VectorXd sigma = network.sigma(i);
    EXPECT_NEAR(sigma(1), expected[i], 1e-15) << "neuron " << i;
    for (int k : {0, 2, 3, 4}) EXPECT_EQ(sigma(k), 0.03) << "neuron " << i << ", dim " << k;
    EXPECT_EQ(network.center(i), OnPatterns(points, RbfNetwork::Shape::kDiagonal).center(i));
  }
  // The d_x width follows the same profile with its own floor: clamp((h + 0.05) / 1, 0.3, 1).
  RbfNetwork both = OnPatterns(points, RbfNetwork::Shape::kDiagonal);
  config.distance_width_floor = 0.3;
  SetHeightWidths(config, &both);
  const double expected_distance[] = {0.3 * 0.03, 0.55 * 0.03, 0.03, 0.03};
  for (int i = 0; i < 4; ++i) {
    const Eigen::VectorXd sigma = both.sigma(i);
    EXPECT_NEAR(sigma(0), expected_distance[i], 1e-15) << "neuron " << i;
    EXPECT_NEAR(sigma(1), expected[i], 1e-15) << "neuron " << i;
    for (int k : {2, 3, 4}) EXPECT_EQ(sigma(k), 0.03) << "neuron " << i << ", dim " << k;
    EXPECT_EQ(both.center(i), OnPatterns(points, RbfNetwork::Shape::kDiagonal).center(i));
  }
  // The defaults (floor 0.05, scale 1 km, offset 0.05 km): 0 km -> 0.05.
  RbfNetwork defaults = OnPatterns(points, RbfNetwork::Shape::kDiagonal);
  SetHeightWidths(AutolandConfig(), &defaults);
  EXPECT_NEAR(defaults.sigma(0)(1), 0.05 * 0.03, 1e-15);
  EXPECT_NEAR(defaults.sigma(1)(1), 0.55 * 0.03, 1e-15);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(defaults.sigma(i)(0), 0.03);  // distance_width_floor 1
  config.height_width_floor = 1.0;  // off: every width stays sigma
  config.distance_width_floor = 1.0;
  RbfNetwork unchanged = OnPatterns(points, RbfNetwork::Shape::kDiagonal);
  SetHeightWidths(config, &unchanged);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(unchanged.sigma(i)(1), 0.03);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(unchanged.sigma(i)(0), 0.03);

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
  config.height_width_offset = -0.1;
  EXPECT_FALSE(config.IsValid(&error));
  EXPECT_NE(error.find("height_width_offset"), std::string::npos) << error;
}

}  // namespace
}  // namespace vfa::experiments
