#pragma once

// The known smooth targets the fitting experiments use (demo, compare-fitters).

#include <string>

#include <Eigen/Core>

#include "vfa/rbf_network.h"

namespace vfa::experiments {

/// bump_sine_2d: the foundation issue's test target, exp(-|z - c|^2 / 0.08) + 0.3 sin(2 pi z_0);
/// smooth_5d: the solvers issue's comparison target, exp(-3 |z - c|^2) (1 + 0.5 sin(6 z_0)),
/// c = (0.5, ..., 0.5). Both live on [0, 1]^d.
bool IsKnownTarget(const std::string& target);
int TargetDim(const std::string& target);
double Target(const std::string& target, const Eigen::Ref<const Eigen::VectorXd>& z);
/// Target at every column of `points`.
Eigen::VectorXd Targets(const std::string& target, const Eigen::MatrixXd& points);

/// Root-mean-square error of the network on (points, values).
double Rmse(const RbfNetwork& network, const Eigen::MatrixXd& points, const Eigen::VectorXd& values);

}  // namespace vfa::experiments
