// vfa's exported Eigen settings (libvfa/CMakeLists.txt) must keep Eigen's own kernels working in
// every build (native and portable) and keep heap blocks exchangeable between vfa and its users.

#include <gtest/gtest.h>

#include <Eigen/Core>

#include "vfa/random.h"
#include "vfa/types.h"

namespace vfa {
namespace {

TEST(EigenAbiTest, LargeMatrixProductsRunAndAreRight) {
  // Big enough for Eigen's blocked GEMM with heap work buffers (the case that crashed).
  const Eigen::MatrixXd a = Eigen::MatrixXd::Constant(48, 2000, 0.5);
  const Eigen::MatrixXd b = Eigen::MatrixXd::Constant(2000, 48, 2.0);
  const Eigen::MatrixXd c = a * b;
  EXPECT_DOUBLE_EQ(c(0, 0), 2000.0);
  EXPECT_DOUBLE_EQ(c(47, 47), 2000.0);
  const Eigen::MatrixXd d = Eigen::MatrixXd::Identity(300, 300) * 3.0;
  const Eigen::MatrixXd e = d * d;
  EXPECT_DOUBLE_EQ(e.trace(), 300 * 9.0);
}

TEST(EigenAbiTest, VectorsMadeInsideTheLibraryAreFreedHere) {
  // UniformPoints allocates inside libvfa (possibly -march=native); this unit frees it.
  Rng rng(3);
  for (int k = 0; k < 100; ++k) {
    Eigen::MatrixXd points =
        UniformPoints(Box(Eigen::VectorXd::Zero(3), Eigen::VectorXd::Ones(3)), 64 + k, &rng);
    ASSERT_EQ(points.cols(), 64 + k);
    EXPECT_TRUE((points.array() >= 0).all() && (points.array() <= 1).all());
    points.resize(0, 0);  // freed by this unit; glibc or ASan abort on a mismatched allocator
  }
}

}  // namespace
}  // namespace vfa
