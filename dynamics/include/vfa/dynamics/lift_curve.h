#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace vfa::dynamics {

/// The aircraft's lift coefficient c_a(alpha) (paper eq. 14, figure 7b) as data: a piecewise
/// linear curve through (alpha [degrees], c_a [-]) points with increasing alpha, held constant
/// outside the first and last point. The paper gives no numbers; Default() is the curve.
class LiftCurve {
 public:
  struct Point {
    double alpha_degrees;  ///< Pitch angle [degrees].
    double coefficient;    ///< c_a [-].
  };

  /// The curve: (-90, 0), (-15, -1.0), (16, 2.1), (30, 1.2), (90, 0), i.e.
  /// c_a = 0.5 + 0.1 alpha on the attached-flow branch and stall at 16 degrees.
  static LiftCurve Default();

  /// @throws std::invalid_argument unless there are >= 2 finite points with strictly
  /// increasing alpha.
  explicit LiftCurve(std::vector<Point> points);

  /// c_a at alpha [radians].
  double Evaluate(double alpha_radians) const;

  const std::vector<Point>& points() const { return points_; }

  /// "alpha:c_a,alpha:c_a,..." (degrees), e.g. "-90:0,-15:-1,16:2.1,30:1.2,90:0".
  std::string ToString() const;
  /// Parses ToString's format. @throws std::invalid_argument on a malformed or invalid curve.
  static LiftCurve FromString(std::string_view text);

 private:
  std::vector<Point> points_;
};

}  // namespace vfa::dynamics
