#include "nodes/ransac_iterations.h"

#include <limits>

#include <gtest/gtest.h>

namespace tofguard::nodes {
namespace {

TEST(RansacIterationsTest, ReproducesTable3_1ForAPlane) {
  const double e[] = {0.1, 0.3, 0.5, 0.7};
  const int p99[] = {4, 11, 35, 169};
  const int p95[] = {3, 8, 23, 110};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(RansacIterations(0.99, e[i], 3), p99[i]) << "e = " << e[i];
    EXPECT_EQ(RansacIterations(0.95, e[i], 3), p95[i]) << "e = " << e[i];
  }
}

TEST(RansacIterationsTest, ReproducesTable3_1ForALine) {
  const double e[] = {0.1, 0.3, 0.5, 0.7};
  const int p99[] = {3, 7, 17, 49};
  const int p95[] = {2, 5, 11, 32};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(RansacIterations(0.99, e[i], 2), p99[i]) << "e = " << e[i];
    EXPECT_EQ(RansacIterations(0.95, e[i], 2), p95[i]) << "e = " << e[i];
  }
}

TEST(RansacIterationsTest, NoOutliersNeedOneSampleAndBadInputsAreRefused) {
  EXPECT_EQ(RansacIterations(0.99, 0.0, 3), 1);
  EXPECT_EQ(RansacIterations(1.0, 0.3, 3), -1);
  EXPECT_EQ(RansacIterations(0.99, 1.0, 3), -1);
  EXPECT_EQ(RansacIterations(0.99, 0.3, 0), -1);
}

}  // namespace
}  // namespace tofguard::nodes

namespace tofguard::nodes {
namespace {

// A hypothesis with a handful of inliers among thousands of points asks for more iterations
// than an int holds: saturated, never an overflow (which once stopped a fit after one try).
TEST(RansacIterationsTest, AlmostAllOutliersSaturateInsteadOfOverflowing) {
  EXPECT_EQ(RansacIterations(0.99, 1.0 - 2.0 / 2923.0, 3), std::numeric_limits<int>::max());
  EXPECT_EQ(RansacIterations(0.99, 1.0 - 1e-9, 3), std::numeric_limits<int>::max());
  EXPECT_GT(RansacIterations(0.99, 0.99, 3), 4'000'000);
}

}  // namespace
}  // namespace tofguard::nodes
