// Photo-electrons, noise and quantisation; see sensor.hpp.
#include "model/simd_intrinsics.hpp"  // first: see there
#include "model/scene/sensor.hpp"
#include "model/cpu_features.hpp"

#include <fmt/format.h>

#include <algorithm>
#if !defined(__x86_64__) && defined(__SSE2__)
#include <emmintrin.h>
#endif
#include <array>
#include <atomic>
#include <numbers>
#include <vector>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "model/splitmix64.hpp"

namespace saccade::model::scene {

SensorOutput sensor_output_from_string(const std::string& name) {
  if (name == "bayer_rggb") return SensorOutput::kBayerRggb;
  if (name == "bayer_bggr") return SensorOutput::kBayerBggr;
  if (name == "bayer_grbg") return SensorOutput::kBayerGrbg;
  if (name == "bayer_gbrg") return SensorOutput::kBayerGbrg;
  if (name == "bgr") return SensorOutput::kBgr;
  throw std::invalid_argument(fmt::format("unknown sensor output '{}' (expected bayer_rggb, bayer_bggr, bayer_grbg, bayer_gbrg or bgr)", name));
}

int bayer_channel(SensorOutput pattern, int row, int col) {
  static constexpr int kRggb[2][2] = {{0, 1}, {1, 2}};
  static constexpr int kBggr[2][2] = {{2, 1}, {1, 0}};
  static constexpr int kGrbg[2][2] = {{1, 0}, {2, 1}};
  static constexpr int kGbrg[2][2] = {{1, 2}, {0, 1}};
  const int r = row & 1, c = col & 1;
  switch (pattern) {
    case SensorOutput::kBayerRggb: return kRggb[r][c];
    case SensorOutput::kBayerBggr: return kBggr[r][c];
    case SensorOutput::kBayerGrbg: return kGrbg[r][c];
    case SensorOutput::kBayerGbrg: return kGbrg[r][c];
    case SensorOutput::kBgr: break;
  }
  return 1;
}

namespace {

// Standard normal quantiles at (j + 1/2) / 65536, by Newton's method on Phi(x) = erfc(-x/sqrt 2)/2.
const std::array<float, 65536>& normal_quantiles() {
  static const std::array<float, 65536> table = [] {
    std::array<float, 65536> t{};
    for (int j = 0; j < 65536; ++j) {
      const double p = (j + 0.5) / 65536.0;
      double x = 0.0;
      for (int it = 0; it < 60; ++it) {
        const double cdf = 0.5 * std::erfc(-x / std::sqrt(2.0));
        const double pdf = std::exp(-0.5 * x * x) / std::sqrt(2.0 * std::numbers::pi);
        const double step = (cdf - p) / pdf;
        x -= std::clamp(step, -1.0, 1.0);
        if (std::abs(step) < 1e-13) break;
      }
      t[static_cast<size_t>(j)] = static_cast<float>(x);
    }
    return t;
  }();
  return table;
}

// DN of a normalised value v in [0, 1] under gamma 1/gamma: a 65536-entry table.
std::vector<std::uint8_t> gamma_table(double gamma) {
  // Three zero bytes after the 65536 entries: the AVX2 path gathers 4 bytes at an entry.
  std::vector<std::uint8_t> lut(65536 + 3, 0);
  for (int i = 0; i < 65536; ++i) {
    lut[static_cast<size_t>(i)] = static_cast<std::uint8_t>(std::lround(255.0 * std::pow(i / 65535.0, 1.0 / gamma)));
  }
  return lut;
}

// Electrons e = max(0, radiance) white_e, noisy n = e + sqrt(e + read^2) deviate, v = clamp(n / full
// well, 0, 1); linear: dn = (uint8)(255 v + 1/2), else index = (int)(65535 v + 1/2), the gamma
// table's index. The SSE2 path does the same IEEE float operations in the same order four at a time,
// so both paths give the same bits.
void photo_electrons_to_dn(const float* value, const float* deviate, int n, float white_e, float read2, float v_per_e,
                           bool noisy, bool linear, std::uint8_t* dn, std::int32_t* index) {
  int j = 0;
#if defined(__SSE2__)
  const __m128 zero = _mm_setzero_ps(), one = _mm_set1_ps(1.0f), half = _mm_set1_ps(0.5f);
  const __m128 white = _mm_set1_ps(white_e), read = _mm_set1_ps(read2), per_e = _mm_set1_ps(v_per_e);
  const __m128 scale = _mm_set1_ps(linear ? 255.0f : 65535.0f);
  for (; j + 4 <= n; j += 4) {
    const __m128 e = _mm_mul_ps(_mm_max_ps(_mm_loadu_ps(value + j), zero), white);
    const __m128 ne = noisy ? _mm_add_ps(e, _mm_mul_ps(_mm_sqrt_ps(_mm_add_ps(e, read)), _mm_loadu_ps(deviate + j))) : e;
    const __m128 v = _mm_min_ps(_mm_max_ps(_mm_mul_ps(ne, per_e), zero), one);
    const __m128 scaled = _mm_add_ps(_mm_mul_ps(scale, v), half);
    if (linear) {
      const __m128i q = _mm_cvttps_epi32(scaled);
      const __m128i q16 = _mm_packs_epi32(q, q);
      const int packed = _mm_cvtsi128_si32(_mm_packus_epi16(q16, q16));
      std::memcpy(dn + j, &packed, 4);
    } else {
      _mm_storeu_si128(reinterpret_cast<__m128i*>(index + j), _mm_cvttps_epi32(scaled));
    }
  }
#endif
  for (; j < n; ++j) {
    const float e = std::max(0.0f, value[j]) * white_e;
    const float ne = noisy ? e + std::sqrt(e + read2) * deviate[j] : e;
    const float v = std::clamp(ne * v_per_e, 0.0f, 1.0f);
    if (linear) {
      dn[j] = static_cast<std::uint8_t>(255.0f * v + 0.5f);
    } else {
      index[j] = static_cast<std::int32_t>(65535.0f * v + 0.5f);
    }
  }
}

#if defined(__x86_64__)
// AVX2 versions of the two loops above (chosen at run time). Integer and IEEE float operations
// only, in the same order and without fused multiply-adds (no "fma" target), so the deviates and
// the DN are the same bits as the portable code's.
#define SACCADE_SENSOR_AVX2 __attribute__((target("avx2")))

// Low 64 bits of the lane-wise 64 x 64-bit product (AVX2 has 32 x 32 -> 64 only).
SACCADE_SENSOR_AVX2 inline __m256i mullo64_avx2(__m256i a, __m256i b) {
  const __m256i lo = _mm256_mul_epu32(a, b);
  const __m256i cross = _mm256_add_epi64(_mm256_mul_epu32(_mm256_srli_epi64(a, 32), b), _mm256_mul_epu32(a, _mm256_srli_epi64(b, 32)));
  return _mm256_add_epi64(lo, _mm256_slli_epi64(cross, 32));
}

SACCADE_SENSOR_AVX2 inline __m256i splitmix64_avx2(__m256i x) {
  x = _mm256_add_epi64(x, _mm256_set1_epi64x(static_cast<long long>(0x9e3779b97f4a7c15ULL)));
  x = mullo64_avx2(_mm256_xor_si256(x, _mm256_srli_epi64(x, 30)), _mm256_set1_epi64x(static_cast<long long>(0xbf58476d1ce4e5b9ULL)));
  x = mullo64_avx2(_mm256_xor_si256(x, _mm256_srli_epi64(x, 27)), _mm256_set1_epi64x(static_cast<long long>(0x94d049bb133111ebULL)));
  return _mm256_xor_si256(x, _mm256_srli_epi64(x, 31));
}

// Deviates of the groups [group, group + count) (count a multiple of 4) into d: group g's 64
// bits splitmix64(key ^ g * 0xd1b54a32d192ed03) give its four 16-bit quantile indices, lowest
// first, which read as sixteen 16-bit lanes are already in value order.
SACCADE_SENSOR_AVX2 void group_deviates_avx2(std::uint64_t key, std::uint64_t group, std::uint64_t count, const float* quantiles,
                                              float* d) {
  constexpr std::uint64_t kStep = 0xd1b54a32d192ed03ULL;
  __m256i g = mullo64_avx2(_mm256_setr_epi64x(static_cast<long long>(group), static_cast<long long>(group + 1),
                                              static_cast<long long>(group + 2), static_cast<long long>(group + 3)),
                           _mm256_set1_epi64x(static_cast<long long>(kStep)));
  const __m256i step = _mm256_set1_epi64x(static_cast<long long>(4 * kStep));
  const __m256i k = _mm256_set1_epi64x(static_cast<long long>(key));
  for (std::uint64_t i = 0; i < count; i += 4, d += 16) {
    const __m256i bits = splitmix64_avx2(_mm256_xor_si256(k, g));
    g = _mm256_add_epi64(g, step);
    const __m256i lo = _mm256_cvtepu16_epi32(_mm256_castsi256_si128(bits));
    const __m256i hi = _mm256_cvtepu16_epi32(_mm256_extracti128_si256(bits, 1));
    _mm256_storeu_ps(d, _mm256_i32gather_ps(quantiles, lo, 4));
    _mm256_storeu_ps(d + 8, _mm256_i32gather_ps(quantiles, hi, 4));
  }
}

// photo_electrons_to_dn, 8 values at a time; returns how many it did (a multiple of 8). With a
// gamma table (gamma_table(), padded) the gamma DN go straight to dn (the table's bytes gathered
// at the indices), else the indices to index.
SACCADE_SENSOR_AVX2 int photo_electrons_to_dn_avx2(const float* value, const float* deviate, int n, float white_e, float read2,
                                                   float v_per_e, bool noisy, bool linear, const std::uint8_t* gamma_lut,
                                                   std::uint8_t* dn, std::int32_t* index) {
  const __m256i low_byte = _mm256_set1_epi32(0xff);
  const __m256 zero = _mm256_setzero_ps(), one = _mm256_set1_ps(1.0f), half = _mm256_set1_ps(0.5f);
  const __m256 white = _mm256_set1_ps(white_e), read = _mm256_set1_ps(read2), per_e = _mm256_set1_ps(v_per_e);
  const __m256 scale = _mm256_set1_ps(linear ? 255.0f : 65535.0f);
  int j = 0;
  for (; j + 8 <= n; j += 8) {
    const __m256 e = _mm256_mul_ps(_mm256_max_ps(_mm256_loadu_ps(value + j), zero), white);
    const __m256 ne =
        noisy ? _mm256_add_ps(e, _mm256_mul_ps(_mm256_sqrt_ps(_mm256_add_ps(e, read)), _mm256_loadu_ps(deviate + j))) : e;
    const __m256 v = _mm256_min_ps(_mm256_max_ps(_mm256_mul_ps(ne, per_e), zero), one);
    const __m256i q = _mm256_cvttps_epi32(_mm256_add_ps(_mm256_mul_ps(scale, v), half));
    if (linear || gamma_lut) {
      // The DN (linear) or the table's byte at each index (4 bytes gathered, the low one kept).
      const __m256i d =
          linear ? q : _mm256_and_si256(_mm256_i32gather_epi32(reinterpret_cast<const int*>(gamma_lut), q, 1), low_byte);
      const __m128i q16 = _mm_packs_epi32(_mm256_castsi256_si128(d), _mm256_extracti128_si256(d, 1));
      _mm_storel_epi64(reinterpret_cast<__m128i*>(dn + j), _mm_packus_epi16(q16, q16));
    } else {
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(index + j), q);
    }
  }
  return j;
}

// AVX-512 (F, DQ, BW, VL: model::cpu_has_avx512) versions, 16 values a step: the 64-bit
// multiplies of the hash are native (DQ) and each gather fetches 16 values. The products and
// sums are written with explicit rounding (_mm512_mul_round_ps, _mm512_add_round_ps: round to
// nearest, as the plain operations) because AVX-512 F has fused multiply-adds and GCC would
// otherwise contract a product and a sum into one, which rounds once: the DN would no longer be
// the portable code's bits.
#define SACCADE_SENSOR_AVX512 __attribute__((target("avx512f,avx512dq,avx512bw,avx512vl,avx2")))
constexpr int kNearest = _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC;

SACCADE_SENSOR_AVX512 inline __m512i splitmix64_avx512(__m512i x) {
  x = _mm512_add_epi64(x, _mm512_set1_epi64(static_cast<long long>(0x9e3779b97f4a7c15ULL)));
  x = _mm512_mullo_epi64(_mm512_xor_si512(x, _mm512_srli_epi64(x, 30)), _mm512_set1_epi64(static_cast<long long>(0xbf58476d1ce4e5b9ULL)));
  x = _mm512_mullo_epi64(_mm512_xor_si512(x, _mm512_srli_epi64(x, 27)), _mm512_set1_epi64(static_cast<long long>(0x94d049bb133111ebULL)));
  return _mm512_xor_si512(x, _mm512_srli_epi64(x, 31));
}

// group_deviates_avx2 for count a multiple of 8: eight groups (32 deviates) a step.
SACCADE_SENSOR_AVX512 void group_deviates_avx512(std::uint64_t key, std::uint64_t group, std::uint64_t count,
                                                 const float* quantiles, float* d) {
  constexpr std::uint64_t kStep = 0xd1b54a32d192ed03ULL;
  const auto at = [group](std::uint64_t k) { return static_cast<long long>(group + k); };
  __m512i g = _mm512_mullo_epi64(_mm512_setr_epi64(at(0), at(1), at(2), at(3), at(4), at(5), at(6), at(7)),
                                 _mm512_set1_epi64(static_cast<long long>(kStep)));
  const __m512i step = _mm512_set1_epi64(static_cast<long long>(8 * kStep));
  const __m512i k = _mm512_set1_epi64(static_cast<long long>(key));
  for (std::uint64_t i = 0; i < count; i += 8, d += 32) {
    const __m512i bits = splitmix64_avx512(_mm512_xor_si512(k, g));
    g = _mm512_add_epi64(g, step);
    const __m512i lo = _mm512_cvtepu16_epi32(_mm512_castsi512_si256(bits));
    const __m512i hi = _mm512_cvtepu16_epi32(_mm512_extracti64x4_epi64(bits, 1));
    _mm512_storeu_ps(d, _mm512_i32gather_ps(lo, quantiles, 4));
    _mm512_storeu_ps(d + 16, _mm512_i32gather_ps(hi, quantiles, 4));
  }
}

// photo_electrons_to_dn_avx2, 16 values at a time (the same operations, rounded as written).
SACCADE_SENSOR_AVX512 int photo_electrons_to_dn_avx512(const float* value, const float* deviate, int n, float white_e,
                                                       float read2, float v_per_e, bool noisy, bool linear,
                                                       const std::uint8_t* gamma_lut, std::uint8_t* dn, std::int32_t* index) {
  const __m512i low_byte = _mm512_set1_epi32(0xff);
  const __m512 zero = _mm512_setzero_ps(), one = _mm512_set1_ps(1.0f), half = _mm512_set1_ps(0.5f);
  const __m512 white = _mm512_set1_ps(white_e), read = _mm512_set1_ps(read2), per_e = _mm512_set1_ps(v_per_e);
  const __m512 scale = _mm512_set1_ps(linear ? 255.0f : 65535.0f);
  int j = 0;
  for (; j + 16 <= n; j += 16) {
    const __m512 e = _mm512_mul_round_ps(_mm512_max_ps(_mm512_loadu_ps(value + j), zero), white, kNearest);
    const __m512 ne = noisy ? _mm512_add_round_ps(e,
                                                  _mm512_mul_round_ps(_mm512_sqrt_ps(_mm512_add_round_ps(e, read, kNearest)),
                                                                      _mm512_loadu_ps(deviate + j), kNearest),
                                                  kNearest)
                            : e;
    const __m512 v = _mm512_min_ps(_mm512_max_ps(_mm512_mul_round_ps(ne, per_e, kNearest), zero), one);
    const __m512i q = _mm512_cvttps_epi32(_mm512_add_round_ps(_mm512_mul_round_ps(scale, v, kNearest), half, kNearest));
    if (linear || gamma_lut) {
      // The DN (linear) or the table's byte at each index (4 bytes gathered, the low one kept).
      const __m512i d =
          linear ? q : _mm512_and_si512(_mm512_i32gather_epi32(q, reinterpret_cast<const int*>(gamma_lut), 1), low_byte);
      _mm_storeu_si128(reinterpret_cast<__m128i*>(dn + j), _mm512_cvtusepi32_epi8(d));
    } else {
      _mm512_storeu_si512(index + j, q);
    }
  }
  return j;
}

#endif

// The AVX-512 kernels where the CPU has them and tests have not turned them off.
std::atomic<bool> sensor_avx512_enabled{true};
[[maybe_unused]] bool sensor_avx512() {
  return model::cpu_has_avx512() && sensor_avx512_enabled.load(std::memory_order_relaxed);
}

}  // namespace

namespace internal {
void set_sensor_avx512(bool enabled) { sensor_avx512_enabled.store(enabled, std::memory_order_relaxed); }
}  // namespace internal

void expose_region(const SensorSettings& s, const cv::Mat& radiance, cv::Rect roi, double exposure, std::uint64_t seed,
                   cv::Mat& out) {
  const bool bayer = s.output != SensorOutput::kBgr;
  const bool mosaic_radiance = radiance.type() == CV_32FC1;  // each pixel's filter channel only
  CV_Assert((radiance.type() == CV_32FC3 || (bayer && mosaic_radiance)) && radiance.rows == s.height &&
            radiance.cols == s.width);
  CV_Assert(out.rows == s.height && out.cols == s.width && out.type() == (bayer ? CV_8UC1 : CV_8UC3));
  roi &= cv::Rect(0, 0, s.width, s.height);
  const float white_e = static_cast<float>(s.white_level_dn / 255.0 * s.full_well_electrons * exposure / s.reference_exposure);
  const float v_per_e = static_cast<float>(1.0 / s.full_well_electrons);  // 255 DN at full well
  const float read2 = static_cast<float>(s.read_noise_electrons * s.read_noise_electrons);
  const bool linear = s.gamma == 1.0;
  // The gamma table is a pure cache of a function of s.gamma (one per thread, so no locks):
  // the DN never depends on whether it was rebuilt.
  static thread_local double lut_gamma = 0.0;
  static thread_local std::vector<std::uint8_t> lut;
  if (!linear && lut_gamma != s.gamma) {
    lut = gamma_table(s.gamma);
    lut_gamma = s.gamma;
  }
  const std::uint64_t key = splitmix64(seed == 0 ? 0x9e3779b97f4a7c15ULL : seed);
  const auto& quantiles = normal_quantiles();
  const bool noisy = s.noise;
  const int channels = bayer ? 1 : 3;
  // One row at a time: its values in output order and their deviates go to two buffers, so the
  // arithmetic below is one straight loop the compiler vectorises (the same float operations in
  // the same order as value by value, so the DN are the same).
  static thread_local std::vector<float> value, deviate;
  static thread_local std::vector<std::int32_t> index;
  const int n = channels * roi.width;
  // (The deviates are read only when noisy, and then every one is written first.) value has
  // one float more: the BGR reorder below stores 4 floats a pixel.
  value.resize(static_cast<size_t>(n) + 1);
  deviate.resize(static_cast<size_t>(n));
  index.resize(static_cast<size_t>(n));
  for (int r = roi.y; r < roi.y + roi.height; ++r) {
    const auto* rad = radiance.ptr<cv::Vec3f>(r);
    auto* o = out.ptr<std::uint8_t>(r) + channels * roi.x;
    if (mosaic_radiance) {
      const float* mosaic = radiance.ptr<float>(r) + roi.x;
      std::copy(mosaic, mosaic + roi.width, value.begin());
    } else if (bayer) {
      const int channel_of[2] = {bayer_channel(s.output, r, 0), bayer_channel(s.output, r, 1)};
      for (int c = 0; c < roi.width; ++c) value[static_cast<size_t>(c)] = rad[roi.x + c][channel_of[(roi.x + c) & 1]];
    } else {
      // Output order is BGR (OpenCV's), radiance is RGB: each pixel but the row's last is one
      // 4-float load (its R, G, B and the next pixel's R), reversed and stored at its place in
      // value (the fourth float is overwritten by the next pixel's store).
      const float* src = rad[roi.x].val;
      float* dst = value.data();
      int c = 0;
#if defined(__SSE2__)
      for (; c + 1 < roi.width; ++c) {
        const __m128 rgbx = _mm_loadu_ps(src + 3 * c);
        _mm_storeu_ps(dst + 3 * c, _mm_shuffle_ps(rgbx, rgbx, _MM_SHUFFLE(3, 0, 1, 2)));
      }
#endif
      for (; c < roi.width; ++c) {
        for (int k = 0; k < 3; ++k) dst[3 * c + k] = src[3 * c + 2 - k];
      }
    }
    if (s.has_channel_gain()) {
      // Each value's channel: the filter's (Bayer) or B, G, R in output order (BGR).
      if (bayer) {
        const float g[2] = {s.channel_gain[static_cast<size_t>(bayer_channel(s.output, r, roi.x))],
                            s.channel_gain[static_cast<size_t>(bayer_channel(s.output, r, roi.x + 1))]};
        for (int c = 0; c < roi.width; ++c) value[static_cast<size_t>(c)] *= g[c & 1];
      } else {
        for (int c = 0; c < n; ++c) value[static_cast<size_t>(c)] *= s.channel_gain[static_cast<size_t>(2 - c % 3)];
      }
    }
    if (noisy) {
      // Value index i = (row, column, channel) in the whole image; one hash per aligned group of four.
      const std::uint64_t first = (static_cast<std::uint64_t>(r) * static_cast<std::uint64_t>(s.width) + roi.x) * channels;
      const std::uint64_t last = first + static_cast<std::uint64_t>(n);
      auto group_bits = [&](std::uint64_t group) { return splitmix64(key ^ (group * 0xd1b54a32d192ed03ULL)); };
      auto partial_group = [&](std::uint64_t group) {
        const std::uint64_t bits = group_bits(group);
        for (std::uint64_t k = 0; k < 4; ++k) {
          const std::uint64_t i = 4 * group + k;
          if (i >= first && i < last) deviate[i - first] = quantiles[(bits >> (16 * k)) & 0xffff];
        }
      };
      const std::uint64_t whole_begin = (first + 3) >> 2, whole_end = last >> 2;  // groups wholly inside
      if (whole_begin > whole_end) {
        partial_group(first >> 2);
      } else {
        if (first & 3) partial_group(first >> 2);
        float* d = deviate.data() + (4 * whole_begin - first);
        std::uint64_t group = whole_begin;
#if defined(__x86_64__)
        if (sensor_avx512()) {
          const std::uint64_t count = (whole_end - group) / 8 * 8;
          group_deviates_avx512(key, group, count, quantiles.data(), d);
          group += count;
          d += 4 * count;
        }
        if (model::cpu_has_avx2()) {
          const std::uint64_t count = (whole_end - group) / 4 * 4;
          group_deviates_avx2(key, group, count, quantiles.data(), d);
          group += count;
          d += 4 * count;
        }
#endif
        for (; group < whole_end; ++group, d += 4) {
          const std::uint64_t bits = group_bits(group);
          d[0] = quantiles[bits & 0xffff];
          d[1] = quantiles[(bits >> 16) & 0xffff];
          d[2] = quantiles[(bits >> 32) & 0xffff];
          d[3] = quantiles[bits >> 48];
        }
        if (last & 3) partial_group(whole_end);
      }
    }
    // The DN go straight to the output row (the AVX2 path also looks the gamma table up).
    int done = 0;
#if defined(__x86_64__)
    if (sensor_avx512()) {
      done = photo_electrons_to_dn_avx512(value.data(), deviate.data(), n, white_e, read2, v_per_e, noisy, linear,
                                          linear ? nullptr : lut.data(), o, index.data());
    }
    if (model::cpu_has_avx2()) {
      done += photo_electrons_to_dn_avx2(value.data() + done, deviate.data() + done, n - done, white_e, read2, v_per_e, noisy,
                                         linear, linear ? nullptr : lut.data(), o + done, index.data() + done);
    }
#endif
    photo_electrons_to_dn(value.data() + done, deviate.data() + done, n - done, white_e, read2, v_per_e, noisy, linear,
                          o + done, index.data() + done);
    if (!linear) {
      // Plain pointers: through the uint8_t store the compiler would otherwise reload the
      // vectors' data pointers (thread_local) at every value.
      const std::uint8_t* __restrict table = lut.data();
      const std::int32_t* __restrict idx = index.data();
      std::uint8_t* __restrict dst = o;
      for (int j = done; j < n; ++j) dst[j] = table[idx[j]];
    }
  }
}

void expose(const SensorSettings& s, const cv::Mat& radiance, double exposure, std::uint64_t seed, cv::Mat& out) {
  out.create(s.height, s.width, s.output != SensorOutput::kBgr ? CV_8UC1 : CV_8UC3);
  expose_region(s, radiance, cv::Rect(0, 0, s.width, s.height), exposure, seed, out);
}

}  // namespace saccade::model::scene
