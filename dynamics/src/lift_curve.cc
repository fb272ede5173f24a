#include "vfa/dynamics/lift_curve.h"

#include <cmath>
#include <sstream>
#include <utility>

#include "vfa/assert.h"
#include "vfa/dynamics/angles.h"

namespace vfa::dynamics {

LiftCurve LiftCurve::Default() {
  return LiftCurve({{-90.0, 0.0}, {-15.0, -1.0}, {16.0, 2.1}, {30.0, 1.2}, {90.0, 0.0}});
}

LiftCurve::LiftCurve(std::vector<Point> points) : points_(std::move(points)) {
  VFA_THROW_UNLESS(points_.size() >= 2, "LiftCurve::LiftCurve(): " << points_.size()
                                                                   << " points, expected >= 2");
  for (size_t i = 0; i < points_.size(); ++i) {
    VFA_THROW_UNLESS(std::isfinite(points_[i].alpha_degrees) &&
                         std::isfinite(points_[i].coefficient),
                     "LiftCurve::LiftCurve(): point " << i << " is not finite");
    VFA_THROW_UNLESS(i == 0 || points_[i].alpha_degrees > points_[i - 1].alpha_degrees,
                     "LiftCurve::LiftCurve(): alpha must increase strictly, point "
                         << i << " has " << points_[i].alpha_degrees);
  }
}

double LiftCurve::Evaluate(double alpha_radians) const {
  const double alpha = RadiansToDegrees(alpha_radians);
  if (!(alpha > points_.front().alpha_degrees)) {
    return std::isnan(alpha) ? alpha : points_.front().coefficient;
  }
  if (alpha >= points_.back().alpha_degrees) return points_.back().coefficient;
  size_t i = 1;
  while (points_[i].alpha_degrees < alpha) ++i;
  const Point& a = points_[i - 1];
  const Point& b = points_[i];
  const double weight = (alpha - a.alpha_degrees) / (b.alpha_degrees - a.alpha_degrees);
  return a.coefficient + weight * (b.coefficient - a.coefficient);
}

std::string LiftCurve::ToString() const {
  std::ostringstream out;
  out.precision(17);
  for (size_t i = 0; i < points_.size(); ++i) {
    out << (i > 0 ? "," : "") << points_[i].alpha_degrees << ":" << points_[i].coefficient;
  }
  return out.str();
}

LiftCurve LiftCurve::FromString(std::string_view text) {
  std::vector<Point> points;
  std::istringstream in{std::string(text)};
  std::string item;
  while (std::getline(in, item, ',')) {
    std::istringstream pair(item);
    Point point{};
    char colon = 0;
    pair >> point.alpha_degrees >> colon >> point.coefficient;
    VFA_THROW_UNLESS(pair && colon == ':' && (pair >> std::ws).eof(),
                     "LiftCurve::FromString(): malformed point '" << item
                                                                   << "', expected alpha:c_a");
    points.push_back(point);
  }
  return LiftCurve(std::move(points));
}

}  // namespace vfa::dynamics
