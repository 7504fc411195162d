// The K-means tracker's per-chunk sums (estimation/kmeans/kmeans_chunk_sums.hpp) against the
// sums written out here pixel by pixel from the definitions: a pixel is a target pixel iff
// d_T < d_N (eq. 3-4), labelled with its nearest target centre (lowest index on ties), r(u) =
// d_N / (d_N + d_T) (eq. 9), otherwise it belongs to the diamond-angle sector of its offset from
// the ellipse centre (the quadrant formulas dy/s, 1 - dx/s, 2 - dy/s, 3 + dx/s with s = |dx| +
// |dy|, written with branches here) if it is a clear non-target pixel (d_N <= feed_ratio d_T),
// else in none. Both the dispatched (AVX2 where the CPU has it) and the
// portable implementation must give the same counts and, to rounding, the same sums.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include "estimation/kmeans/kmeans_chunk_sums.hpp"

namespace saccade::estimation::kmeans::internal {
namespace {

int diamond_sector(double dx, double dy, int k_sectors) {
  const double s = std::abs(dx) + std::abs(dy);
  double angle = 0.0;
  if (s > 0.0) {
    if (dy >= 0.0) {
      angle = dx >= 0.0 ? dy / s : 1.0 - dx / s;
    } else {
      angle = dx < 0.0 ? 2.0 - dy / s : 3.0 + dx / s;
    }
  }
  return std::min(static_cast<int>(angle * (k_sectors / 4.0)), k_sectors - 1);
}

using Accumulate = void (*)(int, int, double, double, const float*, const float*, const float (*)[kChunk], int,
                            const SectorSpec&, const float (*)[kChunk], RowMoments&, StepSums&) noexcept;

void check(Accumulate accumulate, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> level(0.0f, 255.0f);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 300; ++trial) {
    const int len = 1 + static_cast<int>(rng() % kChunk);
    const int n = 1 + static_cast<int>(rng() % kMaxTargetCentres);
    const int k_sectors = static_cast<int>(rng() % (kMaxInteriorCentres + 1));
    const int x0 = static_cast<int>(rng() % 200);
    const double cx0 = x0 + 150.0 * unit(rng) - 20.0;
    // Rows through the centre (dy = 0, with a pixel at dx = 0 on some trials) and off it.
    const double dy = trial % 7 == 0 ? 0.0 : 120.0 * unit(rng) - 60.0;
    const double cx = trial % 14 == 0 ? std::floor(cx0) : cx0;
    // Every non-target pixel feeds its sector, or only the clear ones (d_n <= feed_ratio d_t).
    const float feed_ratio = trial % 2 == 0 ? 1.0f : 0.6f;
    alignas(32) float d_t[kChunk];
    alignas(32) float d_n[kChunk];
    alignas(32) float d_ti[kMaxTargetCentres][kChunk];
    alignas(32) float raw[3][kChunk];
    // Labels in runs (as along a real row), with isolated changes.
    bool target = unit(rng) < 0.5;
    for (int q = 0; q < kChunk; ++q) {
      if (unit(rng) < 0.08) target = !target;
      for (int i = 0; i < n; ++i) d_ti[i][q] = 100.0f + static_cast<float>(rng() % 50);  // ties happen
      d_t[q] = d_ti[0][q];
      for (int i = 1; i < n; ++i) d_t[q] = std::min(d_t[q], d_ti[i][q]);
      d_n[q] = target ? d_t[q] + 1.0f + level(rng) : d_t[q] * (0.3f + 0.7f * static_cast<float>(unit(rng)));
      for (int c = 0; c < 3; ++c) raw[c][q] = level(rng);
    }
    StepSums want;
    RowMoments want_row;
    for (int q = 0; q < len; ++q) {
      const double dx = x0 + q - cx;
      int label = -1;
      if (d_t[q] < d_n[q]) {
        float best = d_ti[0][q];
        label = 0;
        for (int i = 1; i < n; ++i) {
          if (d_ti[i][q] < best) {
            best = d_ti[i][q];
            label = i;
          }
        }
        want.r_sum += static_cast<double>(d_n[q]) / (static_cast<double>(d_n[q]) + d_t[q]);
        want.sxy += dx * dy;
        ++want_row.e;
        want_row.sx += dx;
        want_row.sxx += dx * dx;
      } else if (k_sectors > 0 && d_n[q] <= feed_ratio * d_t[q]) {
        label = kMaxTargetCentres + diamond_sector(dx, dy, k_sectors);
      }
      if (label >= 0) {
        const auto l = static_cast<std::size_t>(label);
        ++want.count[l];
        const double f[5] = {raw[0][q], raw[1][q], raw[2][q], dx, dy};
        for (std::size_t c = 0; c < 5; ++c) want.sum[l][c] += f[c];
      }
    }
    StepSums got;
    RowMoments got_row;
    accumulate(len, x0, cx, dy, d_t, d_n, d_ti, n, SectorSpec{k_sectors, k_sectors / 4.0, feed_ratio}, raw,
               got_row, got);
    got.end_row();
    SCOPED_TRACE(trial);
    EXPECT_EQ(got_row.e, want_row.e);
    EXPECT_NEAR(got_row.sx, want_row.sx, 1e-9);
    EXPECT_NEAR(got_row.sxx, want_row.sxx, 1e-7);
    EXPECT_NEAR(got.sxy, want.sxy, 1e-7);
    EXPECT_NEAR(got.r_sum, want.r_sum, 1e-12);
    for (std::size_t l = 0; l < want.count.size(); ++l) {
      ASSERT_EQ(got.count[l], want.count[l]) << "label " << l;
      for (std::size_t c = 0; c < 5; ++c) EXPECT_NEAR(got.sum[l][c], want.sum[l][c], 1e-9) << "label " << l;
    }
  }
}

TEST(KMeansChunkSums, PortableSumsEqualThePixelByPixelDefinition) { check(&accumulate_chunk_portable, 3); }

TEST(KMeansChunkSums, DispatchedSumsEqualThePixelByPixelDefinition) {
  check(&accumulate_chunk, 3);
  check(&accumulate_chunk, 4);
}

}  // namespace
}  // namespace saccade::estimation::kmeans::internal
