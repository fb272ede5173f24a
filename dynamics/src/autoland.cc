#include "vfa/dynamics/autoland.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

#include "vfa/assert.h"
#include "vfa/dynamics/aircraft_model.h"

namespace vfa::dynamics {
namespace {
Box PaperBox(std::initializer_list<double> lower, std::initializer_list<double> upper) {
  Eigen::VectorXd low(kAircraftStateSize);
  Eigen::VectorXd high(kAircraftStateSize);
  int i = 0;
  for (double value : lower) low[i++] = value;
  i = 0;
  for (double value : upper) high[i++] = value;
  return Box(AircraftStateFromPaperUnits(low), AircraftStateFromPaperUnits(high));
}

const char* const kOutcomeNames[] = {"in-flight", "landed", "crashed", "overshoot",
                                     "left-state-box", "non-finite", "step-failed", "step-limit"};
}  // namespace

std::string ToString(AutolandOutcome value) { return kOutcomeNames[static_cast<int>(value)]; }

bool FromString(std::string_view name, AutolandOutcome* value) {
  for (int i = 0; i < 8; ++i) {
    if (name == kOutcomeNames[i]) {
      *value = static_cast<AutolandOutcome>(i);
      return true;
    }
  }
  return false;
}

Box AutolandTask::PaperStartRegion() {
  return PaperBox({20.0, 6.0, -10.0, 500.0, -200.0}, {30.0, 8.0, 10.0, 800.0, 100.0});
}

Box AutolandTask::PaperTargetRegion() {
  return PaperBox({0.0, 0.0, 0.0, 0.0, -25.0}, {3.0, 0.0, 30.0, 300.0, 0.0});
}

Box AutolandTask::DefaultStateBox() {
  // Paper units: km, km, deg, km/h, km/h; 350 m/s = 1260 km/h, 150 m/s = 540 km/h.
  return PaperBox({0.0, -1000.0, -45.0, 0.0, -540.0}, {40.0, 12.0, 45.0, 1260.0, 540.0});
}

bool AutolandTask::Options::IsValid(std::string* error) const {
  std::string detail;
  std::ostringstream out;
  for (const auto& [box, name] : {std::pair<const Box*, const char*>{&start_region, "start_region"},
                                  {&target_region, "target_region"},
                                  {&state_box, "state_box"}}) {
    if (!box->IsValid(&detail)) {
      out << name << ": " << detail;
    } else if (box->dim() != kAircraftStateSize) {
      out << name << " has dimension " << box->dim() << ", expected " << kAircraftStateSize;
    }
    if (!out.str().empty()) break;
  }
  if (out.str().empty() && max_steps < 1) out << "max_steps is " << max_steps << ", expected >= 1";
  if (out.str().empty()) return true;
  if (error != nullptr) *error = out.str();
  return false;
}

AutolandTask::AutolandTask() : AutolandTask(Options()) {}

AutolandTask::AutolandTask(Options options) : options_(std::move(options)) {
  std::string error;
  VFA_THROW_UNLESS(options_.IsValid(&error), "AutolandTask::AutolandTask(): invalid options: "
                                                 << error);
}

Eigen::VectorXd AutolandTask::SampleStart(std::mt19937_64* rng) const {
  VFA_THROW_UNLESS(rng != nullptr, "AutolandTask::SampleStart(): rng is null");
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const Box& region = options_.start_region;
  Eigen::VectorXd start(kAircraftStateSize);
  for (int i = 0; i < kAircraftStateSize; ++i) {
    start[i] = region.lower[i] + (region.upper[i] - region.lower[i]) * unit(*rng);
  }
  return start;
}

bool AutolandTask::IsSuccessfulTouchdown(CRef state) const {
  const Box& target = options_.target_region;
  for (int i : {kDx, kAlpha, kVx, kVh}) {
    if (!(state[i] >= target.lower[i] && state[i] <= target.upper[i])) return false;
  }
  return state[kDh] <= 0.0;
}

AutolandOutcome AutolandTask::Classify(CRef state, int steps) const {
  if (!state.allFinite()) return AutolandOutcome::kNonFinite;
  if (state[kDh] <= 0.0) {
    return IsSuccessfulTouchdown(state) ? AutolandOutcome::kLanded : AutolandOutcome::kCrashed;
  }
  if (state[kDx] < 0.0) return AutolandOutcome::kOvershoot;
  if (!options_.state_box.Contains(state)) return AutolandOutcome::kLeftStateBox;
  if (steps >= options_.max_steps) return AutolandOutcome::kStepLimit;
  return AutolandOutcome::kInFlight;
}

}  // namespace vfa::dynamics
