// The K-means tracker's classification kernel (eq. 3-4); see kmeans_classify.hpp.
#include "estimation/kmeans/kmeans_classify.hpp"
#include "model/cpu_features.hpp"

#include <algorithm>
#include <cstdint>
#include <limits>

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#include <immintrin.h>
#define SACCADE_KMEANS_HAVE_AVX2_KERNEL 1
#endif

namespace saccade::estimation::kmeans::internal {

#if defined(SACCADE_KMEANS_HAVE_AVX2_KERNEL)
__attribute__((target_clones("avx2", "default")))
#endif
void classify_chunk_portable(int len, const float* ky, const float* ku, const float* kv, const float* fx,
                             float fy_pos, const CentreArrays& tc, int n, const CentreArrays& nc, const int* order,
                             int m_all, int first, float decided, float* __restrict d_t, float* __restrict d_n,
                             float (*__restrict d_ti)[kChunk], ChunkScratch& s) noexcept {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  // The distance loops run over whole vectors of 8 lanes (len rounded up; the lanes past len
  // hold finite values, see the caller, and their results are never read), so that no centre's
  // loop ends in a scalar remainder.
  const int len8 = std::min((len + 7) & ~7, kChunk);
  for (int q = 0; q < len8; ++q) {
    d_t[q] = kInf;
    d_n[q] = kInf;
  }
  for (int i = 0; i < n; ++i) {
    const float cy = tc.y[i], cu = tc.u[i], cv = tc.v[i], cx = tc.px[i];
    const float row_term = (tc.py[i] - fy_pos) * (tc.py[i] - fy_pos);
    float* di = d_ti[i];
    for (int q = 0; q < len8; ++q) {
      const float a = cy - ky[q];
      const float b = cu - ku[q];
      const float c = cv - kv[q];
      const float g = cx - fx[q];
      di[q] = a * a + b * b + c * c + g * g + row_term;
    }
    for (int q = 0; q < len8; ++q) {
      d_t[q] = di[q] < d_t[q] ? di[q] : d_t[q];
    }
  }
  const int head = std::min(first, m_all);
  for (int jj = 0; jj < head; ++jj) {
    const int j = order[jj];
    const float cy = nc.y[j], cu = nc.u[j], cv = nc.v[j], cx = nc.px[j];
    const float row_term = (nc.py[j] - fy_pos) * (nc.py[j] - fy_pos);
    for (int q = 0; q < len8; ++q) {
      const float a = cy - ky[q];
      const float b = cu - ku[q];
      const float c = cv - kv[q];
      const float g = cx - fx[q];
      const float d = a * a + b * b + c * c + g * g + row_term;
      d_n[q] = d < d_n[q] ? d : d_n[q];
    }
  }
  if (head == m_all) {
    return;
  }
  // Compact the undecided pixels (decided * d_t < d_n so far), branch-free.
  int k = 0;
  for (int q = 0; q < len; ++q) {
    s.index[k] = q;
    s.y[k] = ky[q];
    s.u[k] = ku[q];
    s.v[k] = kv[q];
    s.x[k] = fx[q];
    s.d_n[k] = d_n[q];
    k += decided * d_t[q] < d_n[q] ? 1 : 0;
  }
  const int k_used = k;
  for (; (k & 7) != 0; ++k) {  // pad to whole vectors with a finite pixel (results unused)
    s.y[k] = 0.0f;
    s.u[k] = 0.0f;
    s.v[k] = 0.0f;
    s.x[k] = 0.0f;
    s.d_n[k] = 0.0f;
  }
  for (int jj = head; jj < m_all; ++jj) {
    const int j = order[jj];
    const float cy = nc.y[j], cu = nc.u[j], cv = nc.v[j], cx = nc.px[j];
    const float row_term = (nc.py[j] - fy_pos) * (nc.py[j] - fy_pos);
    for (int q = 0; q < k; ++q) {
      const float a = cy - s.y[q];
      const float b = cu - s.u[q];
      const float c = cv - s.v[q];
      const float g = cx - s.x[q];
      const float d = a * a + b * b + c * c + g * g + row_term;
      s.d_n[q] = d < s.d_n[q] ? d : s.d_n[q];
    }
  }
  for (int q = 0; q < k_used; ++q) {
    d_n[s.index[q]] = s.d_n[q];
  }
}

#if defined(SACCADE_KMEANS_HAVE_AVX2_KERNEL)
namespace {
#define SACCADE_KMEANS_AVX2 __attribute__((target("avx2")))

/// The scaled feature distance of 8 pixels (y, u, v, x) to one centre, in the order of the
/// portable loop: ((((a a + b b) + c c) + g g) + row_term). AVX2 without FMA: each product and
/// sum rounds as in the portable build.
SACCADE_KMEANS_AVX2 inline __m256 distance8(__m256 y, __m256 u, __m256 v, __m256 x, float cy, float cu, float cv,
                                            float cx, float row_term) {
  const __m256 a = _mm256_sub_ps(_mm256_set1_ps(cy), y);
  const __m256 b = _mm256_sub_ps(_mm256_set1_ps(cu), u);
  const __m256 c = _mm256_sub_ps(_mm256_set1_ps(cv), v);
  const __m256 g = _mm256_sub_ps(_mm256_set1_ps(cx), x);
  __m256 d = _mm256_add_ps(_mm256_mul_ps(a, a), _mm256_mul_ps(b, b));
  d = _mm256_add_ps(d, _mm256_mul_ps(c, c));
  d = _mm256_add_ps(d, _mm256_mul_ps(g, g));
  return _mm256_add_ps(d, _mm256_set1_ps(row_term));
}

SACCADE_KMEANS_AVX2 inline float horizontal_min(__m256 v) {
  __m128 m = _mm_min_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1));
  m = _mm_min_ps(m, _mm_movehl_ps(m, m));
  m = _mm_min_ss(m, _mm_shuffle_ps(m, m, 1));
  return _mm_cvtss_f32(m);
}

SACCADE_KMEANS_AVX2 inline float horizontal_max(__m256 v) {
  __m128 m = _mm_max_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1));
  m = _mm_max_ps(m, _mm_movehl_ps(m, m));
  m = _mm_max_ss(m, _mm_shuffle_ps(m, m, 1));
  return _mm_cvtss_f32(m);
}

/// Squared distance of 8 centre coordinates c to the interval [lo, hi] (0 inside), summed into sum.
SACCADE_KMEANS_AVX2 inline __m256 add_interval_distance_sq(__m256 sum, __m256 c, __m256 lo, __m256 hi) {
  const __m256 t = _mm256_max_ps(_mm256_max_ps(_mm256_sub_ps(lo, c), _mm256_sub_ps(c, hi)), _mm256_setzero_ps());
  return _mm256_add_ps(sum, _mm256_mul_ps(t, t));
}

// The lower bound's safety factor. For non-negative terms, the float distance of a pixel to a
// centre is at least (1 - 8u) times its exact value (u = 2^-24: one rounding per difference,
// product and sum), and the float bound at most (1 + 8u) times the exact bound; a bound times
// (1 - 1e-5) that exceeds a pixel's current d_n therefore proves that centre's float distance
// exceeds it too.
constexpr float kBoundFactor = 1.0f - 1e-5f;

/// classify_chunk on AVX2, 8 pixels at a time with their features held in registers. After the
/// target centres and the first non-target centres, the pixels of the vector that are still
/// undecided (d_t < d_n) span a box in the scaled feature space; a non-target centre whose
/// squared distance to that box (a lower bound on its distance to each of those pixels) exceeds
/// the largest current d_n among them cannot lower any of their d_n, so it is skipped. The others
/// are evaluated on the whole vector. The minimum over the centres evaluated equals the minimum
/// over all of them on every undecided pixel, so the results are those of the portable loop.
SACCADE_KMEANS_AVX2 void classify_chunk_avx2(int len, const float* ky, const float* ku, const float* kv,
                                             const float* fx, float fy_pos, const CentreArrays& tc, int n,
                                             const CentreArrays& nc, const int* order, int m_all, int first, float decided,
                                             float* d_t, float* d_n, float (*d_ti)[kChunk]) noexcept {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  const int head = std::min(first, m_all);
  // Row terms (dy^2) per centre, as the portable loop computes them.
  alignas(32) float t_row[kMaxTargetCentres];
  for (int i = 0; i < n; ++i) {
    t_row[i] = (tc.py[i] - fy_pos) * (tc.py[i] - fy_pos);
  }
  alignas(32) float n_row[kMaxAllNonTargetCentres];
  for (int j = 0; j < m_all; ++j) {
    n_row[j] = (nc.py[j] - fy_pos) * (nc.py[j] - fy_pos);
  }
  // The centres the first pass takes, as a bit set over centre indices (cleared from the bound's
  // candidates: they are in d_n already).
  constexpr int kWords = (kMaxAllNonTargetCentres + 31) / 32;
  std::uint32_t head_bits[kWords] = {};
  for (int jj = 0; jj < head; ++jj) {
    head_bits[order[jj] / 32] |= 1u << (order[jj] % 32);
  }
  const __m256 lane = _mm256_setr_ps(0, 1, 2, 3, 4, 5, 6, 7);
  const __m256 inf = _mm256_set1_ps(kInf);
  const __m256 neg_inf = _mm256_set1_ps(-kInf);
  for (int q = 0; q < len; q += 8) {
    const __m256 y = _mm256_loadu_ps(ky + q);
    const __m256 u = _mm256_loadu_ps(ku + q);
    const __m256 v = _mm256_loadu_ps(kv + q);
    const __m256 x = _mm256_loadu_ps(fx + q);
    __m256 dt = inf;
    for (int i = 0; i < n; ++i) {
      const __m256 d = distance8(y, u, v, x, tc.y[i], tc.u[i], tc.v[i], tc.px[i], t_row[i]);
      _mm256_storeu_ps(d_ti[i] + q, d);
      dt = _mm256_min_ps(d, dt);  // d < dt ? d : dt, as the portable loop
    }
    _mm256_storeu_ps(d_t + q, dt);
    __m256 dn = inf;
    for (int jj = 0; jj < head; ++jj) {
      const int j = order[jj];
      dn = _mm256_min_ps(distance8(y, u, v, x, nc.y[j], nc.u[j], nc.v[j], nc.px[j], n_row[j]), dn);
    }
    if (head < m_all) {
      const __m256 in_chunk = _mm256_cmp_ps(lane, _mm256_set1_ps(static_cast<float>(len - q)), _CMP_LT_OQ);
      const __m256 undecided =
          _mm256_and_ps(_mm256_cmp_ps(_mm256_mul_ps(_mm256_set1_ps(decided), dt), dn, _CMP_LT_OQ), in_chunk);
      if (_mm256_movemask_ps(undecided) != 0) {
        const __m256 lo_y = _mm256_set1_ps(horizontal_min(_mm256_blendv_ps(inf, y, undecided)));
        const __m256 hi_y = _mm256_set1_ps(horizontal_max(_mm256_blendv_ps(neg_inf, y, undecided)));
        const __m256 lo_u = _mm256_set1_ps(horizontal_min(_mm256_blendv_ps(inf, u, undecided)));
        const __m256 hi_u = _mm256_set1_ps(horizontal_max(_mm256_blendv_ps(neg_inf, u, undecided)));
        const __m256 lo_v = _mm256_set1_ps(horizontal_min(_mm256_blendv_ps(inf, v, undecided)));
        const __m256 hi_v = _mm256_set1_ps(horizontal_max(_mm256_blendv_ps(neg_inf, v, undecided)));
        const __m256 lo_x = _mm256_set1_ps(horizontal_min(_mm256_blendv_ps(inf, x, undecided)));
        const __m256 hi_x = _mm256_set1_ps(horizontal_max(_mm256_blendv_ps(neg_inf, x, undecided)));
        const __m256 threshold = _mm256_set1_ps(horizontal_max(_mm256_blendv_ps(neg_inf, dn, undecided)));
        for (int j0 = 0; j0 < m_all; j0 += 8) {
          // The group's valid centres only: the arrays past m_all are not initialised.
          const __m256i valid = _mm256_castps_si256(
              _mm256_cmp_ps(lane, _mm256_set1_ps(static_cast<float>(m_all - j0)), _CMP_LT_OQ));
          __m256 bound = _mm256_maskload_ps(n_row + j0, valid);
          bound = add_interval_distance_sq(bound, _mm256_maskload_ps(nc.y + j0, valid), lo_y, hi_y);
          bound = add_interval_distance_sq(bound, _mm256_maskload_ps(nc.u + j0, valid), lo_u, hi_u);
          bound = add_interval_distance_sq(bound, _mm256_maskload_ps(nc.v + j0, valid), lo_v, hi_v);
          bound = add_interval_distance_sq(bound, _mm256_maskload_ps(nc.px + j0, valid), lo_x, hi_x);
          const __m256 can_be_nearer =
              _mm256_cmp_ps(_mm256_mul_ps(bound, _mm256_set1_ps(kBoundFactor)), threshold, _CMP_LE_OQ);
          auto bits = static_cast<std::uint32_t>(
              _mm256_movemask_ps(_mm256_and_ps(can_be_nearer, _mm256_castsi256_ps(valid))));
          bits &= ~(head_bits[j0 / 32] >> (j0 % 32)) & 0xffu;
          while (bits != 0) {
            const int j = j0 + __builtin_ctz(bits);
            bits &= bits - 1;
            dn = _mm256_min_ps(distance8(y, u, v, x, nc.y[j], nc.u[j], nc.v[j], nc.px[j], n_row[j]), dn);
          }
        }
      }
    }
    _mm256_storeu_ps(d_n + q, dn);
  }
}
}  // namespace
#endif

bool classify_chunk_uses_avx2() noexcept {
#if defined(SACCADE_KMEANS_HAVE_AVX2_KERNEL)
  return model::cpu_has_avx2();
#else
  return false;
#endif
}

void classify_chunk(int len, const float* ky, const float* ku, const float* kv, const float* fx, float fy_pos,
                    const CentreArrays& tc, int n, const CentreArrays& nc, const int* order, int m_all, int first, float decided,
                    float* d_t, float* d_n, float (*d_ti)[kChunk], ChunkScratch& scratch) noexcept {
#if defined(SACCADE_KMEANS_HAVE_AVX2_KERNEL)
  if (classify_chunk_uses_avx2()) {
    classify_chunk_avx2(len, ky, ku, kv, fx, fy_pos, tc, n, nc, order, m_all, first, decided, d_t, d_n, d_ti);
    return;
  }
#endif
  classify_chunk_portable(len, ky, ku, kv, fx, fy_pos, tc, n, nc, order, m_all, first, decided, d_t, d_n, d_ti,
                          scratch);
}

}  // namespace saccade::estimation::kmeans::internal
