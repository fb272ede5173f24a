#pragma once

// Known-answer problems for trainer and network tests.

#include <cmath>
#include <random>
#include <utility>
#include <Eigen/QR>

#include <Eigen/Core>

#include "vfa/least_squares_objective.h"
#include "vfa/random.h"
#include "vfa/rbf_fit_objective.h"
#include "vfa/rbf_network.h"

namespace vfa::testing {

/// Uniform points in [0, 1]^dim, one per column, from a seeded generator.
inline Eigen::MatrixXd UniformPoints(int dim, int count, std::uint64_t seed) {
  Rng rng(seed);
  return vfa::UniformPoints(Box(Eigen::VectorXd::Zero(dim), Eigen::VectorXd::Ones(dim)), count, &rng);
}

/// The 2-D training target of the foundation issue: a Gaussian bump plus a sine,
/// f(x, y) = exp(-((x - 0.5)^2 + (y - 0.5)^2) / 0.08) + 0.3 sin(2 pi x).
inline double BumpPlusSine(const Eigen::Ref<const Eigen::VectorXd>& z) {
  const double dx = z(0) - 0.5, dy = z(1) - 0.5;
  return std::exp(-(dx * dx + dy * dy) / 0.08) + 0.3 * std::sin(2 * M_PI * z(0));
}

inline Eigen::VectorXd EvaluateTarget(double (*f)(const Eigen::Ref<const Eigen::VectorXd>&),
                                      const Eigen::MatrixXd& points) {
  Eigen::VectorXd values(points.cols());
  for (Eigen::Index j = 0; j < points.cols(); ++j) values(j) = f(points.col(j));
  return values;
}

/// The MLP tests' smooth map R^2 -> R^2 on [-1, 1]^2: a rotation by 0.5 rad plus a sine,
/// y = R(0.5) x + (0.3 sin(2 x_1), 0), for each column of x.
inline Eigen::MatrixXd RotationPlusSine(const Eigen::MatrixXd& x) {
  const double c = std::cos(0.5), s = std::sin(0.5);
  Eigen::MatrixXd y(2, x.cols());
  y.row(0) = c * x.row(0) - s * x.row(1) + 0.3 * (2 * x.row(1)).array().sin().matrix();
  y.row(1) = s * x.row(0) + c * x.row(1);
  return y;
}

/// A random network with well-conditioned parameters (centres in [0, 1], widths in
/// [0.2, 0.6], weights in [-1, 1], thresholds in [-0.1, 0.1]).
inline RbfNetwork RandomNetwork(int dim, RbfNetwork::Shape shape, int neurons,
                                std::uint64_t seed) {
  Rng rng(seed);
  auto uniform = [&rng](double lo, double hi) { return Uniform(lo, hi, &rng); };
  RbfNetwork network(dim, shape);
  for (int i = 0; i < neurons; ++i) {
    Eigen::VectorXd mu(dim), sigma(network.sigma_size());
    for (int k = 0; k < dim; ++k) mu(k) = uniform(0, 1);
    for (int k = 0; k < sigma.size(); ++k) sigma(k) = uniform(0.2, 0.6);
    network.AddNeuron(mu, sigma, uniform(-1, 1), uniform(-0.1, 0.1));
  }
  return network;
}

/// Linear least squares r = A theta - b with a known minimiser (A full column rank).
class LinearLeastSquares final : public LeastSquaresObjective {
 public:
  LinearLeastSquares(Eigen::MatrixXd a, Eigen::VectorXd b) : a_(std::move(a)), b_(std::move(b)) {}
  int num_parameters() const override { return static_cast<int>(a_.cols()); }
  int num_samples() const override { return static_cast<int>(a_.rows()); }
  int residual_size() const override { return 1; }
  bool EvaluateSample(int i, CRef theta, Eigen::Ref<Eigen::VectorXd> residual,
                      Eigen::MatrixXd* jacobian) const override {
    residual(0) = a_.row(i).dot(theta) - b_(i);
    if (jacobian != nullptr) *jacobian = a_.row(i);
    return true;
  }
  Eigen::VectorXd Minimizer() const { return a_.colPivHouseholderQr().solve(b_); }

 private:
  Eigen::MatrixXd a_;
  Eigen::VectorXd b_;
};

/// A 30 x 4 linear least-squares problem with a full-rank, non-trivial matrix.
inline LinearLeastSquares MakeLinearProblem() {
  Eigen::MatrixXd a(30, 4);
  for (int i = 0; i < 30; ++i) {
    for (int j = 0; j < 4; ++j) a(i, j) = std::sin(1.0 + i * (j + 1) * 0.37);
  }
  return LinearLeastSquares(a, Eigen::VectorXd::LinSpaced(30, -1, 2));
}

// A 2-D fit whose optimum is known: the targets come from a 4-neuron network, and the fit
// starts from a perturbed copy of it (same structure), so the minimum cost is 0.
struct KnownOptimumFit {
  // Well-separated neurons of distinct weights and widths, so the optimum is isolated (up to
  // the thresholds, of which only the sum is identified).
  static RbfNetwork MakeTruth() {
    RbfNetwork network(2);
    const double centers[4][2] = {{0.25, 0.3}, {0.7, 0.25}, {0.3, 0.75}, {0.8, 0.7}};
    const double weights[4] = {1.0, -0.6, 0.8, 0.5};
    for (int i = 0; i < 4; ++i) {
      network.AddNeuron(Eigen::Vector2d(centers[i][0], centers[i][1]),
                        Eigen::VectorXd::Constant(1, 0.15 + 0.03 * i), weights[i], 0.02 * i);
    }
    return network;
  }
  RbfNetwork truth = MakeTruth();
  Eigen::MatrixXd points = UniformPoints(2, 200, 3);
  Eigen::MatrixXd held_out = UniformPoints(2, 200, 4);
  Eigen::VectorXd Targets(const Eigen::MatrixXd& z) const {
    Eigen::VectorXd v;
    truth.EvaluateBatch(z, &v);
    return v;
  }
  Eigen::VectorXd Start() const {
    Eigen::VectorXd theta = RbfFitObjective::ThetaFromNetwork(truth);
    for (Eigen::Index j = 0; j < theta.size(); ++j) theta(j) += 0.05 * std::sin(3.0 * j + 1.0);
    return theta;
  }
};

}  // namespace vfa::testing
