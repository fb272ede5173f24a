#include "autoland/autoland_model_error.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <map>
#include <stdexcept>
#include <string>

#include "vfa/dynamics/aircraft_model.h"

namespace vfa::experiments {

namespace {

constexpr int kBands = static_cast<int>(std::size(kModelErrorBandsM));

int HeightBand(double height_m) {
  int band = 0;
  while (band + 1 < kBands && height_m >= kModelErrorBandsM[band + 1]) ++band;
  return band;
}

// Per state dimension, the errors of one (outcome, band) group.
using Group = std::array<std::vector<double>, 5>;

nlohmann::json Summary(const std::map<std::string, std::array<Group, kBands>>& groups) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [outcome, bands] : groups) {
    nlohmann::json list = nlohmann::json::array();
    for (int b = 0; b < kBands; ++b) {
      const Group& g = bands[b];
      if (g[0].empty()) continue;
      nlohmann::json mean = nlohmann::json::array(), median_abs = nlohmann::json::array();
      for (const std::vector<double>& e : g) {
        double sum = 0.0;
        for (const double x : e) sum += x;
        std::vector<double> magnitude(e.size());
        std::transform(e.begin(), e.end(), magnitude.begin(), [](double x) { return std::abs(x); });
        const auto middle = magnitude.begin() + static_cast<std::ptrdiff_t>(magnitude.size() / 2);
        std::nth_element(magnitude.begin(), middle, magnitude.end());
        mean.push_back(sum / static_cast<double>(e.size()));
        median_abs.push_back(*middle);
      }
      nlohmann::json band = {{"d_h_low_m", kModelErrorBandsM[b]},
                             {"steps", g[0].size()},
                             {"mean", mean},
                             {"median_abs", median_abs}};
      if (b + 1 < kBands) band["d_h_high_m"] = kModelErrorBandsM[b + 1];
      list.push_back(band);
    }
    out[outcome] = list;
  }
  return out;
}

void Add(CRef model, CRef truth, Group* group) {
  const Eigen::VectorXd error =
      dynamics::AircraftStateToPaperUnits(model) - dynamics::AircraftStateToPaperUnits(truth);
  for (int d = 0; d < 5; ++d) (*group)[d].push_back(error[d]);
}

}  // namespace

nlohmann::json ModelErrorAlongFlights(const Dynamics& forward, const Dynamics* inverse,
                                      const std::vector<dynamics::AutolandEpisode>& episodes) {
  std::map<std::string, std::array<Group, kBands>> plus, minus;
  int traced = 0, steps = 0, no_predecessor = 0;
  Eigen::VectorXd predicted(5);
  for (const dynamics::AutolandEpisode& e : episodes) {
    if (e.actions.cols() == 0 && e.states.cols() == 0) continue;
    if (e.states.rows() != 5 || e.actions.cols() + 1 != e.states.cols()) {
      throw std::invalid_argument("ModelErrorAlongFlights(): an episode's trace has " +
                                  std::to_string(e.states.cols()) + " states and " +
                                  std::to_string(e.actions.cols()) + " actions");
    }
    ++traced;
    const std::string outcome = ToString(e.outcome);
    for (Eigen::Index t = 0; t < e.actions.cols(); ++t) {
      const Eigen::VectorXd z = e.states.col(t), next = e.states.col(t + 1);
      if (!next.allFinite()) continue;
      const Eigen::VectorXd a = e.actions.col(t);
      const int band = HeightBand(z[1]);
      ++steps;
      forward.Step(z, a, &predicted);
      Add(predicted, next, &plus[outcome][band]);
      if (inverse == nullptr) continue;
      if (inverse->StepBack(next, a, &predicted).ok) {
        Add(predicted, z, &minus[outcome][band]);
      } else {
        ++no_predecessor;
      }
    }
  }
  nlohmann::json bands = nlohmann::json::array();
  for (const double edge : kModelErrorBandsM) bands.push_back(edge);
  nlohmann::json out = {{"traced_episodes", traced},
                        {"steps", steps},
                        {"units", {"d_x km", "d_h km", "alpha deg", "V_x km/h", "V_h km/h"}},
                        {"bands_m", bands},
                        {"p_plus", Summary(plus)},
                        {"p_minus", nullptr}};
  if (inverse != nullptr) {
    out["p_minus"] = Summary(minus);
    out["p_minus_no_predecessor"] = no_predecessor;
  }
  return out;
}

}  // namespace vfa::experiments
