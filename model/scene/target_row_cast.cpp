// AVX2 ray cast of an ellipsoid target along a pixel row; see target_row_cast.hpp.
#include "model/scene/target_row_cast.hpp"
#include "model/cpu_features.hpp"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include <stdexcept>

namespace saccade::model::scene {

#if defined(__x86_64__)
namespace {
#define SACCADE_CAST_AVX2 __attribute__((target("avx2,fma")))

SACCADE_CAST_AVX2 inline __m256 f(double v) { return _mm256_set1_ps(static_cast<float>(v)); }

// EllipsoidTarget::albedo's flower (target.cpp) in float, 8 points at a time:
//   petal = cos(5 atan2(z, x) + 4 y), fold = (1 + petal) / 2,
//   hue = 352 + 12 petal (1 + y) / 2 [deg], saturation 0.65 + 0.3 fold, value 0.45 + 0.5 fold,
// then hsv_to_rgb (colour.hpp). With c = x / rho, s = z / rho (rho = |(x, z)|): cos 5a and sin 5a
// are the Chebyshev forms c (16 c^4 - 20 c^2 + 5) and s (16 s^4 - 20 s^2 + 5); cos 4y and sin 4y
// come from Taylor series of cos y and sin y (|y| <= 1: remainders below 2e-10) and two
// double-angle steps. Agrees with the double albedo to about 1e-6 (TargetRowCast tests).
struct Rgb8 {
  __m256 r, g, b;
};
// One lane-wise hsv_to_rgb channel: m + C where at_c, m + X where at_x, m elsewhere.
SACCADE_CAST_AVX2 inline __m256 pick_avx2(__m256 m, __m256 chroma, __m256 x, __m256 at_c, __m256 at_x) {
  return _mm256_add_ps(m, _mm256_or_ps(_mm256_and_ps(at_c, chroma), _mm256_and_ps(at_x, x)));
}
SACCADE_CAST_AVX2 inline Rgb8 flower_albedo_avx2(__m256 x, __m256 y, __m256 z) {
  const __m256 one = _mm256_set1_ps(1.0f), half = _mm256_set1_ps(0.5f), zero = _mm256_setzero_ps();
  const __m256 rho2 = _mm256_fmadd_ps(x, x, _mm256_mul_ps(z, z));
  // atan2(0, 0) = 0: the axis points take c = 1, s = 0.
  const __m256 on_axis = _mm256_cmp_ps(rho2, _mm256_set1_ps(1e-30f), _CMP_LT_OQ);
  const __m256 inv_rho = _mm256_div_ps(one, _mm256_sqrt_ps(_mm256_max_ps(rho2, _mm256_set1_ps(1e-30f))));
  const __m256 c = _mm256_blendv_ps(_mm256_mul_ps(x, inv_rho), one, on_axis);
  const __m256 s = _mm256_blendv_ps(_mm256_mul_ps(z, inv_rho), zero, on_axis);
  const __m256 c2 = _mm256_mul_ps(c, c), s2 = _mm256_mul_ps(s, s);
  const __m256 k16 = _mm256_set1_ps(16.0f), k20 = _mm256_set1_ps(20.0f), k5 = _mm256_set1_ps(5.0f);
  const __m256 cos5 = _mm256_mul_ps(c, _mm256_fmadd_ps(c2, _mm256_fmsub_ps(k16, c2, k20), k5));
  const __m256 sin5 = _mm256_mul_ps(s, _mm256_fmadd_ps(s2, _mm256_fmsub_ps(k16, s2, k20), k5));
  // sin y and cos y by Horner in y^2 (terms to y^11 and y^12).
  const __m256 y2 = _mm256_mul_ps(y, y);
  __m256 sp = _mm256_set1_ps(-1.0f / 39916800.0f);  // -1 / 11!
  for (const float k : {1.0f / 362880.0f, -1.0f / 5040.0f, 1.0f / 120.0f, -1.0f / 6.0f, 1.0f}) {
    sp = _mm256_fmadd_ps(sp, y2, _mm256_set1_ps(k));
  }
  __m256 cp = _mm256_set1_ps(1.0f / 479001600.0f);  // 1 / 12!
  for (const float k : {-1.0f / 3628800.0f, 1.0f / 40320.0f, -1.0f / 720.0f, 1.0f / 24.0f, -0.5f, 1.0f}) {
    cp = _mm256_fmadd_ps(cp, y2, _mm256_set1_ps(k));
  }
  const __m256 sin1 = _mm256_mul_ps(sp, y), cos1 = cp;
  const __m256 two = _mm256_set1_ps(2.0f);
  const __m256 sin2 = _mm256_mul_ps(two, _mm256_mul_ps(sin1, cos1)), cos2 = _mm256_fnmadd_ps(two, _mm256_mul_ps(sin1, sin1), one);
  const __m256 sin4 = _mm256_mul_ps(two, _mm256_mul_ps(sin2, cos2)), cos4 = _mm256_fnmadd_ps(two, _mm256_mul_ps(sin2, sin2), one);
  const __m256 petal = _mm256_fmsub_ps(cos5, cos4, _mm256_mul_ps(sin5, sin4));
  const __m256 fold = _mm256_fmadd_ps(half, petal, half);
  const __m256 hue = _mm256_fmadd_ps(_mm256_mul_ps(_mm256_set1_ps(12.0f), petal), _mm256_fmadd_ps(half, y, half),
                                     _mm256_set1_ps(352.0f));
  const __m256 sat = _mm256_fmadd_ps(_mm256_set1_ps(0.3f), fold, _mm256_set1_ps(0.65f));
  const __m256 val = _mm256_fmadd_ps(half, fold, _mm256_set1_ps(0.45f));
  // hsv_to_rgb: the hue wrapped into [0, 360), its sector and the ramp within it.
  const __m256 turns = _mm256_floor_ps(_mm256_mul_ps(hue, _mm256_set1_ps(1.0f / 360.0f)));
  const __m256 wrapped = _mm256_fnmadd_ps(_mm256_set1_ps(360.0f), turns, hue);
  const __m256 h = _mm256_mul_ps(wrapped, _mm256_set1_ps(1.0f / 60.0f));
  const __m256 sector = _mm256_min_ps(_mm256_floor_ps(h), k5);
  const __m256 chroma = _mm256_mul_ps(val, sat);
  const __m256 ramp = _mm256_fnmadd_ps(two, _mm256_floor_ps(_mm256_mul_ps(h, half)), h);  // fmod(h, 2)
  const __m256 sign = _mm256_set1_ps(-0.0f);
  const __m256 xr = _mm256_mul_ps(chroma, _mm256_sub_ps(one, _mm256_andnot_ps(sign, _mm256_sub_ps(ramp, one))));
  const __m256 m = _mm256_sub_ps(val, chroma);
  // Sector -> (r, g, b): 0 (C, X, 0), 1 (X, C, 0), 2 (0, C, X), 3 (0, X, C), 4 (X, 0, C), 5 (C, 0, X).
  const __m256 s0 = _mm256_cmp_ps(sector, zero, _CMP_EQ_OQ), s1 = _mm256_cmp_ps(sector, one, _CMP_EQ_OQ);
  const __m256 s2s = _mm256_cmp_ps(sector, two, _CMP_EQ_OQ), s3 = _mm256_cmp_ps(sector, _mm256_set1_ps(3.0f), _CMP_EQ_OQ);
  const __m256 s4 = _mm256_cmp_ps(sector, _mm256_set1_ps(4.0f), _CMP_EQ_OQ), s5 = _mm256_cmp_ps(sector, k5, _CMP_EQ_OQ);
  return {pick_avx2(m, chroma, xr, _mm256_or_ps(s0, s5), _mm256_or_ps(s1, s4)),
          pick_avx2(m, chroma, xr, _mm256_or_ps(s1, s2s), _mm256_or_ps(s0, s3)),
          pick_avx2(m, chroma, xr, _mm256_or_ps(s3, s4), _mm256_or_ps(s2s, s5))};
}

SACCADE_CAST_AVX2 void cast_row_avx2(const EllipsoidTarget& shape, const TargetInstant& q, int row, int col0, int width,
                                     int ss, float weight, float* layer, float* alpha) {
  const __m256 m00 = f(q.M(0, 0)), m10 = f(q.M(1, 0)), m20 = f(q.M(2, 0));
  const __m256 m01 = f(q.M(0, 1)), m11 = f(q.M(1, 1)), m21 = f(q.M(2, 1));
  const __m256 m02 = f(q.M(0, 2)), m12 = f(q.M(1, 2)), m22 = f(q.M(2, 2));
  const __m256 ox = f(q.o.x()), oy = f(q.o.y()), oz = f(q.o.z());
  const __m256 ax = f(q.inv_axes.x()), ay = f(q.inv_axes.y()), az = f(q.inv_axes.z());
  const __m256 lx = f(q.light.x()), ly = f(q.light.y()), lz = f(q.light.z());
  const __m256 zero = _mm256_setzero_ps(), one = _mm256_set1_ps(1.0f);
  const __m256 lane = _mm256_setr_ps(0, 1, 2, 3, 4, 5, 6, 7);
  const float dv_row = static_cast<float>(row - q.centre.y());
  const __m256 dv2 = _mm256_set1_ps(dv_row * dv_row), cull2 = f(q.cull2);
  const double diffuse = 1.0 - q.ambient;
  alignas(32) float nx[8], ny[8], nz[8], cosine[8], albedo_r[8], albedo_g[8], albedo_b[8];
  const bool flower = shape.pattern() == TargetPattern::kFlower;
  for (int c = 0; c < width; c += 8) {
    const __m256 col = _mm256_add_ps(_mm256_set1_ps(static_cast<float>(col0 + c)), lane);
    const __m256 du = _mm256_sub_ps(col, f(q.centre.x()));
    // Inside the row and the bounding disc at this instant.
    const __m256 in_row = _mm256_cmp_ps(lane, _mm256_set1_ps(static_cast<float>(width - c)), _CMP_LT_OQ);
    const __m256 inside = _mm256_and_ps(in_row, _mm256_cmp_ps(_mm256_fmadd_ps(du, du, dv2), cull2, _CMP_LE_OQ));
    if (_mm256_movemask_ps(inside) == 0) continue;
    for (int i = 0; i < ss; ++i) {
      const float v = static_cast<float>(row) + (static_cast<float>(i) + 0.5f) / static_cast<float>(ss) - 0.5f;
      const __m256 vv = _mm256_set1_ps(v);
      const __m256 ry = _mm256_fmadd_ps(m01, vv, m02), gy = _mm256_fmadd_ps(m11, vv, m12), by = _mm256_fmadd_ps(m21, vv, m22);
      for (int j = 0; j < ss; ++j) {
        const __m256 u = _mm256_add_ps(col, _mm256_set1_ps((static_cast<float>(j) + 0.5f) / static_cast<float>(ss) - 0.5f));
        const __m256 dx = _mm256_fmadd_ps(m00, u, ry), dy = _mm256_fmadd_ps(m10, u, gy), dz = _mm256_fmadd_ps(m20, u, by);
        // |o + t d|^2 = 1, nearest positive root, from the ray's point nearest the centre,
        // p_c = o + t_c d with t_c = -o.d / d.d: then t = t_c - sqrt((1 - |p_c|^2) / d.d). (The
        // textbook discriminant B^2 - 4 A (|o|^2 - 1) cancels |o|^2 ~ 10^4 in float and moves
        // the rim's normals by a few per cent; p_c is about 1, so this form keeps ~1e-5.)
        const __m256 A = _mm256_fmadd_ps(dx, dx, _mm256_fmadd_ps(dy, dy, _mm256_mul_ps(dz, dz)));
        const __m256 inv_A = _mm256_div_ps(one, A);
        const __m256 t_c =
            _mm256_mul_ps(_mm256_sub_ps(zero, _mm256_fmadd_ps(ox, dx, _mm256_fmadd_ps(oy, dy, _mm256_mul_ps(oz, dz)))), inv_A);
        const __m256 cx = _mm256_fmadd_ps(t_c, dx, ox), cy = _mm256_fmadd_ps(t_c, dy, oy), cz = _mm256_fmadd_ps(t_c, dz, oz);
        const __m256 rest = _mm256_sub_ps(one, _mm256_fmadd_ps(cx, cx, _mm256_fmadd_ps(cy, cy, _mm256_mul_ps(cz, cz))));
        __m256 hit = _mm256_and_ps(inside, _mm256_cmp_ps(rest, zero, _CMP_GE_OQ));
        if (_mm256_movemask_ps(hit) == 0) continue;
        const __m256 back = _mm256_sqrt_ps(_mm256_mul_ps(_mm256_max_ps(rest, zero), inv_A));  // t_c - t
        hit = _mm256_and_ps(hit, _mm256_cmp_ps(_mm256_sub_ps(t_c, back), zero, _CMP_GT_OQ));
        const int bits = _mm256_movemask_ps(hit);
        if (bits == 0) continue;
        const __m256 sx = _mm256_fnmadd_ps(back, dx, cx), sy = _mm256_fnmadd_ps(back, dy, cy), sz = _mm256_fnmadd_ps(back, dz, cz);
        // Ellipsoid normal n_s / a, normalised; its cosine to the light.
        const __m256 wx = _mm256_mul_ps(sx, ax), wy = _mm256_mul_ps(sy, ay), wz = _mm256_mul_ps(sz, az);
        const __m256 norm = _mm256_sqrt_ps(_mm256_fmadd_ps(wx, wx, _mm256_fmadd_ps(wy, wy, _mm256_mul_ps(wz, wz))));
        const __m256 cos_l = _mm256_div_ps(_mm256_fmadd_ps(wx, lx, _mm256_fmadd_ps(wy, ly, _mm256_mul_ps(wz, lz))), norm);
        _mm256_store_ps(nx, sx);
        _mm256_store_ps(ny, sy);
        _mm256_store_ps(nz, sz);
        _mm256_store_ps(cosine, _mm256_max_ps(cos_l, zero));
        if (flower) {
          const Rgb8 rgb = flower_albedo_avx2(sx, sy, sz);
          _mm256_store_ps(albedo_r, rgb.r);
          _mm256_store_ps(albedo_g, rgb.g);
          _mm256_store_ps(albedo_b, rgb.b);
        }
        for (int b = bits; b != 0; b &= b - 1) {
          const int l = __builtin_ctz(static_cast<unsigned>(b));
          const double shade = q.illumination * (q.ambient + diffuse * static_cast<double>(cosine[l]));
          const Eigen::Vector3f albedo = flower ? Eigen::Vector3f(albedo_r[l], albedo_g[l], albedo_b[l])
                                                : shape.albedo(Eigen::Vector3d(nx[l], ny[l], nz[l]));
          float* p = layer + 3 * (c + l);
          for (int k = 0; k < 3; ++k) p[k] += weight * static_cast<float>(albedo[k] * shade + q.emission);
          alpha[c + l] += weight;
        }
      }
    }
  }
}
SACCADE_CAST_AVX2 void flower_albedo8_avx2(const float* x, const float* y, const float* z, float* r, float* g, float* b) {
  const Rgb8 rgb = flower_albedo_avx2(_mm256_loadu_ps(x), _mm256_loadu_ps(y), _mm256_loadu_ps(z));
  _mm256_storeu_ps(r, rgb.r);
  _mm256_storeu_ps(g, rgb.g);
  _mm256_storeu_ps(b, rgb.b);
}
}  // namespace
#endif

bool target_row_cast_available() {
  return model::cpu_has_avx2_fma();
}

void target_row_cast(const EllipsoidTarget& shape, const TargetInstant& instant, int row, int col0, int width, int ss,
                     float weight, float* layer, float* alpha) {
#if defined(__x86_64__)
  if (target_row_cast_available()) {
    cast_row_avx2(shape, instant, row, col0, width, ss, weight, layer, alpha);
    return;
  }
#endif
  throw std::logic_error("target_row_cast: this CPU has no AVX2 and FMA (check target_row_cast_available)");
}

namespace internal {
void flower_albedo8(const float* x, const float* y, const float* z, float* r, float* g, float* b) {
#if defined(__x86_64__)
  if (target_row_cast_available()) {
    flower_albedo8_avx2(x, y, z, r, g, b);
    return;
  }
#endif
  throw std::logic_error("flower_albedo8: this CPU has no AVX2 and FMA (check target_row_cast_available)");
}
}  // namespace internal

}  // namespace saccade::model::scene
