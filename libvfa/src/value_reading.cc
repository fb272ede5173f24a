#include "vfa/value_reading.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "vfa/assert.h"
#include "vfa/pattern_value_iteration.h"

namespace vfa {
namespace {

// Below this density kGeometric reads V = 0: N / D is then a ratio of two underflowing sums, and
// D^exponent is 0 to double precision for any exponent that keeps some density.
constexpr double kTinyDensity = 1e-200;

}  // namespace

bool ValueReading::IsValid(std::string* error) const {
  std::ostringstream out;
  if (!(density_floor > 0.0 && std::isfinite(density_floor))) {
    out << "density_floor is " << density_floor << ", expected > 0";
  } else if (!(density_exponent >= 0.0 && std::isfinite(density_exponent))) {
    out << "density_exponent is " << density_exponent << ", expected >= 0";
  } else if (!(log_floor > 0.0 && log_floor < 1.0)) {
    out << "log_floor is " << log_floor << ", expected in (0, 1)";
  }
  if (error != nullptr) *error = out.str();
  return out.tellp() == 0;
}

double ValueReading::Value(double numerator, double density) const {
  switch (kind) {
    case Kind::kSum:
      return numerator;
    case Kind::kNormalized:
      return numerator / std::max(density_floor, density);
    case Kind::kGeometric:
      if (!(density > kTinyDensity)) return 0.0;
      return std::exp(numerator / density + density_exponent * std::log(density));
  }
  return numerator;
}

void ValueReading::ValueAndGradient(double numerator, double density,
                                    const Eigen::VectorXd& numerator_gradient,
                                    const Eigen::VectorXd& density_gradient, double* value,
                                    Eigen::VectorXd* gradient) const {
  *value = Value(numerator, density);
  switch (kind) {
    case Kind::kSum:
      *gradient = numerator_gradient;
      return;
    case Kind::kNormalized:
      if (density <= density_floor) {
        *gradient = numerator_gradient / density_floor;
      } else {
        *gradient = (numerator_gradient * density - numerator * density_gradient) /
                    (density * density);
      }
      return;
    case Kind::kGeometric:
      if (!(density > kTinyDensity)) {
        *gradient = Eigen::VectorXd::Zero(numerator_gradient.size());
        return;
      }
      // d ln V = dN / D - N dD / D^2 + exponent dD / D.
      *gradient = *value * (numerator_gradient / density +
                            (density_exponent - numerator / density) / density * density_gradient);
      return;
  }
}

Eigen::VectorXd ValueReading::Weights(const Eigen::VectorXd& values,
                                      const Eigen::VectorXd& density) const {
  VFA_THROW_UNLESS(kind == Kind::kNormalized || density.size() == values.size(),
                   "ValueReading::Weights(): " << values.size() << " values and "
                                               << density.size() << " densities");
  VFA_THROW_UNLESS(kind == Kind::kNormalized || (density.array() > 0.0).all(),
                   "ValueReading::Weights(): a pattern density is not > 0");
  Eigen::VectorXd weights(values.size());
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    weights(i) = Weight(values(i), kind == Kind::kNormalized ? 1.0 : density(i));
  }
  return weights;
}

double ValueReading::Weight(double value, double density) const {
  const double v = std::clamp(value, 0.0, 1.0);
  switch (kind) {
    case Kind::kSum:
      return v / density;
    case Kind::kNormalized:
      return v;
    case Kind::kGeometric:
      return std::log(std::max(v, log_floor)) - density_exponent * std::log(density);
  }
  return v;
}

void ValueReading::EvaluateBatch(const RbfNetwork& network, const Eigen::MatrixXd& points,
                                 Eigen::VectorXd* values, int threads) const {
  VFA_THROW_UNLESS(values != nullptr, "ValueReading::EvaluateBatch(): null output");
  network.EvaluateBatch(points, values, threads);
  if (!needs_density()) return;
  const Eigen::VectorXd density = NeuronDensity(network, points, threads);
  for (Eigen::Index j = 0; j < values->size(); ++j) (*values)(j) = Value((*values)(j), density(j));
}

ValueReading::Kind ValueReadingKind(const std::string& name) {
  if (name == "sum") return ValueReading::Kind::kSum;
  if (name == "normalized") return ValueReading::Kind::kNormalized;
  VFA_THROW_UNLESS(name == "geometric", "ValueReadingKind(): '" << name << "', expected sum, "
                                                                  "normalized or geometric");
  return ValueReading::Kind::kGeometric;
}

}  // namespace vfa
