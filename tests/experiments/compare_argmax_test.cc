// vfa compare-argmax on a constructed aircraft problem whose argmax is known: V is one Gaussian
// centred on the successor P+(z0, a*) of an interior action a*, so q(a) = V(P+(z0, a)) peaks at
// a* with value 1.

#include "compare_argmax/compare_argmax.h"

#include <filesystem>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/config_archive.h"
#include "common/output.h"
#include "common/patterns_csv.h"
#include "vfa/atomic_file.h"
#include "vfa/dynamics/aircraft_dynamics.h"
#include "vfa/dynamics/aircraft_model.h"

namespace vfa::experiments {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

struct ArgmaxSetup {
  dynamics::AircraftDynamics model;  // Euler, default aircraft
  RbfNetwork value{5};
  std::vector<DecisionState> states;
};

Eigen::VectorXd ApproachState() {
  Eigen::VectorXd z(5);
  z << 25000, 7000, 0.05, 180, -20;  // m, m, rad, m/s, m/s
  return z;
}

ArgmaxSetup MakeSetup() {
  ArgmaxSetup s;
  const Box& bounds = s.model.action_bounds();
  const Eigen::VectorXd z0 = ApproachState();
  // a* off every grid used below (fractions 0.37 and 0.61 of the bounds).
  const Eigen::VectorXd a_star =
      bounds.lower.array() + Eigen::Array2d(0.37, 0.61) * (bounds.upper - bounds.lower).array();
  Eigen::VectorXd peak;
  s.model.Step(z0, a_star, &peak);
  // Scale the feature space to the successors of a 5 x 5 action grid, so V varies over the
  // actions on the scale of the bounds (unimodal, sigma 0.3).
  Eigen::MatrixXd successors(5, 25);
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 5; ++j) {
      Eigen::VectorXd a = bounds.lower.array() +
                          Eigen::Array2d(i / 4.0, j / 4.0) * (bounds.upper - bounds.lower).array();
      Eigen::VectorXd next;
      s.model.Step(z0, a, &next);
      successors.col(5 * i + j) = next;
    }
  }
  s.value.set_input_scaling(PatternScalingBox(successors));
  const Eigen::VectorXd mu =
      (peak - s.value.input_offset()).cwiseProduct(s.value.input_scale());
  s.value.AddNeuron(mu, Eigen::VectorXd::Constant(1, 0.3), 1.0, 0.0);
  s.states.push_back({z0, std::nullopt, "known"});
  for (int k = 1; k <= 4; ++k) {
    Eigen::VectorXd z = z0;
    z(dynamics::kVx) += 0.5 * k;
    z(dynamics::kAlpha) -= 0.002 * k;
    s.states.push_back({z, std::nullopt, "nearby"});
  }
  return s;
}

CompareArgmaxConfig SmallConfig() {
  CompareArgmaxConfig c;
  c.maximizers = "grid-16,grid-100,random-40,nlopt:LN_BOBYQA,starts=1,nlopt:LD_SLSQP";
  c.reference = "grid-2500";
  return c;
}

TEST(CompareArgmaxTest, MaximizerListKeepsSettingsWithTheirName) {
  CompareArgmaxConfig c;
  c.maximizers = "grid-40,nlopt:LN_BOBYQA,starts=1,xtol_rel=1e-6,random-40,seed=3,nlopt:GN_DIRECT_L";
  EXPECT_EQ(c.MaximizerList(),
            (std::vector<std::string>{"grid-40", "nlopt:LN_BOBYQA,starts=1,xtol_rel=1e-6",
                                      "random-40,seed=3", "nlopt:GN_DIRECT_L"}));
  std::string error;
  EXPECT_TRUE(CompareArgmaxConfig().IsValid(&error)) << error;
}

TEST(CompareArgmaxTest, RanksTheFineGridAboveTheCoarseAndFindsTheKnownMaximum) {
  const ArgmaxSetup s = MakeSetup();
  const nlohmann::json r = CompareMaximizers(SmallConfig(), s.model, s.value, s.states);
  ASSERT_EQ(r["maximizers"].size(), 5u);
  const auto& rows = r["maximizers"];
  // The 4 x 4 grid's nodes (spacing 1/3) are nodes of the 10 x 10 one (spacing 1/9), so the fine
  // grid is at least as good on every decision, and strictly better on average here.
  Eigen::MatrixXd value(4, s.states.size());
  for (const auto& d : r["decisions"]) {
    if (d[0].get<int>() < 4) value(d[0].get<int>(), d[1].get<int>()) = d[2].get<double>();
  }
  for (size_t j = 0; j < s.states.size(); ++j) EXPECT_GE(value(1, j), value(0, j)) << j;
  EXPECT_GT(rows[1]["mean_value"].get<double>(), rows[0]["mean_value"].get<double>());
  EXPECT_LT(rows[1]["mean_shortfall"].get<double>(), rows[0]["mean_shortfall"].get<double>());
  // At z0 the maximum is 1 (at a*): the polished BOBYQA reaches it, the grids do not.
  EXPECT_NEAR(value(3, 0), 1.0, 1e-8);
  EXPECT_LT(value(0, 0), 1.0 - 1e-3);
  EXPECT_EQ(rows[3]["by_source"]["known"]["within_tolerance"].get<int>(), 1);
  EXPECT_EQ(rows[0]["by_source"]["known"]["within_tolerance"].get<int>(), 0);
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(rows[k]["out_of_bounds"].get<int>(), 0) << rows[k]["maximizer"];
    EXPECT_EQ(rows[k]["failed_decisions"].get<int>(), 0) << rows[k]["maximizer"];
    EXPECT_EQ(rows[k]["decisions"].get<int>(), 5);
    // No maximiser beats the reference, which includes them all.
    EXPECT_GE(rows[k]["mean_shortfall"].get<double>(), 0.0);
    EXPECT_LE(rows[k]["mean_value"].get<double>(), r["mean_reference_value"].get<double>() + 1e-15);
  }
  EXPECT_EQ(rows[0]["mean_evaluations"].get<double>(), 16);
  EXPECT_EQ(rows[1]["mean_evaluations"].get<double>(), 100);
  EXPECT_GT(rows[3]["mean_evaluations"].get<double>(), 16);
  // The true aircraft has no exact action gradient, so LD_SLSQP is skipped with the reason.
  EXPECT_THAT(rows[4]["skipped"].get<std::string>(), HasSubstr("LD_SLSQP"));
}

TEST(CompareArgmaxTest, RunsOnADirectoryAndWritesItsOutputs) {
  const ArgmaxSetup s = MakeSetup();
  const std::string dir =
      (std::filesystem::temp_directory_path() / "vfa_compare_argmax_test_dir").string();
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  WriteJson(dir + "/config.json", {{"config", {{"projection", "true"}, {"integrator", "euler"}}}});
  s.value.Save(dir + "/value_function.txt");
  LabelledPatterns p;
  p.states.resize(5, 4);
  p.states << ApproachState(), ApproachState(), ApproachState(), ApproachState();
  p.states(dynamics::kDh, 2) = -1.0;  // touchdown: not a decision state
  p.values = Eigen::Vector4d(0.5, 0.6, 1.0, 0.0);
  p.steps = Eigen::Vector4i(40, 30, 0, -1);  // the last is a failure pattern
  p.trajectory = Eigen::Vector4i(0, 0, 0, -1);
  WriteFileAtomically(dir + "/patterns.csv", PatternsCsv(p));
  WriteFileAtomically(dir + "/episode_0.csv",
                      "t,d_x_km,d_h_km,alpha_deg,v_x_kmh,v_h_kmh,p_kn,r_deg\n"
                      // 10 digits in paper units can put a full-thrust action just past
                      // the bound: the comparison clamps it back instead of rejecting it.
                      "0,25,7,3,648,-72,1030.4000001,10.0000001\n"
                      "1,24.9,6.98,3.1,649,-72,480,-2\n"
                      "2,24.8,6.96,3.0,650,-71,,\n");
  CompareArgmaxConfig config = SmallConfig();
  config.maximizers = "grid-16,grid+previous-16";
  config.start_states = 3;
  const std::string out = dir + "/out";
  const nlohmann::json r = RunCompareArgmax(config, dir, out);
  EXPECT_EQ(r["states_by_source"]["patterns"].get<int>(), 2);
  EXPECT_EQ(r["states_by_source"]["episodes"].get<int>(), 2);
  EXPECT_EQ(r["states_by_source"]["starts"].get<int>(), 3);
  EXPECT_EQ(r["model"].get<std::string>(), "true model (euler)");
  // grid+previous-16 is the grid for 15 points (4 x 3 = 12, docs/action_selection.md) plus the
  // episode's previous action where there is one (one of the two episode states).
  EXPECT_NEAR(r["maximizers"][1]["mean_evaluations"].get<double>(), (12.0 * 7 + 1) / 7, 1e-12);
  for (const char* file : {"config.json", "results.json", "comparison.csv", "decisions.csv"}) {
    EXPECT_TRUE(std::filesystem::exists(out + "/" + file)) << file;
  }
  EXPECT_EQ(ReadJsonFile(out + "/results.json")["states"].get<int>(), 7);
  EXPECT_THAT(ReadFile(out + "/comparison.csv"), HasSubstr("\"grid+previous-16\",7,"));
  EXPECT_THAT([&] { RunCompareArgmax(config, dir + "/missing", out); },
              ThrowsMessage<std::runtime_error>(HasSubstr("missing/config.json")));
  std::filesystem::remove_all(dir);
}

TEST(CompareArgmaxTest, BadOptionsGiveClearErrors) {
  std::string error;
  CompareArgmaxConfig c;
  c.maximizers = "grid-40,newton";
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_THAT(error, HasSubstr("maximizers: MakeActionMaximizer()"));
  EXPECT_THAT(error, HasSubstr("newton"));
  c = CompareArgmaxConfig();
  c.reference = "grid-0";
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_THAT(error, HasSubstr("reference: "));
  c = CompareArgmaxConfig();
  c.projection = "magic";
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_THAT(error, HasSubstr("projection is 'magic'"));
  c = CompareArgmaxConfig();
  c.repeats = 0;
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_THAT(error, HasSubstr("repeats is 0"));
  c = CompareArgmaxConfig();
  c.pattern_states = c.episode_states = c.start_states = 0;
  EXPECT_FALSE(c.IsValid(&error));
  const ArgmaxSetup s = MakeSetup();
  EXPECT_THAT([&] { CompareMaximizers(SmallConfig(), s.model, s.value, {}); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("CompareMaximizers(): no decision states")));
  c = CompareArgmaxConfig();
  c.maximizers = "grid-40,newton";
  EXPECT_THAT([&] { CompareMaximizers(c, s.model, s.value, s.states); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("CompareMaximizers(): maximizers: ")));
}

}  // namespace
}  // namespace vfa::experiments
