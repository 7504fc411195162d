// The K-means tracker's per-pixel sums over a chunk; see kmeans_chunk_sums.hpp.
#include "estimation/kmeans/kmeans_chunk_sums.hpp"
#include "model/cpu_features.hpp"

#include <algorithm>
#include <cmath>

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#include <immintrin.h>
#define SACCADE_KMEANS_HAVE_AVX2_SUMS 1
#endif

namespace saccade::estimation::kmeans::internal {

void StepSums::end_row() noexcept {
  if (run.label >= 0) {
    const auto l = static_cast<std::size_t>(run.label);
    count[l] += run.count;
    for (std::size_t c = 0; c < 5; ++c) {
      sum[l][c] += run.sum[c];
    }
  }
  run = Run{};
}

namespace {

/// Per-pixel labels and ratios of one chunk, computed lane by lane: label[q] = the nearest target
/// centre i of a target pixel (d_t < d_n), else kMaxTargetCentres + its interior sector
/// (k_sectors > 0), else -1; ratio[q] = r(u) of eq. (9), d_n / (d_n + d_t) in double (meaningful
/// on target pixels only); a non-target pixel with d_n > feed_ratio * d_t (not a clear one) is
/// in no sector.
/// The sector's diamond angle is written with one division in place of a
/// branch per quadrant: base + num / s equals dy / s, 1 - dx / s, 2 - dy / s and 3 + dx / s bit
/// for bit, since -(a / s) = (-a) / s and x - y = x + (-y) exactly; without the branches and with
/// the divisions in vector lanes the loops vectorise. No FMA in either build.
#if defined(SACCADE_KMEANS_HAVE_AVX2_SUMS)
__attribute__((target_clones("avx2", "default")))
#endif
void label_chunk(int len, int x0, double cx0, double dy, const float* d_t, const float* d_n,
                 const float (*d_ti)[kChunk], int n, int k_sectors, double sector_per_unit, float feed_ratio,
                 int* __restrict label, double* __restrict ratio) noexcept {
  // Nearest target centre, centre by centre (the loops over q vectorise); ties keep the lower i.
  alignas(32) float best[kChunk];
  alignas(32) int cluster[kChunk];
  for (int q = 0; q < len; ++q) {
    best[q] = d_ti[0][q];
    cluster[q] = 0;
  }
  for (int i = 1; i < n; ++i) {
    for (int q = 0; q < len; ++q) {
      const bool nearer = d_ti[i][q] < best[q];
      best[q] = nearer ? d_ti[i][q] : best[q];
      cluster[q] = nearer ? i : cluster[q];
    }
  }
  alignas(32) int sector[kChunk];
  if (k_sectors > 0) {
    const double ady = std::abs(dy);
    const bool below = dy >= 0.0;
    alignas(32) double angle[kChunk];
    // The diamond angle of (dx, dy): a monotone, atan2-free angle in [0, 4), one unit per
    // quadrant, counter-clockwise from +x in (x right, y down) pixel axes, s = |dx| + |dy|:
    // dy / s (dy >= 0, dx >= 0), 1 - dx / s (dy >= 0, dx < 0), 2 - dy / s (dy < 0, dx < 0),
    // 3 + dx / s (dy < 0, dx >= 0), and 0 at s = 0. dx = (x0 + q) - cx0 does not decrease with
    // q, so the chunk splits at q0 into a left (dx < 0) and a right part, each one loop without
    // branches (they vectorise).
    const auto dx_at = [x0, cx0](int q) { return x0 + q - cx0; };
    int q0 = std::clamp(static_cast<int>(std::ceil(cx0)) - x0, 0, len);  // then exact, by dx_at
    while (q0 > 0 && dx_at(q0 - 1) >= 0.0) {
      --q0;
    }
    while (q0 < len && dx_at(q0) < 0.0) {
      ++q0;
    }
    const auto fill = [&](int begin, int end, double base, auto numerator) {
      for (int q = begin; q < end; ++q) {
        const double dx = dx_at(q);
        angle[q] = base + numerator(dx) / (std::abs(dx) + ady);
      }
    };
    if (below) {
      fill(0, q0, 1.0, [](double dx) { return -dx; });
      fill(q0, len, 0.0, [dy](double) { return dy; });
    } else {
      fill(0, q0, 2.0, [dy](double) { return -dy; });
      fill(q0, len, 3.0, [](double dx) { return dx; });
    }
    if (ady == 0.0 && q0 < len && dx_at(q0) == 0.0) {
      angle[q0] = 0.0;  // s = 0: the ellipse centre itself
    }
    for (int q = 0; q < len; ++q) {
      const int k = static_cast<int>(angle[q] * sector_per_unit);
      sector[q] = k < k_sectors - 1 ? k : k_sectors - 1;
    }
  }
  if (k_sectors > 0) {
    for (int q = 0; q < len; ++q) {
      const bool feeds = d_n[q] <= feed_ratio * d_t[q];
      label[q] = d_t[q] < d_n[q] ? cluster[q] : (feeds ? kMaxTargetCentres + sector[q] : -1);
    }
  } else {
    for (int q = 0; q < len; ++q) {
      label[q] = d_t[q] < d_n[q] ? cluster[q] : -1;
    }
  }
  for (int q = 0; q < len; ++q) {
    ratio[q] = static_cast<double>(d_n[q]) / (static_cast<double>(d_n[q]) + d_t[q]);
  }
}

}  // namespace

void accumulate_chunk_portable(int len, int x0, double cx0, double dy, const float* d_t, const float* d_n,
                               const float (*d_ti)[kChunk], int n, const SectorSpec& sectors,
                               const float (*raw)[kChunk], RowMoments& row, StepSums& sums) noexcept {
  alignas(32) int label[kChunk];
  alignas(32) double ratio[kChunk];
  label_chunk(len, x0, cx0, dy, d_t, d_n, d_ti, n, sectors.k_sectors, sectors.sector_per_unit, sectors.feed_ratio,
              label, ratio);
  // Accumulated over runs of pixels with the same label in registers and added to the label's
  // sums when the label changes: labels are piecewise constant along a row.
  StepSums::Run& run = sums.run;
  for (int q = 0; q < len; ++q) {
    const double dx = x0 + q - cx0;
    if (label[q] >= 0 && label[q] < kMaxTargetCentres) {
      // Target pixel: r(u) = d_N / (d_N + d_T), eq. (9).
      sums.r_sum += ratio[q];
      ++row.e;
      row.sx += dx;
      row.sxx += dx * dx;
      sums.sxy += dx * dy;
    }
    if (label[q] != run.label) {
      sums.end_row();  // closes the run
      run.label = label[q];
    }
    ++run.count;
    run.sum[0] += raw[0][q];
    run.sum[1] += raw[1][q];
    run.sum[2] += raw[2][q];
    run.sum[3] += dx;
    run.sum[4] += dy;
  }
}

#if defined(SACCADE_KMEANS_HAVE_AVX2_SUMS)
namespace {
#define SACCADE_KMEANS_AVX2 __attribute__((target("avx2")))

SACCADE_KMEANS_AVX2 inline double horizontal_sum(__m256d v) {
  const __m128d s = _mm_add_pd(_mm256_castpd256_pd128(v), _mm256_extractf128_pd(v, 1));
  return _mm_cvtsd_f64(_mm_add_sd(s, _mm_unpackhi_pd(s, s)));
}

/// The diamond-angle sectors of 4 pixels at dx (see label_chunk), as 4 ints: the same double
/// expressions base + num / (|dx| + |dy|), truncated after the multiplication by sector_per_unit.
SACCADE_KMEANS_AVX2 inline __m128i sectors4(__m256d dx, double dy, __m256d spu) {
  const __m256d sign = _mm256_set1_pd(-0.0);
  const __m256d ady = _mm256_set1_pd(std::abs(dy));
  const __m256d s = _mm256_add_pd(_mm256_andnot_pd(sign, dx), ady);
  const __m256d left = _mm256_cmp_pd(dx, _mm256_setzero_pd(), _CMP_LT_OQ);
  const __m256d neg_dx = _mm256_xor_pd(dx, sign);
  __m256d num;
  __m256d base;
  if (dy >= 0.0) {
    num = _mm256_blendv_pd(_mm256_set1_pd(dy), neg_dx, left);
    base = _mm256_blendv_pd(_mm256_setzero_pd(), _mm256_set1_pd(1.0), left);
  } else {
    num = _mm256_blendv_pd(dx, _mm256_set1_pd(-dy), left);
    base = _mm256_blendv_pd(_mm256_set1_pd(3.0), _mm256_set1_pd(2.0), left);
  }
  __m256d angle = _mm256_add_pd(base, _mm256_div_pd(num, s));
  // s = 0: the ellipse centre itself, angle 0.
  angle = _mm256_blendv_pd(angle, _mm256_setzero_pd(), _mm256_cmp_pd(s, _mm256_setzero_pd(), _CMP_EQ_OQ));
  return _mm256_cvttpd_epi32(_mm256_mul_pd(angle, spu));
}

/// Adds lane l's pixel to its label's sums (the mixed vectors at a label change).
inline void add_pixel(StepSums& sums, int l, double y, double u, double v, double dx, double dy) {
  const auto k = static_cast<std::size_t>(l);
  ++sums.count[k];
  sums.sum[k][0] += y;
  sums.sum[k][1] += u;
  sums.sum[k][2] += v;
  sums.sum[k][3] += dx;
  sums.sum[k][4] += dy;
}

/// A run of whole vectors of one label: its count and feature sums in vector registers.
struct VectorRun {
  int label = -1;
  int count = 0;
  __m256d y, u, v, x;
  SACCADE_KMEANS_AVX2 VectorRun() : y(_mm256_setzero_pd()), u(y), v(y), x(y) {}
  /// Adds the run to its label's sums (dy: the row's) and empties it.
  SACCADE_KMEANS_AVX2 void close(StepSums& sums, double dy) {
    if (label >= 0) {
      const auto k = static_cast<std::size_t>(label);
      sums.count[k] += count;
      sums.sum[k][0] += horizontal_sum(y);
      sums.sum[k][1] += horizontal_sum(u);
      sums.sum[k][2] += horizontal_sum(v);
      sums.sum[k][3] += horizontal_sum(x);
      sums.sum[k][4] += count * dy;
    }
    count = 0;
    y = u = v = x = _mm256_setzero_pd();
  }
};

/// accumulate_chunk on AVX2, 8 pixels at a time: labels and ratios as label_chunk computes them
/// (the sectors only for vectors with a non-target pixel, the ratios only for vectors with a
/// target pixel), the target moments in masked vector sums, and the feature sums of a run of
/// whole vectors of one label in vector registers; a vector with more than one label is added
/// pixel by pixel.
SACCADE_KMEANS_AVX2 void accumulate_chunk_avx2(int len, int x0, double cx0, double dy, const float* d_t,
                                               const float* d_n, const float (*d_ti)[kChunk], int n,
                                               const SectorSpec& sectors, const float (*raw)[kChunk], RowMoments& row,
                                               StepSums& sums) noexcept {
  const int k_sectors = sectors.k_sectors;
  sums.end_row();  // a run left open by the portable implementation (none in practice)
  const __m256 lane = _mm256_setr_ps(0, 1, 2, 3, 4, 5, 6, 7);
  const __m128i lane4 = _mm_setr_epi32(0, 1, 2, 3);
  const __m256d cx = _mm256_set1_pd(cx0);
  const __m256d dyv = _mm256_set1_pd(dy);
  const __m256d spu = _mm256_set1_pd(sectors.sector_per_unit);
  const __m256 feed_ratio = _mm256_set1_ps(sectors.feed_ratio);
  const __m256i last_sector = _mm256_set1_epi32(k_sectors - 1);
  const __m256i sector_label0 = _mm256_set1_epi32(kMaxTargetCentres);
  __m256d r_sum = _mm256_setzero_pd(), sx = r_sum, sxx = r_sum, sxy = r_sum;
  int e = 0;
  // The open run of whole vectors of one label.
  VectorRun run;
  alignas(32) int label[8];
  for (int q = 0; q < len; q += 8) {
    const int valid = std::min(8, len - q);
    const __m256 in_chunk = _mm256_cmp_ps(lane, _mm256_set1_ps(static_cast<float>(valid)), _CMP_LT_OQ);
    const __m256 dt = _mm256_loadu_ps(d_t + q);
    const __m256 dn = _mm256_loadu_ps(d_n + q);
    const __m256 target = _mm256_and_ps(_mm256_cmp_ps(dt, dn, _CMP_LT_OQ), in_chunk);
    const int target_bits = _mm256_movemask_ps(target);
    const int valid_bits = (1 << valid) - 1;
    const __m128i xi = _mm_add_epi32(_mm_set1_epi32(x0 + q), lane4);
    const __m256d dx_lo = _mm256_sub_pd(_mm256_cvtepi32_pd(xi), cx);
    const __m256d dx_hi = _mm256_sub_pd(_mm256_cvtepi32_pd(_mm_add_epi32(xi, _mm_set1_epi32(4))), cx);
    // Nearest target centre; ties keep the lower i.
    __m256 best = _mm256_loadu_ps(d_ti[0] + q);
    __m256i cluster = _mm256_setzero_si256();
    for (int i = 1; i < n; ++i) {
      const __m256 d = _mm256_loadu_ps(d_ti[i] + q);
      const __m256 nearer = _mm256_cmp_ps(d, best, _CMP_LT_OQ);
      best = _mm256_blendv_ps(best, d, nearer);
      cluster = _mm256_blendv_epi8(cluster, _mm256_set1_epi32(i), _mm256_castps_si256(nearer));
    }
    if (target_bits != 0) {
      // r(u) = d_N / (d_N + d_T), eq. (9), and the moments, on the target lanes.
      const __m256d m_lo = _mm256_castsi256_pd(_mm256_cvtepi32_epi64(_mm256_castsi256_si128(_mm256_castps_si256(target))));
      const __m256d m_hi = _mm256_castsi256_pd(_mm256_cvtepi32_epi64(_mm256_extracti128_si256(_mm256_castps_si256(target), 1)));
      const __m256d dn_lo = _mm256_cvtps_pd(_mm256_castps256_ps128(dn));
      const __m256d dn_hi = _mm256_cvtps_pd(_mm256_extractf128_ps(dn, 1));
      const __m256d dt_lo = _mm256_cvtps_pd(_mm256_castps256_ps128(dt));
      const __m256d dt_hi = _mm256_cvtps_pd(_mm256_extractf128_ps(dt, 1));
      const __m256d r_lo = _mm256_div_pd(dn_lo, _mm256_add_pd(dn_lo, dt_lo));
      const __m256d r_hi = _mm256_div_pd(dn_hi, _mm256_add_pd(dn_hi, dt_hi));
      r_sum = _mm256_add_pd(r_sum, _mm256_add_pd(_mm256_and_pd(r_lo, m_lo), _mm256_and_pd(r_hi, m_hi)));
      const __m256d tx_lo = _mm256_and_pd(dx_lo, m_lo);
      const __m256d tx_hi = _mm256_and_pd(dx_hi, m_hi);
      sx = _mm256_add_pd(sx, _mm256_add_pd(tx_lo, tx_hi));
      sxx = _mm256_add_pd(sxx, _mm256_add_pd(_mm256_mul_pd(tx_lo, tx_lo), _mm256_mul_pd(tx_hi, tx_hi)));
      sxy = _mm256_add_pd(sxy, _mm256_add_pd(_mm256_mul_pd(tx_lo, dyv), _mm256_mul_pd(tx_hi, dyv)));
      e += __builtin_popcount(static_cast<unsigned>(target_bits));
    }
    __m256i non_target_label = _mm256_set1_epi32(-1);
    if (k_sectors > 0 && target_bits != valid_bits) {
      const __m256i sector = _mm256_min_epi32(
          _mm256_set_m128i(sectors4(dx_hi, dy, spu), sectors4(dx_lo, dy, spu)), last_sector);
      non_target_label = _mm256_add_epi32(sector, sector_label0);
      // Not a clear non-target pixel (d_n > feed_ratio * d_t): no sector (label -1).
      const __m256i unclear = _mm256_castps_si256(_mm256_cmp_ps(dn, _mm256_mul_ps(feed_ratio, dt), _CMP_GT_OQ));
      non_target_label = _mm256_or_si256(non_target_label, unclear);
    }
    const __m256i labels = _mm256_blendv_epi8(non_target_label, cluster, _mm256_castps_si256(target));
    const int first_label = _mm256_cvtsi256_si32(labels);
    const bool uniform =
        valid == 8 && _mm256_movemask_epi8(_mm256_cmpeq_epi32(labels, _mm256_set1_epi32(first_label))) == -1;
    if (uniform) {
      if (first_label != run.label) {
        run.close(sums, dy);
        run.label = first_label;
      }
      if (run.label >= 0) {
        run.count += 8;
        const __m256 y = _mm256_loadu_ps(raw[0] + q);
        const __m256 u = _mm256_loadu_ps(raw[1] + q);
        const __m256 v = _mm256_loadu_ps(raw[2] + q);
        run.y = _mm256_add_pd(run.y, _mm256_add_pd(_mm256_cvtps_pd(_mm256_castps256_ps128(y)),
                                                   _mm256_cvtps_pd(_mm256_extractf128_ps(y, 1))));
        run.u = _mm256_add_pd(run.u, _mm256_add_pd(_mm256_cvtps_pd(_mm256_castps256_ps128(u)),
                                                   _mm256_cvtps_pd(_mm256_extractf128_ps(u, 1))));
        run.v = _mm256_add_pd(run.v, _mm256_add_pd(_mm256_cvtps_pd(_mm256_castps256_ps128(v)),
                                                   _mm256_cvtps_pd(_mm256_extractf128_ps(v, 1))));
        run.x = _mm256_add_pd(run.x, _mm256_add_pd(dx_lo, dx_hi));
      }
      continue;
    }
    _mm256_store_si256(reinterpret_cast<__m256i*>(label), labels);
    for (int l = 0; l < valid; ++l) {
      if (label[l] >= 0) {
        add_pixel(sums, label[l], raw[0][q + l], raw[1][q + l], raw[2][q + l], x0 + q + l - cx0, dy);
      }
    }
  }
  run.close(sums, dy);
  sums.r_sum += horizontal_sum(r_sum);
  sums.sxy += horizontal_sum(sxy);
  row.e += e;
  row.sx += horizontal_sum(sx);
  row.sxx += horizontal_sum(sxx);
}
}  // namespace
#endif

bool accumulate_chunk_uses_avx2() noexcept {
#if defined(SACCADE_KMEANS_HAVE_AVX2_SUMS)
  return model::cpu_has_avx2();
#else
  return false;
#endif
}

void accumulate_chunk(int len, int x0, double cx0, double dy, const float* d_t, const float* d_n,
                      const float (*d_ti)[kChunk], int n, const SectorSpec& sectors, const float (*raw)[kChunk],
                      RowMoments& row, StepSums& sums) noexcept {
#if defined(SACCADE_KMEANS_HAVE_AVX2_SUMS)
  if (accumulate_chunk_uses_avx2()) {
    accumulate_chunk_avx2(len, x0, cx0, dy, d_t, d_n, d_ti, n, sectors, raw, row, sums);
    return;
  }
#endif
  accumulate_chunk_portable(len, x0, cx0, dy, d_t, d_n, d_ti, n, sectors, raw, row, sums);
}

}  // namespace saccade::estimation::kmeans::internal
