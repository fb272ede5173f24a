// LocalRbfNetwork: the truncated network equals the whole one inside its region (to the dropped
// Gaussian terms' bound), keeps far fewer neurons, keeps the thresholds exactly; and
// ProjectedValue::set_local gives the same action values as the whole network.

#include "vfa/local_rbf_network.h"

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "vfa/projected_value.h"
#include "vfa/random.h"

namespace vfa {
namespace {

RbfNetwork NarrowNetwork(RbfNetwork::Shape shape, int neurons, std::uint64_t seed) {
  Rng rng(seed);
  RbfNetwork net(3, shape);
  // Inputs in [0, 10]^3 scaled to [0, 1]^3.
  net.set_input_scaling(Box(Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(10.0)));
  for (int i = 0; i < neurons; ++i) {
    Eigen::VectorXd mu(3), sigma(net.sigma_size());
    for (int k = 0; k < 3; ++k) mu(k) = Uniform01(&rng);
    for (int k = 0; k < sigma.size(); ++k) sigma(k) = Uniform(0.01, 0.03, &rng);
    net.AddNeuron(mu, sigma, Uniform(-1.0, 1.0, &rng), Uniform(-0.01, 0.01, &rng));
  }
  return net;
}

TEST(LocalRbfNetworkTest, EqualsTheWholeNetworkInsideTheRegion) {
  for (const auto shape : {RbfNetwork::Shape::kIsotropic, RbfNetwork::Shape::kDiagonal}) {
    const RbfNetwork net = NarrowNetwork(shape, 3000, 3);
    const Box region(Eigen::Vector3d(4.0, 4.5, 5.0), Eigen::Vector3d(5.0, 5.0, 6.0));
    const RbfNetwork local = LocalRbfNetwork(net, region);
    EXPECT_LT(local.num_neurons(), net.num_neurons() / 4);
    EXPECT_GT(local.num_neurons(), 1);
    Rng rng(9);
    double worst = 0.0;
    for (int j = 0; j < 300; ++j) {
      Eigen::VectorXd z(3);
      for (int k = 0; k < 3; ++k) z(k) = Uniform(region.lower(k), region.upper(k), &rng);
      worst = std::max(worst, std::abs(local.Evaluate(z) - net.Evaluate(z)));
      EXPECT_LT((local.Gradient(z) - net.Gradient(z)).cwiseAbs().maxCoeff(), 1e-9);
    }
    // Dropped terms are below |w| exp(-32) each: 3000 x 1.3e-14 at most.
    EXPECT_LT(worst, 3000 * 1.3e-14 + 1e-12);
  }
}

TEST(LocalRbfNetworkTest, KeepsTheThresholdsOfDroppedNeurons) {
  RbfNetwork net(1);
  net.AddNeuron(Eigen::VectorXd::Constant(1, 0.1), Eigen::VectorXd::Constant(1, 0.01), 1.0, 0.25);
  net.AddNeuron(Eigen::VectorXd::Constant(1, 0.9), Eigen::VectorXd::Constant(1, 0.01), 2.0, 0.5);
  const Box region(Eigen::VectorXd::Constant(1, 0.05), Eigen::VectorXd::Constant(1, 0.15));
  const RbfNetwork local = LocalRbfNetwork(net, region);
  // The far neuron is dropped, its threshold kept on a zero-weight neuron.
  EXPECT_EQ(local.num_neurons(), 2);
  EXPECT_EQ(local.weight(1), 0.0);
  EXPECT_EQ(local.threshold(1), 0.5);
  const Eigen::VectorXd z = Eigen::VectorXd::Constant(1, 0.12);
  EXPECT_NEAR(local.Evaluate(z), std::exp(-0.02 * 0.02 / (2 * 1e-4)) - 0.75, 1e-14);
  EXPECT_NEAR(local.Evaluate(z), net.Evaluate(z), 1e-15);
  EXPECT_THROW(LocalRbfNetwork(net, Box(Eigen::Vector2d::Zero(), Eigen::Vector2d::Ones())),
               std::invalid_argument);
  EXPECT_THROW(LocalRbfNetwork(net, region, 0.0), std::invalid_argument);
}

// Exactly equal: the same neurons in the same order, the same scaling and thresholds.
void ExpectSameNetwork(const RbfNetwork& a, const RbfNetwork& b) {
  ASSERT_EQ(a.num_neurons(), b.num_neurons());
  ASSERT_EQ(a.shape(), b.shape());
  EXPECT_TRUE((a.input_offset().array() == b.input_offset().array()).all());
  EXPECT_TRUE((a.input_scale().array() == b.input_scale().array()).all());
  EXPECT_TRUE((a.parameters().array() == b.parameters().array()).all());
  EXPECT_EQ(a.threshold_sum(), b.threshold_sum());
}

TEST(LocalRbfNetworkTest, TheIndexGivesExactlyTheScansNetwork) {
  for (const auto shape : {RbfNetwork::Shape::kIsotropic, RbfNetwork::Shape::kDiagonal}) {
    for (const bool thresholds : {true, false}) {
      RbfNetwork net = NarrowNetwork(shape, 3000, 5);
      if (!thresholds) {
        // All thresholds zero, as value iteration's networks: the index skips their sum.
        Eigen::VectorXd p = net.parameters();
        for (int i = 0; i < net.num_neurons(); ++i) p((i + 1) * net.parameters_per_neuron() - 1) = 0;
        net.set_parameters(p);
      }
      // A negative scale along one axis swaps the region's bounds in feature space.
      net.set_input_scaling(Eigen::Vector3d(0.0, 10.0, 0.0), Eigen::Vector3d(0.1, -0.1, 0.1));
      // Twenty neurons on one centre: a node whose centres cannot be split.
      for (int i = 0; i < 20; ++i) {
        net.AddNeuron(Eigen::Vector3d::Constant(0.5), Eigen::VectorXd::Constant(net.sigma_size(), 0.02),
                      1.0, thresholds ? 0.001 * i : 0.0);
      }
      const LocalRbfIndex index(std::make_shared<const RbfNetwork>(net));
      Rng rng(11);
      int kept_some = 0, kept_none = 0;
      for (int r = 0; r < 200; ++r) {
        Eigen::Vector3d centre, half;
        for (int k = 0; k < 3; ++k) {
          centre(k) = Uniform(-8.0, 18.0, &rng);
          half(k) = r % 10 == 0 ? 0.0 : std::pow(10.0, Uniform(-2.0, 0.7, &rng));
        }
        const Box region(centre - half, centre + half);
        const RbfNetwork scan = LocalRbfNetwork(net, region);
        ExpectSameNetwork(index.Local(region), scan);
        (scan.num_neurons() > 1 ? kept_some : kept_none) += 1;
      }
      // The regions ranged from empty to covering most of the network.
      EXPECT_GT(kept_some, 20);
      EXPECT_GT(kept_none, 20);
      ExpectSameNetwork(index.Local(Box(Eigen::Vector3d::Constant(-100), Eigen::Vector3d::Constant(100))), net);
    }
  }
}

TEST(LocalRbfNetworkTest, TheIndexRefusesBadInputByName) {
  EXPECT_THROW(LocalRbfIndex(nullptr), std::invalid_argument);
  const auto net = std::make_shared<const RbfNetwork>(NarrowNetwork(RbfNetwork::Shape::kIsotropic, 10, 1));
  EXPECT_THROW(LocalRbfIndex(net, 0.0), std::invalid_argument);
  EXPECT_THROW(LocalRbfIndex(net, std::nan("")), std::invalid_argument);
  const LocalRbfIndex index(net);
  try {
    index.Local(Box(Eigen::Vector2d::Zero(), Eigen::Vector2d::Ones()));
    ADD_FAILURE() << "a 2-D region of a 3-D network was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("LocalRbfIndex::Local(): region has 2 dimensions"),
              std::string::npos) << e.what();
  }
  // An empty network gives an empty local network with its scaling.
  const LocalRbfIndex empty(std::make_shared<const RbfNetwork>(3));
  EXPECT_EQ(empty.Local(Box(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones())).num_neurons(), 0);
}

// x+ = x + (a, a, a) / 10: successors of one state lie on a short segment.
class Drift final : public Dynamics {
 public:
  Drift() : Dynamics(3, 1, 1.0, Box(Eigen::VectorXd::Constant(1, -1.0), Eigen::VectorXd::Ones(1))) {}
  std::unique_ptr<Dynamics> Clone() const override { return std::make_unique<Drift>(); }

 private:
  void DoStep(CRef z, CRef a, Eigen::VectorXd* next) const override {
    *next = z + Eigen::Vector3d::Constant(0.1 * a(0));
  }
};

TEST(LocalRbfNetworkTest, ProjectedValueWithALocalNetworkGivesTheSameActionValues) {
  const RbfNetwork net = NarrowNetwork(RbfNetwork::Shape::kIsotropic, 3000, 4);
  const Drift drift;
  const Eigen::VectorXd z = Eigen::Vector3d(5.0, 5.0, 5.0);
  ProjectedValue q(drift, net, z);
  Eigen::MatrixXd actions(1, 41);
  for (int j = 0; j < 41; ++j) actions(0, j) = -1.0 + j * 0.05;
  Eigen::VectorXd whole, with_local;
  q.Values(actions, &whole);
  // A region that holds only half the successors: the other half must use the whole network.
  const Box region(Eigen::Vector3d::Constant(4.9), Eigen::Vector3d::Constant(5.0));
  const RbfNetwork local = LocalRbfNetwork(net, region);
  q.set_local(&local, region);
  q.Values(actions, &with_local);
  EXPECT_LT((whole - with_local).cwiseAbs().maxCoeff(), 1e-12);
  double value = 0.0, value_local = 0.0;
  Eigen::VectorXd gradient, gradient_local;
  q.set_local(nullptr, Box());
  ASSERT_TRUE(q.ValueAndGradient(Eigen::VectorXd::Constant(1, -0.5), &value, &gradient));
  q.set_local(&local, region);
  ASSERT_TRUE(q.ValueAndGradient(Eigen::VectorXd::Constant(1, -0.5), &value_local, &gradient_local));
  EXPECT_NEAR(value, value_local, 1e-12);
  EXPECT_NEAR(gradient(0), gradient_local(0), 1e-9);
  EXPECT_THROW(q.set_local(&local, Box(Eigen::Vector2d::Zero(), Eigen::Vector2d::Ones())),
               std::invalid_argument);
}

TEST(LocalRbfNetworkTest, SuccessorRegionHoldsEverySuccessorOfAMonotoneModel) {
  const Drift drift;
  const Eigen::VectorXd z = Eigen::Vector3d(5.0, 5.0, 5.0);
  Box region;
  ASSERT_TRUE(SuccessorRegion(drift, z, &region));
  // Successors z + a/10 for a in [-1, 1]: the corners span [4.9, 5.1], widened by 0.2 per side.
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(region.lower(k), 4.7, 1e-12);
    EXPECT_NEAR(region.upper(k), 5.3, 1e-12);
  }
  Eigen::VectorXd next(3);
  for (int j = 0; j <= 40; ++j) {
    drift.Step(z, Eigen::VectorXd::Constant(1, -1.0 + j * 0.05), &next);
    EXPECT_TRUE(region.Contains(next));
  }
  EXPECT_THROW(SuccessorRegion(drift, z, nullptr), std::invalid_argument);
}

}  // namespace
}  // namespace vfa
