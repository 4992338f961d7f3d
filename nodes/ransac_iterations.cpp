#include "nodes/ransac_iterations.h"

#include <cmath>
#include <limits>

namespace tofguard::nodes {

int RansacIterations(double success_probability, double outlier_ratio, int sample_size) {
  if (!(success_probability > 0.0 && success_probability < 1.0) ||
      !(outlier_ratio >= 0.0 && outlier_ratio < 1.0) || sample_size < 1) {
    return -1;
  }
  const double clean_sample = std::pow(1.0 - outlier_ratio, sample_size);
  if (clean_sample >= 1.0) return 1;
  // log1p: for a nearly hopeless sample (few inliers) 1 - clean_sample rounds to 1 and log to 0.
  const double n = std::log(1.0 - success_probability) / std::log1p(-clean_sample);
  // Saturated: a count beyond int (or +inf when clean_sample underflows) is "never enough".
  if (!(n < static_cast<double>(std::numeric_limits<int>::max()))) {
    return std::numeric_limits<int>::max();
  }
  return static_cast<int>(std::ceil(n));
}

}  // namespace tofguard::nodes
