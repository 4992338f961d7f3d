#include "nodes/smoothing.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <utility>

#include <opencv2/imgproc.hpp>

namespace tofguard::nodes {

namespace {

constexpr float kInfinity = std::numeric_limits<float>::infinity();
constexpr float kNaNf = std::numeric_limits<float>::quiet_NaN();

bool KernelSupported(int kernel) { return kernel == 3 || kernel == 5 || kernel == 7; }

// `a` where mask is all ones, 0 where it is zero. On the bits rather than with ?: because GCC
// moves a product used in only one arm of a ?: into a branch, which cannot be vectorised; and
// unlike a multiplication by 0 or 1 it also zeroes a NaN.
inline float MaskFloat(uint32_t mask, float a) {
  return std::bit_cast<float>(std::bit_cast<uint32_t>(a) & mask);
}

// `a` where mask is all ones, `b` where it is zero.
inline float BitSelect(uint32_t mask, float a, float b) {
  return std::bit_cast<float>((std::bit_cast<uint32_t>(a) & mask) |
                              (std::bit_cast<uint32_t>(b) & ~mask));
}

// The 1-D kernel's weights, recomputed only when the options they depend on change
// (cv::getGaussianKernel allocates). The box filter's are all 1 (a product with 1 is exact, so
// the mean is the plain sum over the valid neighbours divided by their count); the Gaussian's
// are OpenCV's 1-D kernel, applied along both axes as cv::GaussianBlur with sigma_y = sigma_x.
void UpdateWeights(const SmoothingOptions& options, SmoothingScratch* scratch) {
  const int k = options.kernel;
  const bool gaussian = options.kind == SmoothingOptions::Kind::kGaussian;
  const double sigma = gaussian ? options.gaussian_sigma_px : 0.0;
  if (scratch->weights_kind == options.kind && scratch->weights_kernel == k &&
      scratch->weights_sigma_px == sigma) {
    return;
  }
  scratch->weights.fill(0.0f);
  if (gaussian) {
    const cv::Mat g = cv::getGaussianKernel(k, sigma, CV_32F);
    for (int t = 0; t < k; ++t) scratch->weights[t] = g.at<float>(t);
  } else {
    std::fill(scratch->weights.begin(), scratch->weights.begin() + k, 1.0f);
  }
  scratch->weights_kind = options.kind;
  scratch->weights_kernel = k;
  scratch->weights_sigma_px = sigma;
}

// The validity mask of one pixel, all ones or all zeros: finite distance and dL within the
// threshold. Both comparisons are false for NaN: a NaN distance or dL is not valid, nor is +-inf.
inline uint32_t ValidMask(float d, float dl, float dl_threshold_m) {
  return -static_cast<uint32_t>((std::abs(d) < kInfinity) & (dl <= dl_threshold_m));
}

// The valid distances of the image, NaN elsewhere, into the middle of scratch->padded, whose
// border of `radius` pixels is NaN: from there on a neighbour is valid if and only if it is not
// NaN, inside the image or out.
void FillPadded(const cv::Mat_<float>& distance_m, const cv::Mat_<float>& dl_m,
                float dl_threshold_m, int radius, SmoothingScratch* scratch) {
  const cv::Size size(distance_m.cols + 2 * radius, distance_m.rows + 2 * radius);
  // The border is written only here, so it is set again whenever the layout changes: one padded
  // size can have two radii (12 x 12 with 3 x 3 and 10 x 10 with 5 x 5).
  if (scratch->padded.size() != size || scratch->padded_radius != radius) {
    scratch->padded.create(size);
    scratch->padded.setTo(kNaNf);
    scratch->padded_radius = radius;
  }
  for (int v = 0; v < distance_m.rows; ++v) {
    const float* d = distance_m[v];
    const float* dl = dl_m[v];
    float* p = scratch->padded[v + radius] + radius;
    for (int u = 0; u < distance_m.cols; ++u) {
      p[u] = BitSelect(ValidMask(d[u], dl[u], dl_threshold_m), d[u], kNaNf);
    }
  }
}

// The buffers of the separable filter for this image size and radius. The zero borders are
// written only here, so they are set again whenever the layout changes: one padded size can
// have two radii, as for the median's buffer.
void SizeSeparableBuffers(cv::Size size, int radius, SmoothingScratch* scratch) {
  const cv::Size row(size.width + 2 * radius, 1);
  const cv::Size sums(size.width, size.height + 2 * radius);
  if (scratch->row_dm.size() != row || scratch->sum_dm.size() != sums ||
      scratch->sums_radius != radius) {
    for (cv::Mat_<float>* m : {&scratch->row_dm, &scratch->row_m}) {
      m->create(row);
      m->setTo(0.0f);
    }
    for (cv::Mat_<float>* m : {&scratch->sum_dm, &scratch->sum_m}) {
      m->create(sums);
      m->setTo(0.0f);
    }
    scratch->sums_radius = radius;
  }
}

// One output row of the vertical pass: the filter of the k rows of horizontal sums from h_dm and
// h_m on (`stride` floats apart), their quotient where the pixel is valid, its input elsewhere.
// The sums are scratch, never the input or the output, and restrict says so: otherwise the
// compiler would have to check each of the 2 k rows against the output at run time, more checks
// than it is willing to emit, and would not vectorise. o may be d.
template <int kKernel, bool kBox>
inline void VerticalRow(const float* __restrict h_dm, const float* __restrict h_m, int stride,
                        const std::array<float, kKernel>& w, const float* d, const float* dl,
                        float dl_threshold_m, int cols, float* o, float* __restrict den_out) {
  for (int u = 0; u < cols; ++u) {
    float num = 0.0f;
    float den = 0.0f;
#pragma GCC unroll 7
    for (int t = 0; t < kKernel; ++t) {
      num += kBox ? h_dm[t * stride + u] : w[t] * h_dm[t * stride + u];
      den += kBox ? h_m[t * stride + u] : w[t] * h_m[t * stride + u];
    }
    // A valid pixel always counts itself, so its den is positive; an invalid one keeps its input
    // value.
    o[u] = BitSelect(ValidMask(d[u], dl[u], dl_threshold_m), num / den, d[u]);
    den_out[u] = den;
  }
}

// With an edge gate (edge_fraction > 0), a neighbour whose distance differs from the pixel's
// reference by more than edge_fraction of it is left out like an invalid one (a bilateral filter
// whose range kernel is a box, Lee's sigma filter), so that a depth edge is not smeared: a thin
// leg's range would otherwise spread into the floor behind it and the floor's into the leg, and
// both would read between them, where nothing is. The reference is the median of the valid 3 x 3
// around the pixel, not its own reading, so that a noisy pixel (a black surface) is not cut off
// from its like neighbours by its own noise; but a pixel nearer than the gate below that median
// is its own reference: the corner of an object or a structure one pixel wide, a minority of its
// 3 x 3, is kept near (the safe side), never taken for noise in the floor behind it. A window
// the gate cut takes the mean of what it kept, or the plane through it as above.
float GateReference(const float* c, int stride, float gate) {
  std::array<float, 9> x;
  int n = 0;
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      const float d = c[dy * stride + dx];
      if (!std::isnan(d)) x[n++] = d;
    }
  }
  std::nth_element(x.begin(), x.begin() + n / 2, x.begin() + n);  // n >= 1: c is valid
  const float median = x[n / 2];
  return *c < median - gate * median ? *c : median;
}

// Whether the gate around `reference` leaves out a valid neighbour of the window at c.
bool GateCuts(const float* c, int stride, int radius, float reference, float limit) {
  for (int dy = -radius; dy <= radius; ++dy) {
    for (int dx = -radius; dx <= radius; ++dx) {
      if (std::abs(c[dy * stride + dx] - reference) > limit) return true;  // false for NaN
    }
  }
  return false;
}

// Recomputes, for the valid pixels whose window was cut (den below the full window's weight:
// the image border or an invalid neighbour), the filter as a local plane: the weighted
// least-squares fit d = a + b dx + c dy over the valid neighbours, evaluated at the pixel (a),
// clamped to the smallest and largest of their distances. On a floor the range grows steadily
// from row to row, and a one-sided mean pulls the pixel toward its nearer (or farther) side: at
// the far edge of the view the 5 x 5 mean read 2 cm short, which a 1 cm RANSAC band calls an
// obstacle. A plane follows any linear gradient, so the cut windows are as unbiased as the full
// ones (where the full, symmetric window's mean is the same plane's value); where the
// neighbours are too few or in a line to fix a plane, the mean stays. With edge_fraction, also
// the pixels whose window the edge gate (above) cut, over the neighbours it kept. `padded` holds
// the valid input distances, NaN elsewhere and in its border of kKernel / 2.
constexpr double kMaxNoiseRatio = 3.0;
constexpr float kMaxCutShare = 0.1f;

template <int kKernel, bool kBox>
void PlaneFitCutWindows(const cv::Mat_<float>& padded, const cv::Mat_<float>& den,
                        const std::array<float, kKernel>& w, float full_den, float edge_fraction,
                        cv::Mat_<float>* out) {
  constexpr int kRadius = kKernel / 2;
  const int stride = static_cast<int>(padded.step1());
  for (int v = 0; v < den.rows; ++v) {
    const float* den_row = den[v];
    float* o = (*out)[v];
    for (int u = 0; u < den.cols; ++u) {
      const float* c = padded[v + kRadius] + kRadius + u;
      if (std::isnan(*c)) continue;
      const float reference = edge_fraction > 0.0f ? GateReference(c, stride, edge_fraction) : *c;
      float limit = edge_fraction * std::abs(reference);
      const bool gated = edge_fraction > 0.0f && GateCuts(c, stride, kRadius, reference, limit);
      if (den_row[u] >= full_den && !gated) continue;
      if (!gated) limit = kInfinity;
      // Moments of the weights and of the distances (relative to the pixel's, for precision).
      double s = 0, sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0, sd = 0, sxd = 0, syd = 0;
      float lo = *c;
      float hi = *c;
      for (int dy = -kRadius; dy <= kRadius; ++dy) {
        for (int dx = -kRadius; dx <= kRadius; ++dx) {
          const float d = c[dy * stride + dx];
          if (!(std::abs(d - reference) <= limit)) continue;  // NaN: invalid; beyond the gate
          const double weight = kBox ? 1.0 : double{w[dy + kRadius]} * w[dx + kRadius];
          const double r = d - *c;
          s += weight;
          sx += weight * dx;
          sy += weight * dy;
          sxx += weight * dx * dx;
          syy += weight * dy * dy;
          sxy += weight * dx * dy;
          sd += weight * r;
          sxd += weight * dx * r;
          syd += weight * dy * r;
          lo = std::min(lo, d);
          hi = std::max(hi, d);
        }
      }
      if (gated) o[u] = static_cast<float>(*c + sd / s);  // the kept neighbours' mean
      if (gated && s >= full_den) continue;  // the gate left the window nearly whole: its mean
      // Solve [s sx sy; sx sxx sxy; sy sxy syy] (a b c)' = (sd sxd syd)' for a by Cramer's rule.
      const double det =
          s * (sxx * syy - sxy * sxy) - sx * (sx * syy - sxy * sy) + sy * (sx * sxy - sxx * sy);
      if (!(std::abs(det) > 1e-6 * s * s * s)) continue;  // degenerate: keep the mean
      // The plane's value at the pixel has (sxx syy - sxy^2) / det times the variance of one
      // reading (for equal weights), the mean 1 / s times: an extrapolation from a lopsided
      // window (an image corner, a pixel between holes) can be several times noisier than the
      // mean. Beyond kMaxNoiseRatio times, keep the mean and its bias.
      const double plane_variance = (sxx * syy - sxy * sxy) / det;
      if (plane_variance * s > kMaxNoiseRatio) continue;
      const double det_a = sd * (sxx * syy - sxy * sxy) - sx * (sxd * syy - sxy * syd) +
                           sy * (sxd * sxy - sxx * syd);
      const float plane = static_cast<float>(*c + det_a / det);
      o[u] = std::clamp(plane, lo, hi);
    }
  }
}

// The normalised convolution (K * (d * m)) / (K * m) as two 1-D passes, K = w w^T: first, per
// row, d * m and m into the zero-bordered row buffers and their horizontal sums into the middle
// rows of sum_dm / sum_m; then, per row, the vertical sums over those, where the zero rows
// above and below stand for the pixels outside the image. Each loop runs along a row with the
// taps unrolled at compile time and addressed from one pointer per buffer, so that it
// vectorises; masking is on the bits, branch-free. The box filter's weights are all 1 and need
// no product. All sums are taken before *out is written, and the last pass reads pixel (v, u)
// of the input before it writes that of *out, so *out may be distance_m itself.
template <int kKernel, bool kBox>
void SeparableMean(const cv::Mat_<float>& distance_m, const cv::Mat_<float>& dl_m,
                   float dl_threshold_m, float edge_fraction, SmoothingScratch* scratch,
                   cv::Mat_<float>* out) {
  constexpr int kRadius = kKernel / 2;
  const int rows = distance_m.rows;
  const int cols = distance_m.cols;
  SizeSeparableBuffers(distance_m.size(), kRadius, scratch);
  // For the cut windows, taken before *out is written (it may be distance_m).
  FillPadded(distance_m, dl_m, dl_threshold_m, kRadius, scratch);
  scratch->den.create(distance_m.size());
  std::array<float, kKernel> w;
  std::copy(scratch->weights.begin(), scratch->weights.begin() + kKernel, w.begin());
  float* row_dm = scratch->row_dm[0] + kRadius;
  float* row_m = scratch->row_m[0] + kRadius;
  const float* taps_dm = scratch->row_dm[0];  // the window of pixel u starts at taps[u]
  const float* taps_m = scratch->row_m[0];
  for (int v = 0; v < rows; ++v) {
    const float* d = distance_m[v];
    const float* dl = dl_m[v];
    for (int u = 0; u < cols; ++u) {
      const uint32_t mask = ValidMask(d[u], dl[u], dl_threshold_m);
      row_dm[u] = MaskFloat(mask, d[u]);
      row_m[u] = MaskFloat(mask, 1.0f);
    }
    float* h_dm = scratch->sum_dm[v + kRadius];
    float* h_m = scratch->sum_m[v + kRadius];
    for (int u = 0; u < cols; ++u) {
      float s_dm = 0.0f;
      float s_m = 0.0f;
#pragma GCC unroll 7
      for (int t = 0; t < kKernel; ++t) {
        s_dm += kBox ? taps_dm[u + t] : w[t] * taps_dm[u + t];
        s_m += kBox ? taps_m[u + t] : w[t] * taps_m[u + t];
      }
      h_dm[u] = s_dm;
      h_m[u] = s_m;
    }
  }
  const int stride = static_cast<int>(scratch->sum_dm.step1());  // the same for sum_m
  for (int v = 0; v < rows; ++v) {
    // The window of row v starts at image row v - r, padded row v.
    VerticalRow<kKernel, kBox>(scratch->sum_dm[v], scratch->sum_m[v], stride, w, distance_m[v],
                               dl_m[v], dl_threshold_m, cols, (*out)[v], scratch->den[v]);
  }
  float w_sum = 0.0f;
  for (float x : w) w_sum += x;
  // Windows that lost at most kMaxCutShare of their weight keep the mean: its pull toward one
  // side is at most that share of the window's reach (at 10 %, under 4 mm at the far edge of the
  // default view, where the floor's range grows 2 cm per row), and an isolated unreliable pixel
  // would otherwise send its 24 neighbours through the plane fit.
  const float full_den = w_sum * w_sum * (1.0f - kMaxCutShare);
  PlaneFitCutWindows<kKernel, kBox>(scratch->padded, scratch->den, w, full_den, edge_fraction, out);
}

// A selection network for the median: Batcher's odd-even merge sort (1968) on kN wires, in its
// common iterative form, restricted to the first kN wires (exact: it is the network of the next
// power of two with +inf on the wires above), then pruned backwards to the operations the middle
// wire depends on; where only one output of a comparator is used, it is a single min or max.
// 24 operations for 3 x 3, 113 for 5 x 5, 319 for 7 x 7 (the best known median networks for 9
// and 25 have 19 and 99). When written, checked exhaustively with 0/1 inputs for 9 and 25 wires
// (the 0/1 principle) and against std::nth_element on random inputs for 49; the tests compare
// the filter with a brute-force median. Computed at compile time.
struct CompareOp {
  uint8_t a = 0, b = 0;  // a < b: the smaller value goes to a, the larger to b
  enum Kind : uint8_t { kBoth, kMinOnly, kMaxOnly } kind = kBoth;
};

template <int kN>
struct MedianNetwork {
  // Batcher's network has (p^2 - p + 4) 2^(p-2) - 1 comparators for 2^p wires: 543 for 64.
  std::array<CompareOp, 600> ops{};
  int count = 0;
};

template <int kN>
constexpr MedianNetwork<kN> MakeMedianNetwork() {
  std::array<std::pair<int, int>, 600> sort{};
  int sort_count = 0;
  for (int p = 1; p < kN; p *= 2) {
    for (int k = p; k >= 1; k /= 2) {
      for (int j = k % p; j + k < kN; j += 2 * k) {
        for (int i = 0; i < std::min(k, kN - j - k); ++i) {
          if ((i + j) / (2 * p) == (i + j + k) / (2 * p)) sort[sort_count++] = {i + j, i + j + k};
        }
      }
    }
  }
  // Backwards from the output: a comparator matters if one of its outputs is needed, and then
  // both of its inputs are.
  std::array<bool, kN> needed{};
  needed[kN / 2] = true;
  std::array<CompareOp, 600> reversed{};
  int count = 0;
  for (int c = sort_count - 1; c >= 0; --c) {
    const auto [a, b] = sort[c];
    if (!needed[a] && !needed[b]) continue;
    CompareOp op;
    op.a = static_cast<uint8_t>(a);
    op.b = static_cast<uint8_t>(b);
    op.kind = needed[a] && needed[b] ? CompareOp::kBoth
                                     : (needed[a] ? CompareOp::kMinOnly : CompareOp::kMaxOnly);
    reversed[count++] = op;
    needed[a] = needed[b] = true;
  }
  MedianNetwork<kN> net;
  for (int c = 0; c < count; ++c) net.ops[c] = reversed[count - 1 - c];
  net.count = count;
  return net;
}

template <int kN>
inline constexpr MedianNetwork<kN> kMedianNetwork = MakeMedianNetwork<kN>();

// Operation kOp of the network on the window values x; unrolled at compile time, so that x stays
// in registers and the pixel loop around it vectorises.
template <int kN, int kOp>
[[gnu::always_inline]] inline void ApplyOp(float* x) {
  constexpr CompareOp op = kMedianNetwork<kN>.ops[kOp];
  const float lo = std::min(x[op.a], x[op.b]);
  const float hi = std::max(x[op.a], x[op.b]);
  if constexpr (op.kind != CompareOp::kMaxOnly) x[op.a] = lo;
  if constexpr (op.kind != CompareOp::kMinOnly) x[op.b] = hi;
}

template <int kN, size_t... kOps>
[[gnu::always_inline]] inline void ApplyNetwork(float* x, std::index_sequence<kOps...>) {
  (ApplyOp<kN, static_cast<int>(kOps)>(x), ...);
}

// Median of the valid neighbours per valid pixel, by the
// network above. The network always takes the middle of all k^2 window values; invalid
// neighbours are replaced by -inf and +inf in turn (the first by -inf), which leaves the middle
// at the median of the valid values when their count is odd, and at the lower of the two middle
// ones when it is even: of m invalid values, ceil(m / 2) go below all valid ones and floor(m / 2)
// above them.
template <int kKernel>
void MaskedMedian(const cv::Mat_<float>& distance_m, const SmoothingScratch& scratch,
                  cv::Mat_<float>* out) {
  constexpr int kN = kKernel * kKernel;
  constexpr int kRadius = kKernel / 2;
  const size_t stride = scratch.padded.step1();
  for (int v = 0; v < distance_m.rows; ++v) {
    const float* window = scratch.padded[v];  // top-left of the window of pixel (v, 0)
    const float* centre = scratch.padded[v + kRadius] + kRadius;
    const float* in = distance_m[v];
    float* o = (*out)[v];
    for (int u = 0; u < distance_m.cols; ++u) {
      float x[kN];
      uint32_t invalid_count = 0;
#pragma GCC unroll 49
      for (int t = 0; t < kN; ++t) {
        const float p = window[(t / kKernel) * stride + t % kKernel + u];
        const bool invalid = p != p;
        const float fill =
            BitSelect(-static_cast<uint32_t>(invalid_count & 1u), kInfinity, -kInfinity);
        x[t] = BitSelect(-static_cast<uint32_t>(invalid), fill, p);
        invalid_count += invalid;
      }
      ApplyNetwork<kN>(x, std::make_index_sequence<kMedianNetwork<kN>.count>());
      const bool valid = centre[u] == centre[u];
      o[u] = BitSelect(-static_cast<uint32_t>(valid), x[kN / 2], in[u]);
    }
  }
}

}  // namespace

void SmoothingOptions::Describe(OptionVisitor& v) {
  static const char* const kKinds[] = {"off", "mean", "gaussian", "median"};
  v.Enum("kind", kind, kKinds, "filter of the distance image over valid pixels (thesis 3.3)");
  v.Int("kernel", kernel, 3, 7, "px", "side of the square window: 3, 5 or 7");
  v.Rule(kernel % 2 == 1, "kernel", "must be 3, 5 or 7");
  v.Number("gaussian_sigma_px", gaussian_sigma_px, 0.0, kMaxSigma, unit::kPixels,
           "sd of the Gaussian; 0 = OpenCV's default for the kernel");
  v.Number("edge_fraction", edge_fraction, 0.0, kMaxEdgeFraction, unit::kNone,
           "neighbours beyond this share of a pixel's 3 x 3 median are left out of its mean "
           "(depth edges kept); 0 = off; mean and gaussian only");
  v.Rule(edge_fraction == 0.0 || kind == Kind::kMean || kind == Kind::kGaussian, "edge_fraction",
         "applies to the mean and the gaussian only (0 with off or median)");
  v.Number("mixed_fraction", mixed_fraction, 0.0, kMaxMixedFraction, unit::kNone,
           "a pixel between two neighbours, this share of its distance from each, takes the "
           "nearer one's distance; 0 = off; mean and gaussian only");
  v.Rule(mixed_fraction == 0.0 || mixed_fraction >= kMinMixedFraction, "mixed_fraction",
         "must be 0 (off) or at least 0.005");
  v.Rule(mixed_fraction == 0.0 || kind == Kind::kMean || kind == Kind::kGaussian, "mixed_fraction",
         "applies to the mean and the gaussian only (0 with off or median)");
}

std::string SmoothingOptions::Validate() const { return ValidateOptions(*this, "smoothing"); }

const char* KindName(SmoothingOptions::Kind kind) {
  switch (kind) {
    case SmoothingOptions::Kind::kOff:
      return "off";
    case SmoothingOptions::Kind::kMean:
      return "mean";
    case SmoothingOptions::Kind::kGaussian:
      return "gaussian";
    case SmoothingOptions::Kind::kMedian:
      return "median";
  }
  return "unknown";
}

bool ParseKind(const std::string& name, SmoothingOptions::Kind* kind) {
  for (const SmoothingOptions::Kind k :
       {SmoothingOptions::Kind::kOff, SmoothingOptions::Kind::kMean,
        SmoothingOptions::Kind::kGaussian, SmoothingOptions::Kind::kMedian}) {
    if (name == KindName(k)) {
      *kind = k;
      return true;
    }
  }
  return false;
}

int SnapMixedPixels(const cv::Mat_<float>& distance_m, const cv::Mat_<float>& dl_m,
                    double dl_threshold_m, double mixed_fraction, cv::Mat_<float>* out) {
  CV_Assert(dl_m.size() == distance_m.size() && out != &distance_m);
  distance_m.copyTo(*out);
  const float dl_threshold = static_cast<float>(dl_threshold_m);
  const float share = static_cast<float>(mixed_fraction);
  // The valid distance, NaN elsewhere: every comparison with NaN is false.
  const auto valid = [&](int v, int u) {
    return BitSelect(ValidMask(distance_m(v, u), dl_m(v, u), dl_threshold), distance_m(v, u),
                     kNaNf);
  };
  // The nearer of a and b if d lies between them, more than `jump` from each; NaN otherwise.
  const auto nearer_if_between = [](float a, float d, float b, float jump) {
    const bool between = ((d - a > jump) && (b - d > jump)) || ((a - d > jump) && (d - b > jump));
    return between ? std::min(a, b) : kNaNf;
  };
  int changed = 0;
  for (int v = 1; v + 1 < distance_m.rows; ++v) {
    for (int u = 1; u + 1 < distance_m.cols; ++u) {
      const float d = valid(v, u);
      const float jump = share * d;
      const float along_row = nearer_if_between(valid(v, u - 1), d, valid(v, u + 1), jump);
      const float along_column = nearer_if_between(valid(v - 1, u), d, valid(v + 1, u), jump);
      const float nearer = std::fmin(along_row, along_column);  // NaN only if neither
      if (!std::isnan(nearer)) {
        (*out)(v, u) = nearer;
        ++changed;
      }
    }
  }
  return changed;
}

void SmoothDistance(const cv::Mat_<float>& distance_m, const cv::Mat_<float>& dl_m,
                    double dl_threshold_m, const SmoothingOptions& options,
                    SmoothingScratch* scratch, cv::Mat_<float>* out) {
  CV_Assert(dl_m.size() == distance_m.size() && KernelSupported(options.kernel));
  if (options.kind == SmoothingOptions::Kind::kOff) {
    distance_m.copyTo(*out);
    return;
  }
  if (options.mixed_fraction > 0.0) {
    SnapMixedPixels(distance_m, dl_m, dl_threshold_m, options.mixed_fraction, &scratch->snapped);
    SmoothingOptions rest = options;
    rest.mixed_fraction = 0.0;
    SmoothDistance(scratch->snapped, dl_m, dl_threshold_m, rest, scratch, out);
    return;
  }
  const float dl_threshold = static_cast<float>(dl_threshold_m);
  if (options.kind == SmoothingOptions::Kind::kMedian) {
    // The padded copy is taken before *out is written, so *out may be distance_m itself.
    FillPadded(distance_m, dl_m, dl_threshold, options.kernel / 2, scratch);
    out->create(distance_m.size());
    if (options.kernel == 3) MaskedMedian<3>(distance_m, *scratch, out);
    if (options.kernel == 5) MaskedMedian<5>(distance_m, *scratch, out);
    if (options.kernel == 7) MaskedMedian<7>(distance_m, *scratch, out);
    return;
  }
  UpdateWeights(options, scratch);
  out->create(distance_m.size());  // a no-op in place: distance_m has that size
  const bool box = options.kind == SmoothingOptions::Kind::kMean;
  const float edge = static_cast<float>(options.edge_fraction);
  if (options.kernel == 3) {
    box ? SeparableMean<3, true>(distance_m, dl_m, dl_threshold, edge, scratch, out)
        : SeparableMean<3, false>(distance_m, dl_m, dl_threshold, edge, scratch, out);
  }
  if (options.kernel == 5) {
    box ? SeparableMean<5, true>(distance_m, dl_m, dl_threshold, edge, scratch, out)
        : SeparableMean<5, false>(distance_m, dl_m, dl_threshold, edge, scratch, out);
  }
  if (options.kernel == 7) {
    box ? SeparableMean<7, true>(distance_m, dl_m, dl_threshold, edge, scratch, out)
        : SeparableMean<7, false>(distance_m, dl_m, dl_threshold, edge, scratch, out);
  }
}

}  // namespace tofguard::nodes
