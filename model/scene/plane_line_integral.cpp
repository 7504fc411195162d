// Prefix-sum texture and the per-pixel segment mean; the method is in plane_line_integral.hpp.
#include "model/scene/plane_line_integral.hpp"
#include "model/cpu_features.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#if defined(__x86_64__)
#include <immintrin.h>
#endif
#include <type_traits>
#include <vector>

#include "model/scene/plane_row.hpp"
#include "model/scene/renderer.hpp"
#include "model/scene/row_parallel.hpp"

namespace saccade::model::scene {

PixelRays::PixelRays(const optics::CameraIntrinsics& K) : width_(K.width()), height_(K.height()) {
  const optics::Distortion& d = K.distortion();
  key_ = {K.fx(), K.fy(), K.cx(), K.cy(), d.k1, d.k2, d.p1, d.p2, d.k3};
  affine_ = d.k1 == 0.0 && d.k2 == 0.0 && d.p1 == 0.0 && d.p2 == 0.0 && d.k3 == 0.0;
  Eigen::Matrix3d Km;
  Km << K.fx(), 0, K.cx(), 0, K.fy(), K.cy(), 0, 0, 1;
  K_inv_ = Km.inverse();
  if (affine_) return;
  xy_.create(height_, width_, CV_32FC2);
  for (int r = 0; r < height_; ++r) {
    auto* row = xy_.ptr<cv::Vec2f>(r);
    for (int c = 0; c < width_; ++c) {
      const Eigen::Vector2d xy = K.undistort(Eigen::Vector2d(c, r));
      row[c] = cv::Vec2f(static_cast<float>(xy.x()), static_cast<float>(xy.y()));
    }
  }
}

bool PixelRays::made_from(const optics::CameraIntrinsics& K) const {
  const optics::Distortion& d = K.distortion();
  const std::array<double, 9> key{K.fx(), K.fy(), K.cx(), K.cy(), d.k1, d.k2, d.p1, d.p2, d.k3};
  return key == key_ && K.width() == width_ && K.height() == height_;
}

PrefilteredPlaneTexture::PrefilteredPlaneTexture(const cv::Mat& texture_rgb, double disc_diameter) {
  CV_Assert(texture_rgb.type() == CV_32FC3);
  if (disc_diameter > 1.0) {
    // Outside its extent the plane is black, so the disc sees zeros there.
    cv::filter2D(texture_rgb, filtered_, -1, SceneRenderer::disc_kernel(disc_diameter), cv::Point(-1, -1), 0,
                 cv::BORDER_CONSTANT);
  } else {
    filtered_ = texture_rgb;
  }
}

namespace {
// Row prefix sums of `filtered` accumulated in double (a row holds thousands of texels);
// write(j, i, sums) stores entry i of padded row j + 1.
template <class Write>
void prefix_sums(const cv::Mat& filtered, Write&& write) {
  for (int j = 0; j < filtered.rows; ++j) {
    const auto* t = filtered.ptr<cv::Vec3f>(j);
    double sum[3] = {0.0, 0.0, 0.0};
    for (int i = 0; i < filtered.cols; ++i) {
      for (int k = 0; k < 3; ++k) sum[k] += t[i][k];
      write(j + 1, i + 1, sum);
    }
  }
}
}  // namespace

const cv::Mat& PrefilteredPlaneTexture::rgba() const {
  std::call_once(rgba_once_, [this] {
    rgba_ = cv::Mat::zeros(rows() + 2, cols() + 1, CV_32FC4);
    prefix_sums(filtered_, [this](int j, int i, const double* s) {
      rgba_.ptr<cv::Vec4f>(j)[i] =
          cv::Vec4f(static_cast<float>(s[0]), static_cast<float>(s[1]), static_cast<float>(s[2]), 0.0f);
    });
  });
  return rgba_;
}

const cv::Mat& PrefilteredPlaneTexture::planes() const {
  std::call_once(planes_once_, [this] {
    const int padded_rows = rows() + 2;
    planes_ = cv::Mat::zeros(3 * padded_rows, cols() + 1, CV_32FC1);
    prefix_sums(filtered_, [this, padded_rows](int j, int i, const double* s) {
      for (int c = 0; c < 3; ++c) planes_.ptr<float>(c * padded_rows + j)[i] = static_cast<float>(s[c]);
    });
  });
  return planes_;
}

cv::Mat PrefilteredPlaneTexture::plane(int k) const {
  const int padded_rows = rows() + 2;
  return planes().rowRange(k * padded_rows, (k + 1) * padded_rows);
}

Eigen::Matrix3d plane_texture_map(const BackgroundSettings& s, const cv::Size& texture_size, const Eigen::Isometry3d& X_WC) {
  // The ray d = R (x, y, 1) from the optical centre c meets z = D at c + t d, t = (D - c_z)/d_z,
  // whose texture coordinates are u = (X + W/2)/texel - 1/2, v = (Y + H/2)/texel_y - 1/2:
  // (u, v, 1) ~ A d with A below (the homography of the reference renderer's warp).
  const double texel = s.width / texture_size.width, texel_y = s.height / texture_size.height;
  const Eigen::Vector3d c = X_WC.translation();
  const double depth = s.distance - c.z();
  Eigen::Matrix3d A;
  A << depth / texel, 0, (c.x() + 0.5 * s.width) / texel - 0.5, 0, depth / texel_y, (c.y() + 0.5 * s.height) / texel_y - 0.5,
      0, 0, 1;
  // A camera behind the plane sees nothing of it: w = d_z flips sign with depth.
  if (!(depth > 0.0)) A.row(2).setZero();
  return A * X_WC.linear();
}

namespace {

using Rgba = Eigen::Array4f;

using internal::kMaxPieceRows;
using internal::kMaxPieces;
using internal::PlaneRow;

// A prefix-sum table in one of the two layouts: E floats an entry (4: RGBA, value Rgba; 1: one
// channel's plane, value float).
template <int E>
struct Table {
  using Value = std::conditional_t<E == 4, Rgba, float>;
  const float* base;
  std::ptrdiff_t stride;  // floats from one padded row to the next
  int cols, rows;

  static Value load(const float* p) {
    if constexpr (E == 4) {
      return Eigen::Map<const Rgba>(p);
    } else {
      return *p;
    }
  }
  // Prefix sum of padded row j at position p in [0, cols] (linear between entries).
  Value prefix_at(int j, float p) const {
    const int i = std::min(static_cast<int>(p), cols - 1);
    const float f = p - static_cast<float>(i);
    const float* e = base + j * stride + E * i;
    const Value a = load(e), b = load(e + E);
    return a + f * (b - a);
  }
  // Mean of the texture along its row direction over texture u in [u - half, u + half] (half
  // >= 1/2) at texture row v, linear between rows.
  Value row_mean(float u, float v, float half) const {
    const float a = std::clamp(u - half + 0.5f, 0.0f, static_cast<float>(cols));
    const float b = std::clamp(u + half + 0.5f, 0.0f, static_cast<float>(cols));
    const float y = std::clamp(v + 1.0f, 0.0f, static_cast<float>(rows) + 1.0f);
    const int j = std::min(static_cast<int>(y), rows);
    const float wy = y - static_cast<float>(j);
    const Value d0 = prefix_at(j, b) - prefix_at(j, a);
    const Value d1 = prefix_at(j + 1, b) - prefix_at(j + 1, a);
    return (d0 + wy * (d1 - d0)) * (0.5f / half);
  }
  // Mean along the segment (u0, v0) -> (u1, v1): pieces that each cross fewer than
  // kMaxPieceRows texture rows.
  Value segment_mean(float u0, float v0, float u1, float v1) const {
    const float du = u1 - u0, dv = v1 - v0;
    const int pieces = std::min(kMaxPieces, 1 + static_cast<int>(std::abs(dv) / kMaxPieceRows));
    const float half = std::max(0.5f, 0.5f * std::abs(du) / static_cast<float>(pieces));
    if (pieces == 1) return row_mean(u0 + 0.5f * du, v0 + 0.5f * dv, half);
    Value sum = row_mean(u0 + 0.5f * du / static_cast<float>(pieces), v0 + 0.5f * dv / static_cast<float>(pieces), half);
    for (int k = 1; k < pieces; ++k) {
      const float s = (static_cast<float>(k) + 0.5f) / static_cast<float>(pieces);
      sum += row_mean(u0 + s * du, v0 + s * dv, half);
    }
    return sum / static_cast<float>(pieces);
  }
};

template <int E>
Table<E> table_of(const cv::Mat& m, const PrefilteredPlaneTexture& t) {
  return {m.ptr<float>(0), m.ptr<float>(1) - m.ptr<float>(0), t.cols(), t.rows()};
}

// The row, 8 pixels at a time with AVX2 and FMA (PlaneRow, plane_row.hpp, says what a row
// kernel computes and writes).
#if defined(__x86_64__)
#define SACCADE_PLANE_AVX2 1
#define SACCADE_AVX2 __attribute__((target("avx2,fma")))
// Helpers of the AVX2 row (a lambda would not inherit the target attribute).
// 1 / x to about 1e-7 relative: the 12-bit estimate and one Newton step (a division costs more).
SACCADE_AVX2 inline __m256 reciprocal_avx2(__m256 x) {
  const __m256 r = _mm256_rcp_ps(x);
  return _mm256_mul_ps(r, _mm256_fnmadd_ps(x, r, _mm256_set1_ps(2.0f)));
}
// e + f (e' - e) of two adjacent RGBA entries e, e' loaded as one 8-float vector.
SACCADE_AVX2 inline __m128 lerp_pair_avx2(__m256 pair, __m128 f) {
  const __m128 lo = _mm256_castps256_ps128(pair), hi = _mm256_extractf128_ps(pair, 1);
  return _mm_fmadd_ps(f, _mm_sub_ps(hi, lo), lo);
}
SACCADE_AVX2 inline __m256 clamp_avx2(__m256 v, __m256 lo, __m256 hi) { return _mm256_min_ps(_mm256_max_ps(v, lo), hi); }
// P[idx] + f (P[idx + 1] - P[idx]) per lane: each adjacent pair (P[idx], P[idx + 1]) is one 64-bit
// gather element (half the gathers of loading them one by one), deinterleaved afterwards.
SACCADE_AVX2 inline __m256 lerp_gather_avx2(const float* base, __m256i idx, __m256 f) {
  const auto* pairs = reinterpret_cast<const double*>(base);
  // (The masked form: the unmasked one trips GCC 12's -Wmaybe-uninitialized in its own header.)
  const __m256d all = _mm256_castsi256_pd(_mm256_set1_epi64x(-1)), none = _mm256_setzero_pd();
  const __m256 p03 = _mm256_castpd_ps(_mm256_mask_i32gather_pd(none, pairs, _mm256_castsi256_si128(idx), all, 4));
  const __m256 p47 = _mm256_castpd_ps(_mm256_mask_i32gather_pd(none, pairs, _mm256_extracti128_si256(idx, 1), all, 4));
  // shuffle_ps takes lanes (0 1 4 5 | 2 3 6 7); the 64-bit permute restores 0..7.
  const __m256 lo = _mm256_castpd_ps(_mm256_permute4x64_pd(_mm256_castps_pd(_mm256_shuffle_ps(p03, p47, 0x88)), 0xD8));
  const __m256 hi = _mm256_castpd_ps(_mm256_permute4x64_pd(_mm256_castps_pd(_mm256_shuffle_ps(p03, p47, 0xDD)), 0xD8));
  return _mm256_fmadd_ps(f, _mm256_sub_ps(hi, lo), lo);
}

// Table<4>::row_mean of one piece before its 1 / (2 half): the prefix-sum entries at the piece's
// ends a and b (entry and successor, one 32-byte load each) in padded rows j and j + 1 (ra, rb
// in row j; the next row `stride` floats on), lerped by fa, fb, the rows by wy.
SACCADE_AVX2 inline __m128 rgba_piece_avx2(const float* ra, const float* rb, std::int32_t stride, float fa, float fb,
                                           float wy) {
  const __m128 fa1 = _mm_set1_ps(fa), fb1 = _mm_set1_ps(fb);
  const __m256 pa0 = _mm256_loadu_ps(ra), pb0 = _mm256_loadu_ps(rb);
  const __m256 pa1 = _mm256_loadu_ps(ra + stride), pb1 = _mm256_loadu_ps(rb + stride);
  const __m128 d0 = _mm_sub_ps(lerp_pair_avx2(pb0, fb1), lerp_pair_avx2(pa0, fa1));
  const __m128 d1 = _mm_sub_ps(lerp_pair_avx2(pb1, fb1), lerp_pair_avx2(pa1, fa1));
  return _mm_fmadd_ps(_mm_set1_ps(wy), _mm_sub_ps(d1, d0), d0);
}

// Table<4>::segment_mean of one pixel's segment, times the shade, each piece by rgba_piece_avx2
// (the same arithmetic up to rounding: the pieces' common 1 / (2 half) is applied once). The
// RGBA row's pixels whose segment crosses texture rows (the pendulum's tilts: 43 % of a
// wall-clock Oike run's CPU in scalar code before).
SACCADE_AVX2 inline __m128 segment_mean_rgba_avx2(const PlaneRow& q, float u0, float v0, float u1, float v1) {
  const float du = u1 - u0, dv = v1 - v0;
  const int pieces = std::min(kMaxPieces, 1 + static_cast<int>(std::abs(dv) / q.max_piece_rows));
  const float pieces_f = static_cast<float>(pieces);
  const float half = std::max(0.5f, 0.5f * std::abs(du) / pieces_f);
  const float rows1 = q.rows + 1.0f;
  __m128 sum = _mm_setzero_ps();
  for (int k = 0; k < pieces; ++k) {
    const float s = (static_cast<float>(k) + 0.5f) / pieces_f;
    const float uc = u0 + s * du, vc = v0 + s * dv;
    const float a = std::clamp(uc - half + 0.5f, 0.0f, q.cols), b = std::clamp(uc + half + 0.5f, 0.0f, q.cols);
    const float y = std::clamp(vc + 1.0f, 0.0f, rows1);
    const int ia = std::min(static_cast<int>(a), q.last_i), ib = std::min(static_cast<int>(b), q.last_i);
    const int j = std::min(static_cast<int>(y), q.last_j);
    const float* r0 = q.base + static_cast<std::ptrdiff_t>(j) * q.stride;
    sum = _mm_add_ps(sum, rgba_piece_avx2(r0 + 4 * ia, r0 + 4 * ib, q.stride, a - static_cast<float>(ia),
                                          b - static_cast<float>(ib), y - static_cast<float>(j)));
  }
  return _mm_mul_ps(sum, _mm_set1_ps(0.5f * q.shade / (half * pieces_f)));
}

// kRgba: the same for the RGBA table (offsets unused, stride in floats, 4 floats an entry); out
// is then the RGB image row (3 floats a pixel, `width` pixels: each pixel's RGBA is one 16-byte
// store whose fourth float the next pixel overwrites; the row's last pixel is stored as three
// floats, so nothing beyond the row is touched). The two entries a lerp needs are one 32-byte
// load per pixel.
template <bool kRgba>
SACCADE_AVX2 void plane_row_avx2(const PlaneRow& q, float* out) {
  const __m256 a00 = _mm256_set1_ps(q.h0[0]), a01 = _mm256_set1_ps(q.h0[1]), a02 = _mm256_set1_ps(q.h0[2]);
  const __m256 a10 = _mm256_set1_ps(q.h0[3]), a11 = _mm256_set1_ps(q.h0[4]), a12 = _mm256_set1_ps(q.h0[5]);
  const __m256 a20 = _mm256_set1_ps(q.h0[6]), a21 = _mm256_set1_ps(q.h0[7]), a22 = _mm256_set1_ps(q.h0[8]);
  const __m256 b00 = _mm256_set1_ps(q.h1[0]), b01 = _mm256_set1_ps(q.h1[1]), b02 = _mm256_set1_ps(q.h1[2]);
  const __m256 b10 = _mm256_set1_ps(q.h1[3]), b11 = _mm256_set1_ps(q.h1[4]), b12 = _mm256_set1_ps(q.h1[5]);
  const __m256 b20 = _mm256_set1_ps(q.h1[6]), b21 = _mm256_set1_ps(q.h1[7]), b22 = _mm256_set1_ps(q.h1[8]);
  const __m256 zero = _mm256_setzero_ps(), half_v = _mm256_set1_ps(0.5f), one_v = _mm256_set1_ps(1.0f);
  const __m256 min_w = _mm256_set1_ps(q.min_w), lim = _mm256_set1_ps(q.limit), neg_lim = _mm256_set1_ps(-q.limit);
  const __m256 cols = _mm256_set1_ps(q.cols), rows1 = _mm256_set1_ps(q.rows + 1.0f);
  const __m256 max_rows = _mm256_set1_ps(q.max_piece_rows), half_shade = _mm256_set1_ps(0.5f * q.shade);
  const __m256 sign = _mm256_set1_ps(-0.0f);
  const __m256i last_i = _mm256_set1_epi32(q.last_i), last_j = _mm256_set1_epi32(q.last_j), izero = _mm256_setzero_si256();
  const __m256i stride = _mm256_set1_epi32(q.stride);
  const __m256i offsets = _mm256_setr_epi32(q.offset[0], q.offset[1], q.offset[0], q.offset[1], q.offset[0], q.offset[1],
                                            q.offset[0], q.offset[1]);
  for (int c = 0; c < q.n; c += 8) {
    const __m256 X = _mm256_loadu_ps(q.x + c), Y = _mm256_loadu_ps(q.y + c);
    const __m256 w0 = _mm256_fmadd_ps(a20, X, _mm256_fmadd_ps(a21, Y, a22));
    const __m256 w1 = _mm256_fmadd_ps(b20, X, _mm256_fmadd_ps(b21, Y, b22));
    const __m256 seen = _mm256_and_ps(_mm256_cmp_ps(w0, min_w, _CMP_GT_OQ), _mm256_cmp_ps(w1, min_w, _CMP_GT_OQ));
    const __m256 i0 = reciprocal_avx2(_mm256_max_ps(w0, min_w)), i1 = reciprocal_avx2(_mm256_max_ps(w1, min_w));
    const __m256 U0 = clamp_avx2(_mm256_mul_ps(_mm256_fmadd_ps(a00, X, _mm256_fmadd_ps(a01, Y, a02)), i0), neg_lim, lim);
    const __m256 V0 = clamp_avx2(_mm256_mul_ps(_mm256_fmadd_ps(a10, X, _mm256_fmadd_ps(a11, Y, a12)), i0), neg_lim, lim);
    const __m256 U1 = clamp_avx2(_mm256_mul_ps(_mm256_fmadd_ps(b00, X, _mm256_fmadd_ps(b01, Y, b02)), i1), neg_lim, lim);
    const __m256 V1 = clamp_avx2(_mm256_mul_ps(_mm256_fmadd_ps(b10, X, _mm256_fmadd_ps(b11, Y, b12)), i1), neg_lim, lim);
    const __m256 one_piece = _mm256_and_ps(_mm256_cmp_ps(_mm256_andnot_ps(sign, _mm256_sub_ps(V1, V0)), max_rows, _CMP_LT_OQ), seen);
    const int general_bits = _mm256_movemask_ps(_mm256_andnot_ps(one_piece, seen));
    const __m256 half = _mm256_max_ps(half_v, _mm256_mul_ps(half_v, _mm256_andnot_ps(sign, _mm256_sub_ps(U1, U0))));
    const __m256 um = _mm256_mul_ps(half_v, _mm256_add_ps(U0, U1)), vm = _mm256_mul_ps(half_v, _mm256_add_ps(V0, V1));
    const __m256 a = _mm256_min_ps(_mm256_max_ps(_mm256_add_ps(_mm256_sub_ps(um, half), half_v), zero), cols);
    const __m256 b = _mm256_min_ps(_mm256_max_ps(_mm256_add_ps(_mm256_add_ps(um, half), half_v), zero), cols);
    const __m256 yy = _mm256_min_ps(_mm256_max_ps(_mm256_add_ps(vm, one_v), zero), rows1);
    const __m256i ia = _mm256_min_epi32(_mm256_max_epi32(_mm256_cvttps_epi32(a), izero), last_i);
    const __m256i ib = _mm256_min_epi32(_mm256_max_epi32(_mm256_cvttps_epi32(b), izero), last_i);
    const __m256i j = _mm256_min_epi32(_mm256_max_epi32(_mm256_cvttps_epi32(yy), izero), last_j);
    const __m256 fa = _mm256_sub_ps(a, _mm256_cvtepi32_ps(ia)), fb = _mm256_sub_ps(b, _mm256_cvtepi32_ps(ib));
    const __m256 wy = _mm256_sub_ps(yy, _mm256_cvtepi32_ps(j));
    const __m256 scale = _mm256_mul_ps(half_shade, reciprocal_avx2(half));
    if constexpr (kRgba) {
      const __m256i row0 = _mm256_mullo_epi32(j, stride);
      alignas(32) std::int32_t ga[8], gb[8];
      alignas(32) float fa_l[8], fb_l[8], wy_l[8], scale_l[8], one_l[8], u0_l[8], v0_l[8], u1_l[8], v1_l[8];
      if (general_bits != 0) {
        _mm256_store_ps(u0_l, U0);
        _mm256_store_ps(v0_l, V0);
        _mm256_store_ps(u1_l, U1);
        _mm256_store_ps(v1_l, V1);
      }
      _mm256_store_si256(reinterpret_cast<__m256i*>(ga), _mm256_add_epi32(row0, _mm256_slli_epi32(ia, 2)));
      _mm256_store_si256(reinterpret_cast<__m256i*>(gb), _mm256_add_epi32(row0, _mm256_slli_epi32(ib, 2)));
      _mm256_store_ps(fa_l, fa);
      _mm256_store_ps(fb_l, fb);
      _mm256_store_ps(wy_l, wy);
      _mm256_store_ps(scale_l, scale);
      _mm256_store_ps(one_l, one_piece);
      _mm_prefetch(reinterpret_cast<const char*>(q.base + ga[0] + 2 * q.stride), _MM_HINT_T0);
      _mm_prefetch(reinterpret_cast<const char*>(q.base + ga[7] + 2 * q.stride), _MM_HINT_T0);
      _mm_prefetch(reinterpret_cast<const char*>(q.base + ga[0] + 3 * q.stride), _MM_HINT_T0);
      _mm_prefetch(reinterpret_cast<const char*>(q.base + ga[7] + 3 * q.stride), _MM_HINT_T0);
      for (int l = 0; l < 8; ++l) {
        if (c + l >= q.width) break;
        float* o = out + 3 * (c + l);
        const bool last = c + l == q.width - 1;
        __m128 m;
        if (one_l[l] != 0.0f) {
          m = _mm_mul_ps(rgba_piece_avx2(q.base + ga[l], q.base + gb[l], q.stride, fa_l[l], fb_l[l], wy_l[l]),
                         _mm_set1_ps(scale_l[l]));
        } else if ((general_bits >> l) & 1) {
          m = segment_mean_rgba_avx2(q, u0_l[l], v0_l[l], u1_l[l], v1_l[l]);
        } else {
          m = _mm_setzero_ps();
        }
        if (last) {
          alignas(16) float rgba[4];
          _mm_store_ps(rgba, m);
          std::copy_n(rgba, 3, o);
        } else {
          _mm_storeu_ps(o, m);
        }
      }
      continue;
    }
    if (general_bits != 0) {
      // Some segment of the block crosses texture rows (a fast rotation, e.g. a saccade):
      // segment_mean's pieces for all 8 lanes (a one-piece lane is its one piece), the same
      // arithmetic up to rounding, the lanes' piece counts masked.
      const __m256 du = _mm256_sub_ps(U1, U0), dv = _mm256_sub_ps(V1, V0);
      const __m256i pieces = _mm256_min_epi32(
          _mm256_add_epi32(_mm256_cvttps_epi32(_mm256_div_ps(_mm256_andnot_ps(sign, dv), max_rows)), _mm256_set1_epi32(1)),
          _mm256_set1_epi32(kMaxPieces));
      const __m256 pieces_f = _mm256_cvtepi32_ps(pieces);
      const __m256 half_p = _mm256_max_ps(half_v, _mm256_div_ps(_mm256_mul_ps(half_v, _mm256_andnot_ps(sign, du)), pieces_f));
      const __m256 a_off = _mm256_sub_ps(half_v, half_p), b_off = _mm256_add_ps(half_p, half_v);
      alignas(32) std::int32_t count[8];
      _mm256_store_si256(reinterpret_cast<__m256i*>(count), pieces);
      const int seen_bits = _mm256_movemask_ps(seen);
      int most = 1;
      for (int l = 0; l < 8; ++l) {
        if ((seen_bits >> l) & 1) most = std::max(most, count[l]);
      }
      __m256 sum = zero;
      for (int k = 0; k < most; ++k) {
        const __m256 s = _mm256_div_ps(_mm256_set1_ps(static_cast<float>(k) + 0.5f), pieces_f);
        const __m256 uc = _mm256_fmadd_ps(s, du, U0), vc = _mm256_fmadd_ps(s, dv, V0);
        const __m256 pa = clamp_avx2(_mm256_add_ps(uc, a_off), zero, cols), pb = clamp_avx2(_mm256_add_ps(uc, b_off), zero, cols);
        const __m256 py = clamp_avx2(_mm256_add_ps(vc, one_v), zero, rows1);
        const __m256i pia = _mm256_min_epi32(_mm256_max_epi32(_mm256_cvttps_epi32(pa), izero), last_i);
        const __m256i pib = _mm256_min_epi32(_mm256_max_epi32(_mm256_cvttps_epi32(pb), izero), last_i);
        const __m256i pj = _mm256_min_epi32(_mm256_max_epi32(_mm256_cvttps_epi32(py), izero), last_j);
        const __m256 pfa = _mm256_sub_ps(pa, _mm256_cvtepi32_ps(pia)), pfb = _mm256_sub_ps(pb, _mm256_cvtepi32_ps(pib));
        const __m256 pwy = _mm256_sub_ps(py, _mm256_cvtepi32_ps(pj));
        const __m256i prow = _mm256_add_epi32(offsets, _mm256_mullo_epi32(pj, stride));
        const __m256i pga = _mm256_add_epi32(prow, pia), pgb = _mm256_add_epi32(prow, pib);
        const __m256 d0 = _mm256_sub_ps(lerp_gather_avx2(q.base, pgb, pfb), lerp_gather_avx2(q.base, pga, pfa));
        const __m256 d1 = _mm256_sub_ps(lerp_gather_avx2(q.base, _mm256_add_epi32(pgb, stride), pfb),
                                        lerp_gather_avx2(q.base, _mm256_add_epi32(pga, stride), pfa));
        const __m256 active = _mm256_castsi256_ps(_mm256_cmpgt_epi32(pieces, _mm256_set1_epi32(k)));
        sum = _mm256_add_ps(sum, _mm256_and_ps(_mm256_fmadd_ps(pwy, _mm256_sub_ps(d1, d0), d0), active));
      }
      const __m256 piece_scale = _mm256_div_ps(_mm256_mul_ps(half_shade, reciprocal_avx2(half_p)), pieces_f);
      _mm256_storeu_ps(out + c, _mm256_and_ps(_mm256_mul_ps(sum, piece_scale), seen));
      continue;
    }
    const __m256i row0 = _mm256_add_epi32(offsets, _mm256_mullo_epi32(j, stride));
    const __m256i ga = _mm256_add_epi32(row0, ia), gb = _mm256_add_epi32(row0, ib);
    const __m256i ga1 = _mm256_add_epi32(ga, stride), gb1 = _mm256_add_epi32(gb, stride);
    // The texture is far larger than the caches and gathers do not wake the hardware
    // prefetcher: ask for what the next image rows will read (two and three texture rows
    // further, both channels; a block's 8 pixels span about one cache line a row).
    const std::int32_t even = _mm256_extract_epi32(ga, 0), odd = _mm256_extract_epi32(ga, 1);
    _mm_prefetch(reinterpret_cast<const char*>(q.base + even + 2 * q.stride), _MM_HINT_T0);
    _mm_prefetch(reinterpret_cast<const char*>(q.base + even + 3 * q.stride), _MM_HINT_T0);
    _mm_prefetch(reinterpret_cast<const char*>(q.base + odd + 2 * q.stride), _MM_HINT_T0);
    _mm_prefetch(reinterpret_cast<const char*>(q.base + odd + 3 * q.stride), _MM_HINT_T0);
    const __m256 d0 = _mm256_sub_ps(lerp_gather_avx2(q.base, gb, fb), lerp_gather_avx2(q.base, ga, fa));
    const __m256 d1 = _mm256_sub_ps(lerp_gather_avx2(q.base, gb1, fb), lerp_gather_avx2(q.base, ga1, fa));
    const __m256 m = _mm256_mul_ps(_mm256_fmadd_ps(wy, _mm256_sub_ps(d1, d0), d0), scale);
    _mm256_storeu_ps(out + c, _mm256_and_ps(m, one_piece));
  }
}

#endif

std::atomic<bool> plane_simd{true}, plane_avx512{true};

[[maybe_unused]] bool cpu_has_avx2_fma() {
#if defined(SACCADE_PLANE_AVX2)
  return model::cpu_has_avx2_fma() && plane_simd.load(std::memory_order_relaxed);
#else
  return false;
#endif
}

// The one-channel row's 16-lane kernel (plane_row_avx512.cpp).
[[maybe_unused]] bool plane_avx512_on() {
  return cpu_has_avx2_fma() && internal::plane_row_avx512_available() && plane_avx512.load(std::memory_order_relaxed);
}

}  // namespace

namespace internal {
void set_plane_simd(bool enabled) { plane_simd.store(enabled, std::memory_order_relaxed); }
void set_plane_avx512(bool enabled) { plane_avx512.store(enabled, std::memory_order_relaxed); }
}  // namespace internal

void integrate_plane(const PrefilteredPlaneTexture& texture, const Eigen::Matrix3d& map_start, const Eigen::Matrix3d& map_end,
                     const PixelRays& rays, float shade, cv::Mat& radiance, std::optional<SensorOutput> mosaic, int threads) {
  const SensorOutput pattern = mosaic.value_or(SensorOutput::kBgr);
  const bool one_channel = pattern != SensorOutput::kBgr;
  const int rows = rays.height(), cols = rays.width();
  radiance.create(rows, cols, one_channel ? CV_32FC1 : CV_32FC3);
  // For pinhole cameras the pixel -> texture maps are homographies of (u, v, 1).
  const Eigen::Matrix3f H0 = (rays.affine() ? Eigen::Matrix3d(map_start * rays.K_inv()) : map_start).cast<float>();
  const Eigen::Matrix3f H1 = (rays.affine() ? Eigen::Matrix3d(map_end * rays.K_inv()) : map_end).cast<float>();
  constexpr float kMinW = 1e-6f;
  // Texture coordinates are clamped far outside the texture before the float -> int casts.
  const float limit = 4.0f * static_cast<float>(std::max(texture.cols(), texture.rows())) + 16.0f;
  // Per row: the segment ends of every pixel, then the one-piece lookups' indices and weights
  // (both straight loops the compiler vectorises), then the prefix-sum loads. Pixels whose
  // segment crosses a texture row take the general path (segment_mean).
  const size_t n = static_cast<size_t>(cols);
  const size_t n8 = (n + internal::kRowBlock - 1) / internal::kRowBlock * internal::kRowBlock;  // the SIMD rows' padding
  const float colsf = static_cast<float>(texture.cols()), rowsf = static_cast<float>(texture.rows());
  const int last_i = texture.cols() - 1, last_j = texture.rows();
  // Only the layout this image needs is made (PrefilteredPlaneTexture makes each on first use).
  Table<4> rgba_table{};
  std::array<Table<1>, 3> plane_table{};
  if (one_channel) {
    for (int k = 0; k < 3; ++k) plane_table[static_cast<size_t>(k)] = table_of<1>(texture.plane(k), texture);
  } else {
    rgba_table = table_of<4>(texture.rgba(), texture);
  }
  const float* table = rgba_table.base;
  const std::ptrdiff_t stride = rgba_table.stride;
  const std::ptrdiff_t plane_stride = plane_table[0].stride;
#if defined(SACCADE_PLANE_AVX2)
  const bool avx2 = cpu_has_avx2_fma();
  const bool avx512 = one_channel && plane_avx512_on();
  const Eigen::Matrix<float, 3, 3, Eigen::RowMajor> H0_rows = H0, H1_rows = H1;
#endif
  // Rows [row_begin, row_end) with their own scratch rows (parallel_rows: a row's result
  // depends on nothing but the row).
  auto rows_part = [&](int row_begin, int row_end) {
    std::vector<float> x(n8), y(n8), u0(n8), v0(n8), u1(n8), v1(n8), seen(n), one_piece(n), fa(n), fb(n), wy(n), scale(n);
    std::vector<float> row_out(n8);
    std::vector<std::int32_t> ia(n), ib(n), jr(n);
#if defined(SACCADE_PLANE_AVX2)
    PlaneRow simd_row{};
    if (avx2) {
      const float* base = one_channel ? texture.planes().ptr<float>(0) : table;
      simd_row = {H0_rows.data(), H1_rows.data(), x.data(), y.data(), static_cast<int>(n8), cols, base, {0, 0},
                  static_cast<std::int32_t>(one_channel ? plane_stride : stride),
                  static_cast<std::int32_t>(one_channel ? texture.planes().total() : 0), colsf, rowsf, limit, shade, kMinW,
                  kMaxPieceRows, static_cast<std::int32_t>(last_i), static_cast<std::int32_t>(last_j)};
    }
#endif
    // Pinhole rays: x is the column (padding lanes: any seen point), y the row.
    if (rays.affine()) {
      for (size_t c = 0; c < n8; ++c) x[c] = static_cast<float>(std::min(c, n - 1));
    }
    for (int r = row_begin; r < row_end; ++r) {
      if (rays.affine()) {
        std::fill(y.begin(), y.end(), static_cast<float>(r));
      } else {
        const auto* xy = rays.xy().ptr<cv::Vec2f>(r);
        for (size_t c = 0; c < n; ++c) x[c] = xy[c][0], y[c] = xy[c][1];
        for (size_t c = n; c < n8; ++c) x[c] = x[n - 1], y[c] = y[n - 1];  // padding lanes: any seen point
      }
#if defined(SACCADE_PLANE_AVX2)
      if (avx2 && !one_channel) {
        float* out = radiance.ptr<float>(r);
        plane_row_avx2<true>(simd_row, out);
        continue;
      }
      if (avx2) {
        const std::array<int, 2> channel_of{bayer_channel(pattern, r, 0), bayer_channel(pattern, r, 1)};
        const std::int32_t plane_floats = static_cast<std::int32_t>((texture.rows() + 2) * plane_stride);
        simd_row.offset[0] = channel_of[0] * plane_floats;
        simd_row.offset[1] = channel_of[1] * plane_floats;
        // Straight into the image row when it holds whole blocks of 8.
        float* out = radiance.ptr<float>(r);
        float* block_out = n8 == n ? out : row_out.data();
        if (avx512) {
          internal::plane_row_avx512(simd_row, block_out);
        } else {
          plane_row_avx2<false>(simd_row, block_out);
        }
        if (block_out != out) std::copy_n(row_out.begin(), n, out);
        continue;
      }
#endif
      // Eigen array expressions: vectorised explicitly (packet min/max/select/casts).
      using Row = Eigen::Map<Eigen::ArrayXf>;
      using IntRow = Eigen::Map<Eigen::Array<std::int32_t, Eigen::Dynamic, 1>>;
      const auto N = static_cast<Eigen::Index>(n);
      const Row X(x.data(), N), Y(y.data(), N);
      Row U0(u0.data(), N), V0(v0.data(), N), U1(u1.data(), N), V1(v1.data(), N), seen_r(seen.data(), N);
      Row one_r(one_piece.data(), N), fa_r(fa.data(), N), fb_r(fb.data(), N), wy_r(wy.data(), N), scale_r(scale.data(), N);
      IntRow ia_r(ia.data(), N), ib_r(ib.data(), N), jr_r(jr.data(), N);
      // w = third coordinate at both ends (kept in scale_r and wy_r for a moment).
      scale_r = H0(2, 0) * X + H0(2, 1) * Y + H0(2, 2);
      wy_r = H1(2, 0) * X + H1(2, 1) * Y + H1(2, 2);
      seen_r = (scale_r > kMinW && wy_r > kMinW).cast<float>();
      scale_r = scale_r.max(kMinW).inverse();
      wy_r = wy_r.max(kMinW).inverse();
      U0 = ((H0(0, 0) * X + H0(0, 1) * Y + H0(0, 2)) * scale_r).max(-limit).min(limit);
      V0 = ((H0(1, 0) * X + H0(1, 1) * Y + H0(1, 2)) * scale_r).max(-limit).min(limit);
      U1 = ((H1(0, 0) * X + H1(0, 1) * Y + H1(0, 2)) * wy_r).max(-limit).min(limit);
      V1 = ((H1(1, 0) * X + H1(1, 1) * Y + H1(1, 2)) * wy_r).max(-limit).min(limit);
      // row_mean's arithmetic for the one-piece case (|dv| < 1): centre (um, vm), half-length.
      one_r = ((V1 - V0).abs() < kMaxPieceRows).select(seen_r, 0.0f);
      scale_r = (0.5f * (U1 - U0).abs()).max(0.5f);   // half
      fa_r = (0.5f * (U0 + U1) - scale_r + 0.5f).max(0.0f).min(colsf);  // a
      fb_r = (0.5f * (U0 + U1) + scale_r + 0.5f).max(0.0f).min(colsf);  // b
      wy_r = (0.5f * (V0 + V1) + 1.0f).max(0.0f).min(rowsf + 1.0f);     // padded row coordinate
      ia_r = fa_r.cast<std::int32_t>().min(last_i);
      ib_r = fb_r.cast<std::int32_t>().min(last_i);
      jr_r = wy_r.cast<std::int32_t>().min(last_j);
      fa_r -= ia_r.cast<float>();
      fb_r -= ib_r.cast<float>();
      wy_r -= jr_r.cast<float>();
      scale_r = (0.5f * shade) / scale_r;
      float* out = radiance.ptr<float>(r);
      if (one_channel) {
        // One channel a pixel: the filter's, from its plane.
        const std::array<int, 2> channel_of{bayer_channel(pattern, r, 0), bayer_channel(pattern, r, 1)};
        const std::array<const float*, 2> plane_of{plane_table[static_cast<size_t>(channel_of[0])].base,
                                                   plane_table[static_cast<size_t>(channel_of[1])].base};
        for (size_t c = 0; c < n; ++c) {
          float m;
          const int k = channel_of[c & 1];
          if (c + 32 < n) {  // the table rows are streamed from far memory: ask for them early
            const float* ahead = plane_of[c & 1] + jr[c + 32] * plane_stride + ia[c + 32];
            __builtin_prefetch(ahead);
            __builtin_prefetch(ahead + plane_stride);
          }
          if (one_piece[c] != 0.0f) {
            const float* r0 = plane_of[c & 1] + jr[c] * plane_stride;
            const float* r1 = r0 + plane_stride;
            const float d0 = (r0[ib[c]] + fb[c] * (r0[ib[c] + 1] - r0[ib[c]])) - (r0[ia[c]] + fa[c] * (r0[ia[c] + 1] - r0[ia[c]]));
            const float d1 = (r1[ib[c]] + fb[c] * (r1[ib[c] + 1] - r1[ib[c]])) - (r1[ia[c]] + fa[c] * (r1[ia[c] + 1] - r1[ia[c]]));
            m = (d0 + wy[c] * (d1 - d0)) * scale[c];
          } else if (seen[c] != 0.0f) {
            m = plane_table[static_cast<size_t>(k)].segment_mean(u0[c], v0[c], u1[c], v1[c]) * shade;
          } else {
            m = 0.0f;
          }
          out[c] = m;
        }
        continue;
      }
      for (size_t c = 0; c < n; ++c) {
        Rgba m;
        if (c + 16 < n && table) {  // the table rows are streamed from far memory: ask for them early
          const float* ahead = table + jr[c + 16] * stride + 4 * ia[c + 16];
          __builtin_prefetch(ahead);
          __builtin_prefetch(ahead + stride);
        }
        if (one_piece[c] != 0.0f) {
          const float* r0 = table + jr[c] * stride;
          const float* r1 = r0 + stride;
          const Rgba a0 = Eigen::Map<const Rgba>(r0 + 4 * ia[c]), a0n = Eigen::Map<const Rgba>(r0 + 4 * ia[c] + 4);
          const Rgba b0 = Eigen::Map<const Rgba>(r0 + 4 * ib[c]), b0n = Eigen::Map<const Rgba>(r0 + 4 * ib[c] + 4);
          const Rgba a1 = Eigen::Map<const Rgba>(r1 + 4 * ia[c]), a1n = Eigen::Map<const Rgba>(r1 + 4 * ia[c] + 4);
          const Rgba b1 = Eigen::Map<const Rgba>(r1 + 4 * ib[c]), b1n = Eigen::Map<const Rgba>(r1 + 4 * ib[c] + 4);
          const Rgba d0 = (b0 + fb[c] * (b0n - b0)) - (a0 + fa[c] * (a0n - a0));
          const Rgba d1 = (b1 + fb[c] * (b1n - b1)) - (a1 + fa[c] * (a1n - a1));
          m = (d0 + wy[c] * (d1 - d0)) * scale[c];
        } else if (seen[c] != 0.0f) {
          m = rgba_table.segment_mean(u0[c], v0[c], u1[c], v1[c]) * shade;
        } else {
          m = Rgba::Zero();
        }
        out[3 * c] = m[0];
        out[3 * c + 1] = m[1];
        out[3 * c + 2] = m[2];
      }
    }
  };
  parallel_rows(rows, threads, rows_part);
}

}  // namespace saccade::model::scene
