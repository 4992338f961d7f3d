#include "nodes/smoothing.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "core/types.h"

namespace tofguard::nodes {
namespace {

using Kind = SmoothingOptions::Kind;

constexpr double kThreshold_m = 0.4;  // dL threshold
constexpr float kReliable = 0.1f;     // a dL below it
constexpr float kWeak = 1.0f;         // a dL above it

cv::Mat_<float> Image(int rows, int cols, std::initializer_list<float> values) {
  cv::Mat_<float> m(rows, cols);
  auto it = values.begin();
  for (int v = 0; v < rows; ++v) {
    for (int u = 0; u < cols; ++u) m(v, u) = *it++;
  }
  return m;
}

SmoothingOptions Options(Kind kind, int kernel) {
  SmoothingOptions o;
  o.kind = kind;
  o.kernel = kernel;
  return o;
}

cv::Mat_<float> Smooth(const cv::Mat_<float>& d, const cv::Mat_<float>& dl,
                       const SmoothingOptions& options) {
  SmoothingScratch scratch;
  cv::Mat_<float> out;
  SmoothDistance(d, dl, kThreshold_m, options, &scratch, &out);
  return out;
}

cv::Mat_<float> AllReliable(const cv::Mat_<float>& d) {
  return cv::Mat_<float>(d.size(), kReliable);
}

const Kind kFilters[] = {Kind::kMean, Kind::kGaussian, Kind::kMedian};
const int kKernels[] = {3, 5, 7};

TEST(SmoothingTest, AHoleStaysAHole) {
  const cv::Mat_<float> d = Image(3, 3,
                                  {1.00f, 1.01f, 0.99f,  //
                                   1.02f, kNaN, 1.00f,   //
                                   0.98f, 1.00f, 1.01f});
  for (const Kind kind : kFilters) {
    for (const int k : kKernels) {
      const cv::Mat_<float> out = Smooth(d, AllReliable(d), Options(kind, k));
      EXPECT_TRUE(std::isnan(out(1, 1))) << KindName(kind) << " " << k;
      for (int i = 0; i < 9; ++i) {
        if (i != 4) {
          EXPECT_FALSE(std::isnan(out(i / 3, i % 3))) << KindName(kind) << " " << k;
        }
      }
    }
  }
}

TEST(SmoothingTest, AValidPixelNextToAHoleIsComputedFromItsValidNeighboursOnly) {
  // The top-left pixel's 3 x 3 window holds, inside the image, itself, a hole and two valid
  // neighbours: 1.00 and 1.04 around 1.02 on the diagonal, 1.02 below it. The window is cut, so
  // the pixel is the plane through the valid neighbours at the pixel, within their range.
  const cv::Mat_<float> d = Image(3, 3,
                                  {1.00f, kNaN, 1.20f,   //
                                   1.02f, 1.04f, 1.20f,  //
                                   1.20f, 1.20f, 1.20f});
  const cv::Mat_<float> out = Smooth(d, AllReliable(d), Options(Kind::kMean, 3));
  EXPECT_GE(out(0, 0), 1.00f);
  EXPECT_LE(out(0, 0), 1.04f);
  EXPECT_TRUE(std::isnan(out(0, 1)));
}

// On a floor the range grows steadily across the image. A mean over a window cut by the image
// border or a hole would pull the pixel toward one side of that gradient; a 1 cm RANSAC band
// then sees the bias as an obstacle. Windows cut by the border follow the gradient exactly;
// next to a small hole (at most 10 % of the window's weight missing) the mean stays, and its
// pull is at most that share of the window's reach times the gradient.
TEST(SmoothingTest, CutWindowsAtBordersAndHolesFollowALinearGradient) {
  cv::Mat_<float> d(12, 16);
  for (int v = 0; v < d.rows; ++v) {
    for (int u = 0; u < d.cols; ++u) d(v, u) = 0.6f + 0.02f * v + 0.005f * u;
  }
  d(5, 7) = kNaN;
  d(6, 7) = kNaN;
  for (const Kind kind : {Kind::kMean, Kind::kGaussian}) {
    for (const int k : kKernels) {
      const cv::Mat_<float> out = Smooth(d, AllReliable(d), Options(kind, k));
      for (int v = 0; v < d.rows; ++v) {
        for (int u = 0; u < d.cols; ++u) {
          if (std::isnan(d(v, u))) {
            EXPECT_TRUE(std::isnan(out(v, u)));
            continue;
          }
          // Where the lopsided window would make the plane too noisy (image corners for the
          // larger kernels) the mean stays; everywhere else at most the small pull below.
          const bool corner =
              (v < k / 2 || v >= d.rows - k / 2) && (u < k / 2 || u >= d.cols - k / 2);
          // A window that lost at most 10 % of its weight keeps the mean, whose pull is then at
          // most 0.1 / 0.9 of the window's reach (k / 2 rows) times the 2 cm per row. A
          // one-sided mean at the border would be off by a whole row or more (2 cm).
          const float tolerance = 0.1f / 0.9f * (k / 2) * 0.02f + 2e-5f;
          if (!corner) {
            EXPECT_NEAR(out(v, u), d(v, u), tolerance)
                << KindName(kind) << " " << k << " at " << v << ", " << u;
          }
        }
      }
    }
  }
}

TEST(SmoothingTest, AnUnreliablePixelDoesNotInfluenceItsNeighboursAndKeepsItsRawValue) {
  // The centre reads 1.06 but its dL is above the threshold: its neighbours average without it
  // (all 1.00), and it keeps 1.06 for the floor step's drop rule.
  cv::Mat_<float> d(3, 3, 1.00f);
  d(1, 1) = 1.06f;
  cv::Mat_<float> dl = AllReliable(d);
  dl(1, 1) = kWeak;
  for (const Kind kind : kFilters) {
    const cv::Mat_<float> out = Smooth(d, dl, Options(kind, 3));
    EXPECT_EQ(out(1, 1), 1.06f) << KindName(kind);
    for (int i = 0; i < 9; ++i) {
      if (i != 4) {
        EXPECT_NEAR(out(i / 3, i % 3), 1.00f, 1e-6) << KindName(kind) << " " << i;
      }
    }
  }
}

TEST(SmoothingTest, ANaNUncertaintyIsNotValid) {
  cv::Mat_<float> d(3, 3, 1.00f);
  d(1, 1) = 1.06f;
  cv::Mat_<float> dl = AllReliable(d);
  dl(1, 1) = kNaN;
  const cv::Mat_<float> out = Smooth(d, dl, Options(Kind::kMean, 3));
  EXPECT_EQ(out(1, 1), 1.06f);
  EXPECT_NEAR(out(0, 0), 1.00f, 1e-6);
}

TEST(SmoothingTest, InfiniteDistancesAreNotValidAndStayAsTheyAre) {
  cv::Mat_<float> d(3, 3, 1.00f);
  d(0, 0) = kInf;
  const cv::Mat_<float> out = Smooth(d, AllReliable(d), Options(Kind::kMean, 3));
  EXPECT_EQ(out(0, 0), kInf);
  EXPECT_NEAR(out(1, 1), 1.00f, 1e-6);
}

// The smallest and largest valid distance in the k x k window around (v, u), inside the image.
std::pair<float, float> LocalRange(const cv::Mat_<float>& d, const cv::Mat_<float>& dl, int v,
                                   int u, int k) {
  float lo = kInf, hi = -kInf;
  for (int y = std::max(0, v - k / 2); y <= std::min(d.rows - 1, v + k / 2); ++y) {
    for (int x = std::max(0, u - k / 2); x <= std::min(d.cols - 1, u + k / 2); ++x) {
      if (std::isfinite(d(y, x)) && dl(y, x) <= kThreshold_m) {
        lo = std::min(lo, d(y, x));
        hi = std::max(hi, d(y, x));
      }
    }
  }
  return {lo, hi};
}

TEST(SmoothingTest, NeverMovesAValidPixelByMoreThanTheSpreadOfItsValidNeighbours) {
  // Random depth images with steps, noise, holes and weak pixels; every filter and kernel
  // size. A valid pixel's output is a weighted mean or a median of valid distances of
  // its window, itself included: within [min, max] of them, so it moves by at most max - min.
  // Invalid pixels keep their input bit for bit.
  cv::RNG rng(2009);
  for (int trial = 0; trial < 20; ++trial) {
    const int rows = rng.uniform(1, 12);
    const int cols = rng.uniform(1, 16);
    cv::Mat_<float> d(rows, cols), dl(rows, cols);
    for (int v = 0; v < rows; ++v) {
      for (int u = 0; u < cols; ++u) {
        const double base = u < cols / 2 ? 0.5 : 1.2;  // a near object beside far floor
        d(v, u) = static_cast<float>(base * (1.0 + rng.gaussian(0.05)));
        const double p = rng.uniform(0.0, 1.0);
        if (p < 0.1) d(v, u) = kNaN;
        if (p > 0.97) d(v, u) = static_cast<float>(rng.uniform(0.1, 5.0));  // a flying pixel
        dl(v, u) = rng.uniform(0.0, 1.0) < 0.1 ? kWeak : kReliable;
      }
    }
    for (const Kind kind : kFilters) {
      for (const int k : kKernels) {
        const cv::Mat_<float> out = Smooth(d, dl, Options(kind, k));
        for (int v = 0; v < rows; ++v) {
          for (int u = 0; u < cols; ++u) {
            const bool valid = std::isfinite(d(v, u)) && dl(v, u) <= kThreshold_m;
            if (!valid) {
              EXPECT_TRUE(std::isnan(d(v, u)) ? std::isnan(out(v, u)) : out(v, u) == d(v, u));
              continue;
            }
            const auto [lo, hi] = LocalRange(d, dl, v, u, k);
            EXPECT_GE(out(v, u), lo - 1e-6f * hi) << KindName(kind) << " " << k;
            EXPECT_LE(out(v, u), hi + 1e-6f * hi) << KindName(kind) << " " << k;
            EXPECT_LE(std::abs(out(v, u) - d(v, u)), (hi - lo) * (1.0f + 1e-5f) + 1e-6f);
          }
        }
      }
    }
  }
}

TEST(SmoothingTest, Mean5x5OnANoisyFlatImageCutsTheNoiseByAFactorOfFive) {
  // White noise, 1 cm sd at 1 m: the mean of 25 independent readings
  // has sd 1 / sqrt(25) = 1/5 of one. Measured away from the 2-pixel border, where the window is
  // cut short.
  cv::RNG rng(62);
  cv::Mat_<float> d(48, 64);
  for (float& x : d) x = static_cast<float>(1.0 + rng.gaussian(0.01));
  const cv::Mat_<float> out = Smooth(d, AllReliable(d), Options(Kind::kMean, 5));
  const cv::Rect inner(2, 2, 60, 44);
  cv::Scalar mean_in, sd_in, mean_out, sd_out;
  cv::meanStdDev(d(inner), mean_in, sd_in);
  cv::meanStdDev(out(inner), mean_out, sd_out);
  EXPECT_NEAR(mean_out[0], mean_in[0], 1e-3);
  EXPECT_NEAR(sd_in[0] / sd_out[0], 5.0, 0.5);
}

TEST(SmoothingTest, MeanAveragesAnIsolatedShortReadingIntoTheFloorAroundIt) {
  // Far floor at 2.0 m with one noisy pixel 8 % short: the 5 x 5 mean gives it
  // (24 * 2.0 + 1.84) / 25 = 1.9936 m, 0.3 % short, no longer an obstacle; its neighbours move
  // by a twenty-fifth of the error or less.
  cv::Mat_<float> d(7, 7, 2.0f);
  d(3, 3) = 1.84f;
  const cv::Mat_<float> out = Smooth(d, AllReliable(d), Options(Kind::kMean, 5));
  EXPECT_NEAR(out(3, 3), 1.9936f, 1e-5);
  EXPECT_NEAR(out(3, 4), 1.9936f, 1e-5);  // the same 25 pixels, the outlier among them
  EXPECT_NEAR(out(0, 0), 2.0f, 1e-6);     // out of its reach
}

TEST(SmoothingTest, MedianRemovesASingleSpike) {
  for (const int k : kKernels) {
    cv::Mat_<float> d(7, 7, 1.00f);
    d(3, 3) = 2.50f;  // a flying pixel
    d(0, 6) = 0.30f;  // and one in a corner, where the window is cut short
    const cv::Mat_<float> out = Smooth(d, AllReliable(d), Options(Kind::kMedian, k));
    EXPECT_EQ(out(3, 3), 1.00f) << k;
    EXPECT_EQ(out(0, 6), 1.00f) << k;
    EXPECT_EQ(out(3, 4), 1.00f) << k;
  }
}

TEST(SmoothingTest, MedianOfAnEvenCountIsTheLowerOfTheTwoMiddleValues) {
  // The corner's 3 x 3 window holds four pixels inside the image: 1.0, 1.1, 1.2, 1.4 -> 1.1.
  const cv::Mat_<float> d = Image(2, 2, {1.0f, 1.1f, 1.4f, 1.2f});
  const cv::Mat_<float> out = Smooth(d, AllReliable(d), Options(Kind::kMedian, 3));
  EXPECT_EQ(out(0, 0), 1.1f);
}

// The median the header specifies, by brute force: the lower middle of the valid distances in
// the k x k window inside the image.
float ReferenceMedian(const cv::Mat_<float>& d, const cv::Mat_<float>& dl, int v, int u, int k) {
  std::vector<float> values;
  for (int y = std::max(0, v - k / 2); y <= std::min(d.rows - 1, v + k / 2); ++y) {
    for (int x = std::max(0, u - k / 2); x <= std::min(d.cols - 1, u + k / 2); ++x) {
      if (std::isfinite(d(y, x)) && dl(y, x) <= kThreshold_m) values.push_back(d(y, x));
    }
  }
  std::sort(values.begin(), values.end());
  return values[(values.size() - 1) / 2];
}

TEST(SmoothingTest, MedianIsTheMedianOfTheValidNeighbours) {
  // Random images with holes and weak pixels, wider than one internal chunk of 64 pixels,
  // against the brute-force reference, for every kernel size.
  cv::RNG rng(25);
  for (int trial = 0; trial < 5; ++trial) {
    cv::Mat_<float> d(9, 70 + trial), dl(9, 70 + trial);
    for (int v = 0; v < d.rows; ++v) {
      for (int u = 0; u < d.cols; ++u) {
        d(v, u) = static_cast<float>(rng.uniform(0.2, 3.0));
        const double p = rng.uniform(0.0, 1.0);
        if (p < 0.15) d(v, u) = kNaN;
        if (p > 0.95) d(v, u) = kInf;
        dl(v, u) = rng.uniform(0.0, 1.0) < 0.15 ? kWeak : kReliable;
      }
    }
    for (const int k : kKernels) {
      const cv::Mat_<float> out = Smooth(d, dl, Options(Kind::kMedian, k));
      for (int v = 0; v < d.rows; ++v) {
        for (int u = 0; u < d.cols; ++u) {
          if (!(std::isfinite(d(v, u)) && dl(v, u) <= kThreshold_m)) continue;
          EXPECT_EQ(out(v, u), ReferenceMedian(d, dl, v, u, k)) << k << " at " << v << ", " << u;
        }
      }
    }
  }
}

TEST(SmoothingTest, MeanAndGaussianAreOpenCVsNormalisedConvolution) {
  // filter(d * mask) / filter(mask) with OpenCV's boxFilter / GaussianBlur and BORDER_CONSTANT
  // (zero outside the image), on valid pixels; invalid pixels keep their input.
  cv::RNG rng(3);
  cv::Mat_<float> d(17, 23), dl(17, 23);
  for (int v = 0; v < d.rows; ++v) {
    for (int u = 0; u < d.cols; ++u) {
      d(v, u) = static_cast<float>(rng.uniform(0.3, 2.0));
      if (rng.uniform(0.0, 1.0) < 0.1) d(v, u) = kNaN;
      dl(v, u) = rng.uniform(0.0, 1.0) < 0.1 ? kWeak : kReliable;
    }
  }
  cv::Mat_<float> mask(d.size()), masked(d.size());
  for (int v = 0; v < d.rows; ++v) {
    for (int u = 0; u < d.cols; ++u) {
      const bool valid = std::isfinite(d(v, u)) && dl(v, u) <= kThreshold_m;
      mask(v, u) = valid ? 1.0f : 0.0f;
      masked(v, u) = valid ? d(v, u) : 0.0f;
    }
  }
  for (const Kind kind : {Kind::kMean, Kind::kGaussian}) {
    for (const int k : kKernels) {
      for (const double sigma : {0.0, 2.0}) {
        SmoothingOptions options = Options(kind, k);
        options.gaussian_sigma_px = sigma;
        const cv::Mat_<float> out = Smooth(d, dl, options);
        cv::Mat_<float> num, den;
        if (kind == Kind::kMean) {
          cv::boxFilter(masked, num, -1, {k, k}, {-1, -1}, false, cv::BORDER_CONSTANT);
          cv::boxFilter(mask, den, -1, {k, k}, {-1, -1}, false, cv::BORDER_CONSTANT);
        } else {
          cv::GaussianBlur(masked, num, {k, k}, sigma, sigma, cv::BORDER_CONSTANT);
          cv::GaussianBlur(mask, den, {k, k}, sigma, sigma, cv::BORDER_CONSTANT);
        }
        // The weight of a window with every pixel valid.
        cv::Mat_<float> ones(d.size(), 1.0f), full;
        if (kind == Kind::kMean) {
          cv::boxFilter(ones, full, -1, {k, k}, {-1, -1}, false, cv::BORDER_CONSTANT);
        } else {
          cv::GaussianBlur(ones, full, {k, k}, sigma, sigma, cv::BORDER_CONSTANT);
        }
        const float full_weight = full(d.rows / 2, d.cols / 2);
        const int r = k / 2;
        for (int v = 0; v < d.rows; ++v) {
          for (int u = 0; u < d.cols; ++u) {
            if (mask(v, u) == 0.0f) {
              EXPECT_TRUE(std::isnan(d(v, u)) ? std::isnan(out(v, u)) : out(v, u) == d(v, u));
            } else if (den(v, u) >= full_weight * (1.0f - 1e-5f)) {
              // A full window: OpenCV's normalised convolution.
              const float expected = num(v, u) / den(v, u);
              EXPECT_NEAR(out(v, u), expected, 1e-5f * expected)
                  << KindName(kind) << " " << k << " sigma " << sigma << " at " << v << ", " << u;
            } else {
              // A cut window: within the range of the valid neighbours.
              float lo = d(v, u);
              float hi = d(v, u);
              for (int y = std::max(0, v - r); y <= std::min(d.rows - 1, v + r); ++y) {
                for (int x = std::max(0, u - r); x <= std::min(d.cols - 1, u + r); ++x) {
                  if (mask(y, x) == 0.0f) continue;
                  lo = std::min(lo, d(y, x));
                  hi = std::max(hi, d(y, x));
                }
              }
              EXPECT_GE(out(v, u), lo * (1.0f - 1e-6f)) << v << ", " << u;
              EXPECT_LE(out(v, u), hi * (1.0f + 1e-6f)) << v << ", " << u;
            }
          }
        }
      }
    }
  }
}

TEST(SmoothingTest, OffIsTheIdentity) {
  const cv::Mat_<float> d = Image(2, 3, {1.0f, kNaN, 0.5f, kInf, 2.0f, 1.5f});
  cv::Mat_<float> dl = AllReliable(d);
  dl(1, 2) = kWeak;
  const cv::Mat_<float> out = Smooth(d, dl, Options(Kind::kOff, 5));
  ASSERT_EQ(out.size(), d.size());
  EXPECT_EQ(std::memcmp(out.data, d.data, d.total() * sizeof(float)), 0);
}

TEST(SmoothingTest, SmoothingInPlaceGivesTheSameResult) {
  cv::RNG rng(5);
  cv::Mat_<float> d(9, 11);
  for (float& x : d) x = static_cast<float>(1.0 + rng.gaussian(0.02));
  d(4, 4) = kNaN;
  const cv::Mat_<float> dl = AllReliable(d);
  for (const Kind kind : kFilters) {
    const cv::Mat_<float> expected = Smooth(d, dl, Options(kind, 5));
    cv::Mat_<float> in_place = d.clone();
    SmoothingScratch scratch;
    SmoothDistance(in_place, dl, kThreshold_m, Options(kind, 5), &scratch, &in_place);
    EXPECT_EQ(cv::norm(in_place, expected, cv::NORM_INF, in_place == in_place), 0.0)
        << KindName(kind);
    EXPECT_TRUE(std::isnan(in_place(4, 4)));
  }
}

TEST(SmoothingTest, BuffersAreReusedWhileTheSizeStaysTheSame) {
  cv::Mat_<float> d(6, 8, 1.0f);
  const cv::Mat_<float> dl = AllReliable(d);
  SmoothingScratch scratch;
  cv::Mat_<float> out;
  SmoothDistance(d, dl, kThreshold_m, Options(Kind::kGaussian, 5), &scratch, &out);
  const uchar* out_data = out.data;
  const uchar* sums_data = scratch.sum_dm.data;
  const uchar* row_data = scratch.row_dm.data;
  for (int i = 0; i < 3; ++i) {
    SmoothDistance(d, dl, kThreshold_m, Options(Kind::kGaussian, 5), &scratch, &out);
  }
  EXPECT_EQ(out.data, out_data);
  EXPECT_EQ(scratch.sum_dm.data, sums_data);
  EXPECT_EQ(scratch.row_dm.data, row_data);
  // A switch of the filter with the same kernel size keeps the buffers too, and the result
  // follows the new filter.
  d(2, 2) = 3.0f;
  SmoothDistance(d, dl, kThreshold_m, Options(Kind::kMedian, 5), &scratch, &out);
  EXPECT_EQ(out.data, out_data);
  EXPECT_EQ(out(2, 2), 1.0f);
}

TEST(SmoothingTest, AScratchReusedForOtherSizesAndKernelsGivesTheResultOfAFreshOne) {
  // 12 x 12 with 3 x 3 and 10 x 10 with 5 x 5 pad to the same 14 x 14: the second must not see
  // the first image's pixels in its wider border.
  SmoothingScratch scratch;
  cv::Mat_<float> out;
  const cv::Mat_<float> big(12, 12, 0.5f);
  SmoothDistance(big, AllReliable(big), kThreshold_m, Options(Kind::kMean, 3), &scratch, &out);
  cv::RNG rng(8);
  cv::Mat_<float> small(10, 10);
  for (float& x : small) x = static_cast<float>(1.0 + rng.gaussian(0.02));
  for (const Kind kind : kFilters) {
    SmoothDistance(big, AllReliable(big), kThreshold_m, Options(kind, 3), &scratch, &out);
    SmoothDistance(small, AllReliable(small), kThreshold_m, Options(kind, 5), &scratch, &out);
    const cv::Mat_<float> fresh = Smooth(small, AllReliable(small), Options(kind, 5));
    EXPECT_EQ(cv::norm(out, fresh, cv::NORM_INF), 0.0) << KindName(kind);
  }
}

TEST(SmoothingTest, ImagesOfDifferentSizesAreRejected) {
  SmoothingScratch scratch;
  cv::Mat_<float> out;
  EXPECT_THROW(SmoothDistance(cv::Mat_<float>(3, 3, 1.0f), cv::Mat_<float>(3, 4, kReliable),
                              kThreshold_m, {}, &scratch, &out),
               cv::Exception);
}

TEST(SmoothingTest, AnUnsupportedKernelIsRejected) {
  SmoothingScratch scratch;
  cv::Mat_<float> out;
  EXPECT_THROW(SmoothDistance(cv::Mat_<float>(3, 3, 1.0f), cv::Mat_<float>(3, 3, kReliable),
                              kThreshold_m, Options(Kind::kMean, 9), &scratch, &out),
               cv::Exception);
}

// A leg 3 pixels wide at 0.45 m before the floor behind it at 0.70 m, noise-free.
cv::Mat_<float> LegBeforeFloor() {
  cv::Mat_<float> d(9, 11, 0.70f);
  d.colRange(4, 7).setTo(0.45f);
  return d;
}

TEST(SmoothingTest, EdgeGateKeepsAThinLegAndTheFloorBehindItApart) {
  const cv::Mat_<float> d = LegBeforeFloor();
  for (const Kind kind : {Kind::kMean, Kind::kGaussian}) {
    for (const int k : kKernels) {
      SmoothingOptions o = Options(kind, k);
      o.edge_fraction = 0.2;
      const cv::Mat_<float> out = Smooth(d, AllReliable(d), o);
      for (int v = 0; v < d.rows; ++v) {
        for (int u = 0; u < d.cols; ++u) {
          EXPECT_NEAR(out(v, u), d(v, u), 1e-6f)
              << KindName(kind) << " " << k << " at " << v << ", " << u;
        }
      }
    }
  }
}

TEST(SmoothingTest, WithoutTheEdgeGateTheMeanSmearsTheLegIntoTheFloor) {
  // What the gate is for: the floor pixel beside the leg reads 6 cm short, the leg's edge
  // pixel 10 cm long, both between the two surfaces.
  const cv::Mat_<float> d = LegBeforeFloor();
  const cv::Mat_<float> out = Smooth(d, AllReliable(d), Options(Kind::kMean, 5));
  EXPECT_NEAR(out(4, 3), 0.70f - 2.0f / 5.0f * 0.25f, 1e-5f);
  EXPECT_NEAR(out(4, 4), 0.45f + 2.0f / 5.0f * 0.25f, 1e-5f);
}

TEST(SmoothingTest, EdgeGateLeavesANoisyFloorRampAsTheMeanDoes) {
  // The floor's range grows 2 cm per row, with +-1 cm of noise: the gate (15 %) cuts nothing,
  // so the result is the plain mean's, bit for bit.
  cv::Mat_<float> d(12, 16);
  cv::RNG rng(7);
  for (int v = 0; v < d.rows; ++v) {
    for (int u = 0; u < d.cols; ++u) {
      d(v, u) = 0.6f + 0.02f * v + static_cast<float>(rng.uniform(-0.01, 0.01));
    }
  }
  SmoothingOptions gated = Options(Kind::kMean, 5);
  gated.edge_fraction = 0.15;
  const cv::Mat_<float> a = Smooth(d, AllReliable(d), gated);
  const cv::Mat_<float> b = Smooth(d, AllReliable(d), Options(Kind::kMean, 5));
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
}

TEST(SmoothingTest, EdgeGateJudgesAFarNoisyPixelByItsNeighboursMedian) {
  // A pixel reading 15 % long on a flat surface is noise, not an edge: its reference is the
  // median of its 3 x 3 (1.00), so the gate keeps its 24 like neighbours and drops only itself.
  cv::Mat_<float> d(5, 5, 1.00f);
  d(2, 2) = 1.15f;
  SmoothingOptions o = Options(Kind::kMean, 5);
  o.edge_fraction = 0.1;
  EXPECT_NEAR(Smooth(d, AllReliable(d), o)(2, 2), 1.00f, 1e-6f);
}

TEST(SmoothingTest, EdgeGateNeverTakesALoneNearPixelForNoise) {
  // A pixel 30 % nearer than all its neighbours (the corner of an object, a thin rod) is its own
  // reference: it keeps its range instead of being pushed back into the floor behind it.
  cv::Mat_<float> d(5, 5, 1.00f);
  d(2, 2) = 0.70f;
  SmoothingOptions o = Options(Kind::kMean, 5);
  o.edge_fraction = 0.1;
  EXPECT_NEAR(Smooth(d, AllReliable(d), o)(2, 2), 0.70f, 1e-6f);
}

TEST(SnapMixedPixelsTest, APixelBetweenANearAndAFarNeighbourTakesTheNearOne) {
  // Along a row: leg 0.45, a mixed pixel 0.58, floor 0.70.
  const cv::Mat_<float> d = Image(3, 3,
                                  {0.45f, 0.58f, 0.70f,  //
                                   0.45f, 0.58f, 0.70f,  //
                                   0.45f, 0.58f, 0.70f});
  cv::Mat_<float> out;
  EXPECT_EQ(SnapMixedPixels(d, AllReliable(d), kThreshold_m, 0.1, &out), 1);
  EXPECT_FLOAT_EQ(out(1, 1), 0.45f);
  for (int i = 0; i < 9; ++i) {
    if (i != 4) {
      EXPECT_FLOAT_EQ(out(i / 3, i % 3), d(i / 3, i % 3)) << i;  // the border is kept
    }
  }
}

TEST(SnapMixedPixelsTest, TheFloorsOwnGradientAndSmallStepsAreNotMixed) {
  // 2 % per pixel (the floor at the far edge of the view), then a step of 8 % on one side only.
  const cv::Mat_<float> d = Image(3, 4,
                                  {0.70f, 0.714f, 0.728f, 0.79f,  //
                                   0.70f, 0.714f, 0.728f, 0.79f,  //
                                   0.70f, 0.714f, 0.728f, 0.79f});
  cv::Mat_<float> out;
  EXPECT_EQ(SnapMixedPixels(d, AllReliable(d), kThreshold_m, 0.06, &out), 0);
  EXPECT_EQ(cv::norm(out, d, cv::NORM_INF), 0.0);
}

TEST(SnapMixedPixelsTest, AnUnreliableOrMissingNeighbourIsNoSide) {
  const cv::Mat_<float> d = Image(3, 3,
                                  {0.45f, 0.58f, 0.70f,  //
                                   0.45f, 0.58f, kNaN,   //
                                   0.45f, 0.58f, 0.70f});
  cv::Mat_<float> dl = AllReliable(d);
  cv::Mat_<float> out;
  EXPECT_EQ(SnapMixedPixels(d, dl, kThreshold_m, 0.1, &out), 0);  // the row has a hole
  const cv::Mat_<float> column = d.t();
  dl(1, 0) = kWeak;  // now the column's near neighbour is unreliable
  EXPECT_EQ(SnapMixedPixels(column, dl, kThreshold_m, 0.1, &out), 0);
  EXPECT_FLOAT_EQ(out(1, 1), 0.58f);
}

TEST(SmoothingTest, MixedPixelsAreSnappedBeforeSmoothing) {
  // The leg with a column of mixed pixels at its edge: with both options, the mixed column joins
  // the leg and the floor keeps its range. The image's top and bottom rows are not snapped (no
  // neighbour above or below), so the rows checked are those whose windows do not reach them.
  cv::Mat_<float> d = LegBeforeFloor();
  d.col(7).setTo(0.58f);
  SmoothingOptions o = Options(Kind::kMean, 5);
  o.edge_fraction = 0.2;
  o.mixed_fraction = 0.1;
  const cv::Mat_<float> out = Smooth(d, AllReliable(d), o);
  for (int v = 3; v + 3 < d.rows; ++v) {
    EXPECT_NEAR(out(v, 7), 0.45f, 1e-6f) << v;
    EXPECT_NEAR(out(v, 8), 0.70f, 1e-6f) << v;
  }
}

TEST(SmoothingOptionsTest, DefaultsAreAValid5x5Mean) {
  const SmoothingOptions o;
  EXPECT_EQ(o.kind, Kind::kMean);
  EXPECT_EQ(o.kernel, 5);
  EXPECT_EQ(o.Validate(), "");
}

TEST(SmoothingOptionsTest, KernelsOtherThan3_5Or7AreRejected) {
  for (const int k : {3, 5, 7}) EXPECT_EQ(Options(Kind::kMean, k).Validate(), "") << k;
  EXPECT_EQ(Options(Kind::kMean, 4).Validate(), "smoothing.kernel must be 3, 5 or 7");
  EXPECT_EQ(Options(Kind::kMedian, 9).Validate(), "smoothing.kernel must be in [3, 7], got 9");
  EXPECT_NE(Options(Kind::kOff, 1).Validate(), "");
}

TEST(SmoothingOptionsTest, SigmaOutOfRangeIsNamedInTheError) {
  SmoothingOptions o;
  o.gaussian_sigma_px = -1.0;
  EXPECT_EQ(o.Validate(), "smoothing.gaussian_sigma_px must be in [0, 10], got -1");
  o.gaussian_sigma_px = kNaN;
  EXPECT_NE(o.Validate(), "");
}

TEST(SmoothingOptionsTest, EdgeOptionsAreOffByDefaultAndNeedTheMeanOrTheGaussian) {
  const SmoothingOptions defaults;
  EXPECT_EQ(defaults.edge_fraction, 0.0);
  EXPECT_EQ(defaults.mixed_fraction, 0.0);
  for (const Kind kind : {Kind::kMean, Kind::kGaussian}) {
    SmoothingOptions o = Options(kind, 5);
    o.edge_fraction = 0.2;
    o.mixed_fraction = 0.1;
    EXPECT_EQ(o.Validate(), "") << KindName(kind);
  }
  SmoothingOptions median = Options(Kind::kMedian, 5);
  median.edge_fraction = 0.2;
  EXPECT_EQ(median.Validate(),
            "smoothing.edge_fraction applies to the mean and the gaussian only (0 with off or "
            "median)");
  SmoothingOptions tiny = Options(Kind::kMean, 5);
  tiny.mixed_fraction = 0.001;
  EXPECT_EQ(tiny.Validate(), "smoothing.mixed_fraction must be 0 (off) or at least 0.005");
  tiny.mixed_fraction = 1.5;
  EXPECT_NE(tiny.Validate(), "");
}

TEST(SmoothingOptionsTest, KindNamesRoundTrip) {
  for (const Kind kind : {Kind::kOff, Kind::kMean, Kind::kGaussian, Kind::kMedian}) {
    Kind parsed = Kind::kOff;
    ASSERT_TRUE(ParseKind(KindName(kind), &parsed)) << KindName(kind);
    EXPECT_EQ(parsed, kind);
  }
  EXPECT_STREQ(KindName(Kind::kGaussian), "gaussian");
  Kind unchanged = Kind::kMedian;
  EXPECT_FALSE(ParseKind("Mean", &unchanged));
  EXPECT_FALSE(ParseKind("box", &unchanged));
  EXPECT_FALSE(ParseKind("", &unchanged));
  EXPECT_EQ(unchanged, Kind::kMedian);
}

}  // namespace
}  // namespace tofguard::nodes
