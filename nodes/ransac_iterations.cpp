#include "nodes/ransac_iterations.h"

#include <cmath>

namespace tofguard::nodes {

int RansacIterations(double success_probability, double outlier_ratio, int sample_size) {
  if (!(success_probability > 0.0 && success_probability < 1.0) ||
      !(outlier_ratio >= 0.0 && outlier_ratio < 1.0) || sample_size < 1) {
    return -1;
  }
  const double clean_sample = std::pow(1.0 - outlier_ratio, sample_size);
  if (clean_sample >= 1.0) return 1;
  const double n = std::log(1.0 - success_probability) / std::log(1.0 - clean_sample);
  return static_cast<int>(std::ceil(n));
}

}  // namespace tofguard::nodes
