// Fast mode's one-channel background row with AVX-512, 16 pixels at a time; see plane_row.hpp.
// The AVX2 row (plane_line_integral.cpp) line for line on twice the lanes: where the CPU has
// AVX-512 the gathers of the prefix sums, which bound the row, fetch 8 pairs an instruction
// instead of 4.
#include "model/simd_intrinsics.hpp"  // first: see there
#include "model/scene/plane_row.hpp"

#include <algorithm>
#include <stdexcept>

#include "model/cpu_features.hpp"

namespace saccade::model::scene::internal {

#if defined(__x86_64__)
namespace {
#define SACCADE_AVX512 __attribute__((target("avx512f,avx512dq,avx512bw,avx512vl,avx2,fma")))

// 1 / x: the 14-bit estimate and one Newton step.
SACCADE_AVX512 inline __m512 reciprocal(__m512 x) {
  const __m512 r = _mm512_rcp14_ps(x);
  return _mm512_mul_ps(r, _mm512_fnmadd_ps(x, r, _mm512_set1_ps(2.0f)));
}
SACCADE_AVX512 inline __m512 clamp(__m512 v, __m512 lo, __m512 hi) { return _mm512_min_ps(_mm512_max_ps(v, lo), hi); }
SACCADE_AVX512 inline __m512i clamp_index(__m512 v, __m512i hi) {
  return _mm512_min_epi32(_mm512_max_epi32(_mm512_cvttps_epi32(v), _mm512_setzero_si512()), hi);
}
// P[idx] + f (P[idx + 1] - P[idx]) per lane: each adjacent pair is one 64-bit gather element,
// eight to an instruction, deinterleaved by two permutes.
SACCADE_AVX512 inline __m512 lerp_gather(const float* base, __m512i idx, __m512 f) {
  const auto* pairs = reinterpret_cast<const double*>(base);
  const __m512d none = _mm512_setzero_pd();
  const __m512 p07 = _mm512_castpd_ps(_mm512_mask_i32gather_pd(none, 0xFF, _mm512_castsi512_si256(idx), pairs, 4));
  const __m512 p8f =
      _mm512_castpd_ps(_mm512_mask_i32gather_pd(none, 0xFF, _mm512_extracti64x4_epi64(idx, 1), pairs, 4));
  const __m512i even = _mm512_setr_epi32(0, 2, 4, 6, 8, 10, 12, 14, 16, 18, 20, 22, 24, 26, 28, 30);
  const __m512i odd = _mm512_setr_epi32(1, 3, 5, 7, 9, 11, 13, 15, 17, 19, 21, 23, 25, 27, 29, 31);
  const __m512 lo = _mm512_permutex2var_ps(p07, even, p8f), hi = _mm512_permutex2var_ps(p07, odd, p8f);
  return _mm512_fmadd_ps(f, _mm512_sub_ps(hi, lo), lo);
}
// The same for a coherent block (a pan: each column parity's 8 lanes read entries within 32
// floats of one texture row): the two parities' windows of 32 floats are loaded whole and the
// entries picked by permutes, where the gathers fetch them one by one. rel: a lane's index
// minus its parity's window start (rel + 1 < 32). The same values as lerp_gather.
struct Window {
  __m512 even0, even1, odd0, odd1;
};
SACCADE_AVX512 inline Window load_window(const float* even, const float* odd) {
  return {_mm512_loadu_ps(even), _mm512_loadu_ps(even + 16), _mm512_loadu_ps(odd), _mm512_loadu_ps(odd + 16)};
}
SACCADE_AVX512 inline __m512 pick(const Window& w, __m512i rel) {
  constexpr __mmask16 kOddLanes = 0xAAAA;
  return _mm512_mask_blend_ps(kOddLanes, _mm512_permutex2var_ps(w.even0, rel, w.even1),
                              _mm512_permutex2var_ps(w.odd0, rel, w.odd1));
}
SACCADE_AVX512 inline __m512 lerp_window(const Window& w, __m512i rel, __m512 f) {
  const __m512 lo = pick(w, rel), hi = pick(w, _mm512_add_epi32(rel, _mm512_set1_epi32(1)));
  return _mm512_fmadd_ps(f, _mm512_sub_ps(hi, lo), lo);
}
SACCADE_AVX512 void row(const PlaneRow& q, float* out) {
  const __m512 a00 = _mm512_set1_ps(q.h0[0]), a01 = _mm512_set1_ps(q.h0[1]), a02 = _mm512_set1_ps(q.h0[2]);
  const __m512 a10 = _mm512_set1_ps(q.h0[3]), a11 = _mm512_set1_ps(q.h0[4]), a12 = _mm512_set1_ps(q.h0[5]);
  const __m512 a20 = _mm512_set1_ps(q.h0[6]), a21 = _mm512_set1_ps(q.h0[7]), a22 = _mm512_set1_ps(q.h0[8]);
  const __m512 b00 = _mm512_set1_ps(q.h1[0]), b01 = _mm512_set1_ps(q.h1[1]), b02 = _mm512_set1_ps(q.h1[2]);
  const __m512 b10 = _mm512_set1_ps(q.h1[3]), b11 = _mm512_set1_ps(q.h1[4]), b12 = _mm512_set1_ps(q.h1[5]);
  const __m512 b20 = _mm512_set1_ps(q.h1[6]), b21 = _mm512_set1_ps(q.h1[7]), b22 = _mm512_set1_ps(q.h1[8]);
  const __m512 zero = _mm512_setzero_ps(), half_v = _mm512_set1_ps(0.5f), one_v = _mm512_set1_ps(1.0f);
  const __m512 min_w = _mm512_set1_ps(q.min_w), lim = _mm512_set1_ps(q.limit), neg_lim = _mm512_set1_ps(-q.limit);
  const __m512 cols = _mm512_set1_ps(q.cols), rows1 = _mm512_set1_ps(q.rows + 1.0f);
  const __m512 max_rows = _mm512_set1_ps(q.max_piece_rows), half_shade = _mm512_set1_ps(0.5f * q.shade);
  const __m512i last_i = _mm512_set1_epi32(q.last_i), last_j = _mm512_set1_epi32(q.last_j);
  const __m512i stride = _mm512_set1_epi32(q.stride);
  const std::int32_t e = q.offset[0], o = q.offset[1];
  const __m512i offsets = _mm512_setr_epi32(e, o, e, o, e, o, e, o, e, o, e, o, e, o, e, o);
  for (int c = 0; c < q.n; c += 16) {
    const __m512 X = _mm512_loadu_ps(q.x + c), Y = _mm512_loadu_ps(q.y + c);
    const __m512 w0 = _mm512_fmadd_ps(a20, X, _mm512_fmadd_ps(a21, Y, a22));
    const __m512 w1 = _mm512_fmadd_ps(b20, X, _mm512_fmadd_ps(b21, Y, b22));
    const __mmask16 seen = _mm512_cmp_ps_mask(w0, min_w, _CMP_GT_OQ) & _mm512_cmp_ps_mask(w1, min_w, _CMP_GT_OQ);
    const __m512 i0 = reciprocal(_mm512_max_ps(w0, min_w)), i1 = reciprocal(_mm512_max_ps(w1, min_w));
    const __m512 U0 = clamp(_mm512_mul_ps(_mm512_fmadd_ps(a00, X, _mm512_fmadd_ps(a01, Y, a02)), i0), neg_lim, lim);
    const __m512 V0 = clamp(_mm512_mul_ps(_mm512_fmadd_ps(a10, X, _mm512_fmadd_ps(a11, Y, a12)), i0), neg_lim, lim);
    const __m512 U1 = clamp(_mm512_mul_ps(_mm512_fmadd_ps(b00, X, _mm512_fmadd_ps(b01, Y, b02)), i1), neg_lim, lim);
    const __m512 V1 = clamp(_mm512_mul_ps(_mm512_fmadd_ps(b10, X, _mm512_fmadd_ps(b11, Y, b12)), i1), neg_lim, lim);
    const __m512 du = _mm512_sub_ps(U1, U0), dv = _mm512_sub_ps(V1, V0);
    const __mmask16 one_piece = _mm512_cmp_ps_mask(_mm512_abs_ps(dv), max_rows, _CMP_LT_OQ) & seen;
    if (const __mmask16 crossing = seen & static_cast<__mmask16>(~one_piece); crossing != 0) {
      // A segment of the block crosses texture rows: segment_mean's pieces for all 16 lanes (a
      // one-piece lane is its one piece), the lanes' piece counts masked (as the AVX2 row).
      const __m512i pieces = _mm512_min_epi32(
          _mm512_add_epi32(_mm512_cvttps_epi32(_mm512_div_ps(_mm512_abs_ps(dv), max_rows)), _mm512_set1_epi32(1)),
          _mm512_set1_epi32(kMaxPieces));
      const __m512 pieces_f = _mm512_cvtepi32_ps(pieces);
      const __m512 half_p = _mm512_max_ps(half_v, _mm512_div_ps(_mm512_mul_ps(half_v, _mm512_abs_ps(du)), pieces_f));
      const __m512 a_off = _mm512_sub_ps(half_v, half_p), b_off = _mm512_add_ps(half_p, half_v);
      const int most = _mm512_mask_reduce_max_epi32(seen, pieces);
      __m512 sum = zero;
      for (int k = 0; k < std::max(most, 1); ++k) {
        const __m512 s = _mm512_div_ps(_mm512_set1_ps(static_cast<float>(k) + 0.5f), pieces_f);
        const __m512 uc = _mm512_fmadd_ps(s, du, U0), vc = _mm512_fmadd_ps(s, dv, V0);
        const __m512 pa = clamp(_mm512_add_ps(uc, a_off), zero, cols), pb = clamp(_mm512_add_ps(uc, b_off), zero, cols);
        const __m512 py = clamp(_mm512_add_ps(vc, one_v), zero, rows1);
        const __m512i pia = clamp_index(pa, last_i), pib = clamp_index(pb, last_i), pj = clamp_index(py, last_j);
        const __m512 pfa = _mm512_sub_ps(pa, _mm512_cvtepi32_ps(pia)), pfb = _mm512_sub_ps(pb, _mm512_cvtepi32_ps(pib));
        const __m512 pwy = _mm512_sub_ps(py, _mm512_cvtepi32_ps(pj));
        const __m512i prow = _mm512_add_epi32(offsets, _mm512_mullo_epi32(pj, stride));
        const __m512i pga = _mm512_add_epi32(prow, pia), pgb = _mm512_add_epi32(prow, pib);
        const __m512 d0 = _mm512_sub_ps(lerp_gather(q.base, pgb, pfb), lerp_gather(q.base, pga, pfa));
        const __m512 d1 = _mm512_sub_ps(lerp_gather(q.base, _mm512_add_epi32(pgb, stride), pfb),
                                        lerp_gather(q.base, _mm512_add_epi32(pga, stride), pfa));
        const __mmask16 active = _mm512_cmpgt_epi32_mask(pieces, _mm512_set1_epi32(k));
        sum = _mm512_mask_add_ps(sum, active, sum, _mm512_fmadd_ps(pwy, _mm512_sub_ps(d1, d0), d0));
      }
      const __m512 piece_scale = _mm512_div_ps(_mm512_mul_ps(half_shade, reciprocal(half_p)), pieces_f);
      _mm512_storeu_ps(out + c, _mm512_maskz_mov_ps(seen, _mm512_mul_ps(sum, piece_scale)));
      continue;
    }
    const __m512 half = _mm512_max_ps(half_v, _mm512_mul_ps(half_v, _mm512_abs_ps(du)));
    const __m512 um = _mm512_mul_ps(half_v, _mm512_add_ps(U0, U1)), vm = _mm512_mul_ps(half_v, _mm512_add_ps(V0, V1));
    const __m512 a = clamp(_mm512_add_ps(_mm512_sub_ps(um, half), half_v), zero, cols);
    const __m512 b = clamp(_mm512_add_ps(_mm512_add_ps(um, half), half_v), zero, cols);
    const __m512 yy = clamp(_mm512_add_ps(vm, one_v), zero, rows1);
    const __m512i ia = clamp_index(a, last_i), ib = clamp_index(b, last_i), j = clamp_index(yy, last_j);
    const __m512 fa = _mm512_sub_ps(a, _mm512_cvtepi32_ps(ia)), fb = _mm512_sub_ps(b, _mm512_cvtepi32_ps(ib));
    const __m512 wy = _mm512_sub_ps(yy, _mm512_cvtepi32_ps(j));
    const __m512 scale = _mm512_mul_ps(half_shade, reciprocal(half));
    const __m512i row0 = _mm512_add_epi32(offsets, _mm512_mullo_epi32(j, stride));
    const __m512i ga = _mm512_add_epi32(row0, ia), gb = _mm512_add_epi32(row0, ib);
    const __m512i ga1 = _mm512_add_epi32(ga, stride), gb1 = _mm512_add_epi32(gb, stride);
    // Gathers do not wake the hardware prefetcher: ask for what the next image rows will read
    // (two and three texture rows further, both channels, at the block's two ends).
    alignas(64) std::int32_t ga_l[16];
    _mm512_store_si512(ga_l, ga);
    for (const int k : {0, 1, 14, 15}) {
      const std::int32_t at = ga_l[k];
      _mm_prefetch(reinterpret_cast<const char*>(q.base + at + 2 * q.stride), _MM_HINT_T0);
      _mm_prefetch(reinterpret_cast<const char*>(q.base + at + 3 * q.stride), _MM_HINT_T0);
    }
    // A coherent block: the lanes' texture rows j are one or two adjacent rows, and each column
    // parity's entries ia .. ib + 1 lie within 32 floats. Then the rows j_lo, j_lo + 1 (and
    // j_lo + 2 where the block straddles two rows) are read as windows, else by gathers. The
    // windows start at the smaller of the block's first and last lanes of each parity (the
    // ends of a monotonic row); the vector tests below decide whether every lane fits.
    constexpr __mmask16 kOddLanes = 0xAAAA;
    alignas(64) std::int32_t ia_l[16], j_l[16];
    _mm512_store_si512(ia_l, ia);
    _mm512_store_si512(j_l, j);
    const std::int32_t j_lo = std::min(j_l[0], j_l[15]);
    const std::int32_t even_lo = std::min(ia_l[0], ia_l[14]), odd_lo = std::min(ia_l[1], ia_l[15]);
    const __m512i origin = _mm512_mask_blend_epi32(kOddLanes, _mm512_set1_epi32(even_lo), _mm512_set1_epi32(odd_lo));
    const __m512i ra = _mm512_sub_epi32(ia, origin), rb = _mm512_sub_epi32(ib, origin);
    const __m512i dj = _mm512_sub_epi32(j, _mm512_set1_epi32(j_lo));
    const __mmask16 upper = _mm512_cmpgt_epi32_mask(dj, _mm512_setzero_si512());
    const std::int32_t even_at = e + j_lo * q.stride + even_lo, odd_at = o + j_lo * q.stride + odd_lo;
    const bool coherent = _mm512_cmple_epu32_mask(dj, _mm512_set1_epi32(1)) == 0xFFFF &&
                          _mm512_cmpge_epi32_mask(ra, _mm512_setzero_si512()) == 0xFFFF &&
                          _mm512_cmplt_epi32_mask(rb, _mm512_set1_epi32(31)) == 0xFFFF &&
                          std::max(even_at, odd_at) + 2 * q.stride + 32 <= q.floats;
    __m512 d0, d1;
    if (coherent) {
      const float *even = q.base + even_at, *odd = q.base + odd_at;
      const Window row0 = load_window(even, odd), row1 = load_window(even + q.stride, odd + q.stride);
      const __m512 a1 = lerp_window(row1, ra, fa), b1 = lerp_window(row1, rb, fb);
      if (upper == 0) {
        d0 = _mm512_sub_ps(lerp_window(row0, rb, fb), lerp_window(row0, ra, fa));
        d1 = _mm512_sub_ps(b1, a1);
      } else {
        // Lanes on row j_lo + 1 read rows j_lo + 1 and j_lo + 2.
        const Window row2 = load_window(even + 2 * q.stride, odd + 2 * q.stride);
        d0 = _mm512_mask_blend_ps(upper, _mm512_sub_ps(lerp_window(row0, rb, fb), lerp_window(row0, ra, fa)), _mm512_sub_ps(b1, a1));
        d1 = _mm512_mask_blend_ps(upper, _mm512_sub_ps(b1, a1),
                                  _mm512_sub_ps(lerp_window(row2, rb, fb), lerp_window(row2, ra, fa)));
      }
    } else {
      d0 = _mm512_sub_ps(lerp_gather(q.base, gb, fb), lerp_gather(q.base, ga, fa));
      d1 = _mm512_sub_ps(lerp_gather(q.base, gb1, fb), lerp_gather(q.base, ga1, fa));
    }
    const __m512 m = _mm512_mul_ps(_mm512_fmadd_ps(wy, _mm512_sub_ps(d1, d0), d0), scale);
    _mm512_storeu_ps(out + c, _mm512_maskz_mov_ps(one_piece, m));
  }
}
}  // namespace
#endif

bool plane_row_avx512_available() { return model::cpu_has_avx512(); }

void plane_row_avx512(const PlaneRow& q, float* out) {
#if defined(__x86_64__)
  if (plane_row_avx512_available()) {
    row(q, out);
    return;
  }
#endif
  throw std::logic_error("plane_row_avx512: this CPU has no AVX-512 (check plane_row_avx512_available)");
}

}  // namespace saccade::model::scene::internal
