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
  alignas(32) float nx[8], ny[8], nz[8], cosine[8];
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
        for (int b = bits; b != 0; b &= b - 1) {
          const int l = __builtin_ctz(static_cast<unsigned>(b));
          const double shade = q.illumination * (q.ambient + diffuse * static_cast<double>(cosine[l]));
          const Eigen::Vector3f albedo = shape.albedo(Eigen::Vector3d(nx[l], ny[l], nz[l]));
          float* p = layer + 3 * (c + l);
          for (int k = 0; k < 3; ++k) p[k] += weight * static_cast<float>(albedo[k] * shade + q.emission);
          alpha[c + l] += weight;
        }
      }
    }
  }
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

}  // namespace saccade::model::scene
