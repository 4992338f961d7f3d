// Number of RANSAC iterations for a wanted success probability (thesis eq. 3.5):
//   n = log(1 - p) / log(1 - (1 - e)^s), rounded up,
// p the probability that at least one sample is outlier-free, e the outlier ratio, s the sample
// size (3 for a plane, 2 for a line). Pure; the RANSAC floor fit (issue "complete thesis
// pipeline") caps it by its own option.
#pragma once

namespace tofguard::nodes {

// Eq. 3.5 for p in (0, 1), e in [0, 1), s >= 1. Returns 1 when e = 0 (any sample is clean) and
// -1 for inputs outside those ranges.
int RansacIterations(double success_probability, double outlier_ratio, int sample_size);

}  // namespace tofguard::nodes
