#include "common/targets.h"

#include <cmath>

namespace vfa::experiments {

bool IsKnownTarget(const std::string& target) {
  return target == "bump_sine_2d" || target == "smooth_5d";
}

int TargetDim(const std::string& target) { return target == "smooth_5d" ? 5 : 2; }

double Target(const std::string& target, const Eigen::Ref<const Eigen::VectorXd>& z) {
  if (target == "smooth_5d") {
    return std::exp(-3 * (z.array() - 0.5).square().sum()) * (1 + 0.5 * std::sin(6 * z(0)));
  }
  const double dx = z(0) - 0.5, dy = z(1) - 0.5;
  return std::exp(-(dx * dx + dy * dy) / 0.08) + 0.3 * std::sin(2 * M_PI * z(0));
}

Eigen::VectorXd Targets(const std::string& target, const Eigen::MatrixXd& points) {
  Eigen::VectorXd values(points.cols());
  for (Eigen::Index j = 0; j < points.cols(); ++j) values(j) = Target(target, points.col(j));
  return values;
}

double Rmse(const RbfNetwork& network, const Eigen::MatrixXd& points, const Eigen::VectorXd& values) {
  return std::sqrt(2 * network.SquaredError(points, values) / static_cast<double>(values.size()));
}

}  // namespace vfa::experiments
