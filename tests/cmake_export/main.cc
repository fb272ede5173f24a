// Links an installed vfa and uses its public API end to end; exits non-zero on any mismatch.

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <vfa/vfa.h>

int main() {
  vfa::Rng rng(3);
  const vfa::Box unit(Eigen::VectorXd::Zero(2), Eigen::VectorXd::Ones(2));
  const Eigen::MatrixXd points = vfa::UniformPoints(unit, 300, &rng);
  Eigen::VectorXd targets(points.cols());
  for (Eigen::Index j = 0; j < points.cols(); ++j) {
    targets(j) = std::exp(-(points.col(j).array() - 0.5).square().sum() / 0.08);
  }
  vfa::RbfNetwork network(2, vfa::RbfNetwork::Shape::kDiagonal);
  vfa::NeuronPlacement placement;
  placement.count = 30;
  vfa::PlaceNeuronsOnPatterns(placement, points, targets, &network);
  vfa::solvers::RpropTrainer::Options options;
  options.max_iterations = 200;
  const vfa::RbfFitter::Summary summary =
      vfa::RbfFitter().Fit(vfa::solvers::RpropTrainer(options), points, targets, &network);
  std::printf("consumer: %s\n", summary.BriefReport().c_str());
  const std::string path = "vfa_consumer_model.rbf";
  network.Save(path);
  const vfa::RbfNetwork loaded = vfa::RbfNetwork::Load(path);
  std::remove(path.c_str());
  const Eigen::VectorXd z = points.col(0);
  // vfa/parallel_for.h is a template on std::thread: it needs the Threads the package finds.
  Eigen::VectorXd on_threads(points.cols());
  vfa::ParallelFor(
      static_cast<int>(points.cols()), 2, [&] { return network; },
      [&](const vfa::RbfNetwork& copy, int j) { on_threads(j) = copy.Evaluate(points.col(j)); });
  Eigen::VectorXd serial(points.cols());
  network.EvaluateBatch(points, &serial);
  if (!summary.IsUsable() || !(on_threads - serial).isZero(1e-12) || !(summary.final_rmse < summary.initial_rmse) ||
      loaded.Evaluate(z) != network.Evaluate(z) || network.Gradient(z).size() != 2) {
    std::printf("consumer: FAILED\n");
    return EXIT_FAILURE;
  }
  std::printf("consumer: ok (vfa %s)\n", VFA_VERSION_STRING);
  return EXIT_SUCCESS;
}
