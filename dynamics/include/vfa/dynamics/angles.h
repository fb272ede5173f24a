#pragma once

namespace vfa::dynamics {

/// pi, without relying on the non-standard M_PI.
inline constexpr double kPi = 3.14159265358979323846;

/// Degrees to radians (I/O conversion; angles are radians inside).
constexpr double DegreesToRadians(double degrees) { return degrees * (kPi / 180.0); }
/// Radians to degrees.
constexpr double RadiansToDegrees(double radians) { return radians * (180.0 / kPi); }

}  // namespace vfa::dynamics
