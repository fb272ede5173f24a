#pragma once

#include <random>
#include <string>
#include <string_view>

#include <Eigen/Core>

#include "vfa/types.h"

namespace vfa::dynamics {

/// How an autoland episode ends (or kInFlight while it goes on).
enum class AutolandOutcome {
  kInFlight,       ///< Not over yet.
  kLanded,         ///< Touchdown (first d_h <= 0) inside the table 1 target region: success.
  kCrashed,        ///< Touchdown outside the target region.
  kOvershoot,      ///< d_x < 0 while still in the air: flew past the end of the strip.
  kLeftStateBox,   ///< In the air outside Options::state_box.
  kNonFinite,      ///< The state became NaN or infinite.
  kStepFailed,     ///< The integrator reported a failure (e.g. a CVODE flag).
  kStepLimit,      ///< Options::max_steps steps without an ending.
};
/// "in-flight", "landed", "crashed", "overshoot", "left-state-box", "non-finite", "step-failed",
/// "step-limit".
std::string ToString(AutolandOutcome value);
bool FromString(std::string_view name, AutolandOutcome* value);
/// The outcomes an episode can end with, in ToString order (all but kInFlight).
inline constexpr AutolandOutcome kAutolandEndings[] = {
    AutolandOutcome::kLanded,       AutolandOutcome::kCrashed,    AutolandOutcome::kOvershoot,
    AutolandOutcome::kLeftStateBox, AutolandOutcome::kNonFinite,  AutolandOutcome::kStepFailed,
    AutolandOutcome::kStepLimit};

/// The autoland task of the paper (section 4.2, table 1) on the aircraft state
/// <d_x, d_h, alpha, V_x, V_h> in SI units (aircraft_model.h). Thread-safe (immutable).
class AutolandTask {
 public:
  struct Options {
    /// Table 1 start region: d_x in [20, 30] km, d_h in [6, 8] km, alpha in [-10, 10] deg,
    /// V_x in [500, 800] km/h, V_h in [-200, 100] km/h (stored in SI).
    Box start_region = PaperStartRegion();
    /// Table 1 target region on (d_x, alpha, V_x, V_h) at touchdown, the d_h entry ignored:
    /// d_x in [0, 3] km, alpha in [0, 30] deg, V_x in [0, 300] km/h, V_h in [-25, 0] km/h.
    Box target_region = PaperTargetRegion();
    /// The state box an airborne aircraft must stay in (the default): d_x in [0, 40] km,
    /// d_h at most 12 km (the lower bound is never reached in the air), alpha in [-45, 45] deg,
    /// V_x in [0, 350] m/s, V_h in [-150, 150] m/s.
    Box state_box = DefaultStateBox();
    /// Episodes end as kStepLimit after this many steps (the default).
    int max_steps = 1000;

    bool IsValid(std::string* error) const;
  };

  static Box PaperStartRegion();
  static Box PaperTargetRegion();
  static Box DefaultStateBox();

  AutolandTask();
  /// @throws std::invalid_argument unless options.IsValid().
  explicit AutolandTask(Options options);

  const Options& options() const { return options_; }

  /// A start state uniform in the start region. @throws std::invalid_argument if rng is null.
  Eigen::VectorXd SampleStart(std::mt19937_64* rng) const;

  /// The outcome after reaching `state` at step `steps` (1-based): checks in the order
  /// non-finite, touchdown (landed / crashed), overshoot, left state box, step limit.
  AutolandOutcome Classify(CRef state, int steps) const;

  /// True if a touchdown state (d_h <= 0) lies in the target region.
  bool IsSuccessfulTouchdown(CRef state) const;

 private:
  Options options_;
};


}  // namespace vfa::dynamics
