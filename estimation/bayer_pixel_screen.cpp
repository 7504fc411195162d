// The pixel screen's necessary condition (from the eq. (8) thresholds) and its kernels: the
// kernel body (bayer_pixel_screen_kernel.inl) is compiled once with SSE2 (the x86-64 baseline)
// and once with __attribute__((target("avx2"))); screen_kernels() picks by
// model::cpu_has_avx2() (model/cpu_features.hpp). Other architectures get the SSE2-shaped body on plain scalar
// "vectors" of one byte.
#include "estimation/bayer_pixel_screen.hpp"
#include "model/cpu_features.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define SACCADE_SCREEN_X86 1
#endif

namespace saccade::estimation::internal {

namespace {

constexpr int kR = 0;
constexpr int kG = 1;
constexpr int kB = 2;

// Channel roles (max, mid, min) of the hexcone sector [60 j, 60 j + 60) deg and whether the hue
// rises with (mid - min) / d (even j) or falls with (max - mid) / d (odd j).
struct SectorRoles {
  int max, mid, min;
  bool rising;
};
constexpr std::array<SectorRoles, 6> kSectorRoles{{
    {kR, kG, kB, true},
    {kG, kR, kB, false},
    {kG, kB, kR, true},
    {kB, kG, kR, false},
    {kB, kR, kG, true},
    {kR, kB, kG, false},
}};

// Margin against the rounding of the window's ends [deg] and of the bounds [DN].
constexpr double kHueMarginDeg = 1e-6;
constexpr double kBoundMarginDn = 1e-6;

}  // namespace

ScreenSetup make_screen_setup(const HueThresholds& thresholds, const HueDecisionTable& table,
                              const std::array<int, 4>& colour) {
  ScreenSetup setup;
  setup.colour = colour;
  const int v_min = table.value_level();
  int d0 = 256;  // d_min(M) for the least admissible M (d_min is non-decreasing; min for safety)
  for (int m = std::min(v_min, 255); m <= 255; ++m) {
    d0 = std::min(d0, table.chroma_min(m));
  }
  // The window (c - thetaH, c + thetaH) in standard hue, widened by the margin.
  const double c = wrap_hue_deg(thresholds.hue_center_deg - thresholds.hue_offset_deg);
  const double half = thresholds.hue_half_width_deg + kHueMarginDeg;
  constexpr double kNever = std::numeric_limits<double>::infinity();
  std::array<std::array<double, 3>, 3> bound{};  // bound[max][o]: least x_max - x_o, or infinity
  for (auto& row : bound) {
    row.fill(kNever);
  }
  for (int j = 0; j < 6; ++j) {
    double fa = kNever;
    double fb = -kNever;
    for (const double shift : {-360.0, 0.0, 360.0}) {
      const double lo = std::max(60.0 * j, c - half + shift);
      const double hi = std::min(60.0 * (j + 1), c + half + shift);
      if (lo <= hi) {
        fa = std::min(fa, (lo - 60.0 * j) / 60.0);
        fb = std::max(fb, (hi - 60.0 * j) / 60.0);
      }
    }
    if (!(fa <= fb)) {
      continue;  // the window misses this sector
    }
    fa = std::clamp(fa, 0.0, 1.0);
    fb = std::clamp(fb, 0.0, 1.0);
    const SectorRoles& r = kSectorRoles[static_cast<std::size_t>(j)];
    auto& b = bound[static_cast<std::size_t>(r.max)];
    const double max_minus_mid = (r.rising ? 1.0 - fb : fa) * d0;
    b[static_cast<std::size_t>(r.min)] = std::min(b[static_cast<std::size_t>(r.min)], static_cast<double>(d0));
    b[static_cast<std::size_t>(r.mid)] = std::min(b[static_cast<std::size_t>(r.mid)], max_minus_mid);
  }
  for (int ch = 0; ch < 3; ++ch) {
    const auto& b = bound[static_cast<std::size_t>(ch)];
    int other = 0;
    ScreenGroup g;
    g.channel = ch;
    g.v_min = v_min;
    bool used = false;
    for (int o = 0; o < 3; ++o) {
      if (o == ch) {
        continue;
      }
      const double value = b[static_cast<std::size_t>(o)];
      if (value == kNever) {
        continue;
      }
      used = true;
      g.other[static_cast<std::size_t>(other)] = o;
      g.k[static_cast<std::size_t>(other)] = static_cast<int>(std::ceil(value - kBoundMarginDn));
      ++other;
    }
    if (!used) {
      continue;  // no touched sector has this channel as its largest
    }
    // A channel that is the largest in a touched sector has both others bounded there.
    setup.groups[static_cast<std::size_t>(setup.group_count++)] = g;
    setup.group_mask |= 1 << ch;
  }
  // The sufficient condition (SureGroup) around each group channel's primary hue 120 c deg: the
  // window's part of the sector pair, in t = (hue - 120 c) / 60, is (t_lo, t_hi).
  constexpr double kSureMargin = 1e-6;
  constexpr int kMaxShift = 7;
  const auto largest_power_below = [](double bound) {  // least k with 2^-k < bound, -1 if none
    for (int k = 0; k <= kMaxShift; ++k) {
      if (std::ldexp(1.0, -k) < bound) {
        return k;
      }
    }
    return -1;
  };
  int shift_s = -1;
  for (int k = 1; k <= kMaxShift && shift_s < 0; ++k) {
    if (1.0 - std::ldexp(1.0, -k) > thresholds.saturation_min + 1e-9) {
      shift_s = k;
    }
  }
  for (int ch = 0; ch < 3; ++ch) {
    SureGroup& sure = setup.sure[static_cast<std::size_t>(ch)];
    sure.channel = ch;
    sure.v_min = v_min;
    const double offset = std::remainder(c - 120.0 * ch, 360.0);  // window centre from 120 c, [-180, 180]
    const double t_hi = (offset + thresholds.hue_half_width_deg) / 60.0 - kSureMargin;
    const double t_lo = (offset - thresholds.hue_half_width_deg) / 60.0 + kSureMargin;
    const int up = t_hi > 0.0 ? largest_power_below(t_hi) : -1;
    const int down = t_lo < 0.0 ? largest_power_below(-t_lo) : -1;
    // Converse: the largest k whose hues 120 c + 60 [2^-k, 1] (sign +1) or 120 c - 60 [2^-k, 1]
    // (sign -1) all lie in the window's complement [offset + half, offset - half + 360] (relative
    // to 120 c), narrowed by the margin.
    const auto reject_shift = [&](double sign) {
      const double gap_start = offset + thresholds.hue_half_width_deg + kSureMargin;
      const double gap_length = 360.0 - 2.0 * thresholds.hue_half_width_deg - 2.0 * kSureMargin;
      int best = -1;
      for (int k = 0; k <= kMaxShift; ++k) {
        const double lo = sign > 0 ? 60.0 * std::ldexp(1.0, -k) : -60.0;
        const double hi = sign > 0 ? 60.0 : -60.0 * std::ldexp(1.0, -k);
        const double start = gap_start + std::fmod(std::fmod(lo - gap_start, 360.0) + 360.0, 360.0);
        if (gap_length > 0.0 && start - gap_start + (hi - lo) <= gap_length) {
          best = k;
        }
      }
      return best;
    };
    if ((setup.group_mask & (1 << ch)) != 0) {
      sure.reject_up = reject_shift(1.0);
      sure.reject_down = reject_shift(-1.0);
    }
    if ((setup.group_mask & (1 << ch)) != 0 && v_min <= 255 && shift_s >= 0 && up >= 0 && down >= 0) {
      sure.enabled = true;
      sure.shift_s = shift_s;
      sure.shift_up = up;
      sure.shift_down = down;
    }
  }
  return setup;
}

bool screen_passes(const ScreenSetup& setup, int r, int g, int b) noexcept {
  const std::array<int, 3> x{r, g, b};
  for (int i = 0; i < setup.group_count; ++i) {
    const ScreenGroup& s = setup.groups[static_cast<std::size_t>(i)];
    const int top = x[static_cast<std::size_t>(s.channel)];
    bool pass = top >= s.v_min;
    for (std::size_t o = 0; o < 2; ++o) {
      if (s.k[o] > 0) {
        pass = pass && top - x[static_cast<std::size_t>(s.other[o])] >= s.k[o];
      }
    }
    if (pass) {
      return true;
    }
  }
  return false;
}

namespace {

// eq. (8) from the table on the survivors the sufficient condition leaves (the kernel sums the
// selected pixels into eq. (9), (10), (12) row by row and passes each row's sums here).
struct MomentsSink {
  static constexpr bool kSureAccept = true;  // the kernel may select by SureGroup without the table

  MomentsSink(const HueDecisionTable& t, int height) : table(t), last_y(height - 1) {}

  int decide(int /*x*/, int /*y*/, std::uint8_t r, std::uint8_t g, std::uint8_t b) const noexcept {
    return table.accepts(r, g, b) ? 1 : 0;  // Zhao et al., eq. (8)
  }
  // Row y's selected count, column sum and selected pixels at X = 0 or X = W - 1.
  void end_row(int y, int row_m0, int row_mx, int row_ends) noexcept {
    moments.m0 += row_m0;                                          // eq. (9)
    moments.mx += row_mx;                                          // eq. (10)
    moments.my += static_cast<std::int64_t>(row_m0) * y;           // eq. (10)
    moments.n_b += (y == 0 || y == last_y) ? row_m0 : row_ends;    // eq. (12)
  }

  const HueDecisionTable& table;
  int last_y;
  ImageMoments moments;
};

// Hands every survivor to a callback (no selection here: the sums stay 0).
struct VisitSink {
  static constexpr bool kSureAccept = false;

  int decide(int x, int y, std::uint8_t r, std::uint8_t g, std::uint8_t b) const {
    visit(context, x, y, r, g, b);
    return 0;
  }
  void end_row(int /*y*/, int /*row_m0*/, int /*row_mx*/, int /*row_ends*/) noexcept {}

  SurvivorFn visit;
  void* context;
};

// Sum of the set bits' indices of a 64-bit mask: bit j of the index counted 2^j times.
inline int bit_index_sum(std::uint64_t bits) noexcept {
  constexpr std::uint64_t kIndexBit[6] = {0xAAAAAAAAAAAAAAAAull, 0xCCCCCCCCCCCCCCCCull, 0xF0F0F0F0F0F0F0F0ull,
                                          0xFF00FF00FF00FF00ull, 0xFFFF0000FFFF0000ull, 0xFFFFFFFF00000000ull};
  int sum = 0;
  for (int j = 0; j < 6; ++j) {
    sum += __builtin_popcountll(bits & kIndexBit[j]) << j;
  }
  return sum;
}

}  // namespace

bool sure_accepts(const ScreenSetup& setup, int r, int g, int b) noexcept {
  const std::array<int, 3> x{r, g, b};
  for (const SureGroup& s : setup.sure) {
    if (!s.enabled) {
      continue;
    }
    const int top = x[static_cast<std::size_t>(s.channel)];
    const int next = x[static_cast<std::size_t>((s.channel + 1) % 3)];
    const int prev = x[static_cast<std::size_t>((s.channel + 2) % 3)];
    const int m = std::min(next, prev);
    const int d = top - m;
    if (top >= next && top >= prev && top >= s.v_min && m <= (top >> s.shift_s) &&
        next - prev <= (d >> s.shift_up) && prev - next <= (d >> s.shift_down)) {
      return true;
    }
  }
  return false;
}

bool sure_rejects(const ScreenSetup& setup, int r, int g, int b) noexcept {
  const std::array<int, 3> x{r, g, b};
  for (const SureGroup& s : setup.sure) {
    const int top = x[static_cast<std::size_t>(s.channel)];
    const int next = x[static_cast<std::size_t>((s.channel + 1) % 3)];
    const int prev = x[static_cast<std::size_t>((s.channel + 2) % 3)];
    if (top < next || top < prev) {
      continue;
    }
    const int d = top - std::min(next, prev);
    if ((s.reject_up >= 0 && next - prev > (d >> s.reject_up)) ||
        (s.reject_down >= 0 && prev - next > (d >> s.reject_down))) {
      return true;
    }
  }
  return false;
}

#if defined(SACCADE_SCREEN_X86)

namespace sse2 {
#define SACCADE_KERNEL_TARGET
using Vec = __m128i;
constexpr int kLanes = 16;
inline Vec load(const std::uint8_t* p) { return _mm_loadu_si128(reinterpret_cast<const __m128i*>(p)); }
inline void store(std::uint8_t* p, Vec v) { _mm_storeu_si128(reinterpret_cast<__m128i*>(p), v); }
inline Vec set1(int v) { return _mm_set1_epi8(static_cast<char>(v)); }
inline Vec avg(Vec a, Vec b) { return _mm_avg_epu8(a, b); }
inline Vec subs(Vec a, Vec b) { return _mm_subs_epu8(a, b); }
inline Vec adds(Vec a, Vec b) { return _mm_adds_epu8(a, b); }
inline Vec min8(Vec a, Vec b) { return _mm_min_epu8(a, b); }
struct Shift {
  __m128i count;
  Vec mask;
};
inline Shift make_shift(int k) { return Shift{_mm_cvtsi32_si128(k), set1(0xFF >> k)}; }
inline Vec srl8(Vec v, const Shift& s) { return _mm_and_si128(_mm_srl_epi16(v, s.count), s.mask); }
inline Vec max8(Vec a, Vec b) { return _mm_max_epu8(a, b); }
inline Vec and_(Vec a, Vec b) { return _mm_and_si128(a, b); }
inline Vec or_(Vec a, Vec b) { return _mm_or_si128(a, b); }
inline Vec xor_(Vec a, Vec b) { return _mm_xor_si128(a, b); }
inline Vec sub8(Vec a, Vec b) { return _mm_sub_epi8(a, b); }
inline std::uint64_t nonzero_bits(Vec v) {
  const int zero = _mm_movemask_epi8(_mm_cmpeq_epi8(v, _mm_setzero_si128()));
  return static_cast<std::uint64_t>(~zero & 0xFFFF);
}
inline bool any_nonzero(Vec v) { return _mm_movemask_epi8(_mm_cmpeq_epi8(v, _mm_setzero_si128())) != 0xFFFF; }
inline void deinterleave_block(const std::uint8_t* raw, std::uint8_t* e, std::uint8_t* o) {
  const Vec a = load(raw);
  const Vec b = load(raw + 16);
  const Vec low = _mm_set1_epi16(0x00FF);
  store(e, _mm_packus_epi16(_mm_and_si128(a, low), _mm_and_si128(b, low)));
  store(o, _mm_packus_epi16(_mm_srli_epi16(a, 8), _mm_srli_epi16(b, 8)));
}
#include "estimation/bayer_pixel_screen_kernel.inl"
#undef SACCADE_KERNEL_TARGET
}  // namespace sse2

namespace avx2 {
#define SACCADE_KERNEL_TARGET __attribute__((target("avx2")))
using Vec = __m256i;
constexpr int kLanes = 32;
SACCADE_KERNEL_TARGET inline Vec load(const std::uint8_t* p) {
  return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p));
}
SACCADE_KERNEL_TARGET inline void store(std::uint8_t* p, Vec v) {
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(p), v);
}
SACCADE_KERNEL_TARGET inline Vec set1(int v) { return _mm256_set1_epi8(static_cast<char>(v)); }
SACCADE_KERNEL_TARGET inline Vec avg(Vec a, Vec b) { return _mm256_avg_epu8(a, b); }
SACCADE_KERNEL_TARGET inline Vec subs(Vec a, Vec b) { return _mm256_subs_epu8(a, b); }
SACCADE_KERNEL_TARGET inline Vec adds(Vec a, Vec b) { return _mm256_adds_epu8(a, b); }
SACCADE_KERNEL_TARGET inline Vec min8(Vec a, Vec b) { return _mm256_min_epu8(a, b); }
struct Shift {
  __m128i count;
  Vec mask;
};
SACCADE_KERNEL_TARGET inline Shift make_shift(int k) { return Shift{_mm_cvtsi32_si128(k), set1(0xFF >> k)}; }
SACCADE_KERNEL_TARGET inline Vec srl8(Vec v, const Shift& s) {
  return _mm256_and_si256(_mm256_srl_epi16(v, s.count), s.mask);
}
SACCADE_KERNEL_TARGET inline Vec max8(Vec a, Vec b) { return _mm256_max_epu8(a, b); }
SACCADE_KERNEL_TARGET inline Vec and_(Vec a, Vec b) { return _mm256_and_si256(a, b); }
SACCADE_KERNEL_TARGET inline Vec or_(Vec a, Vec b) { return _mm256_or_si256(a, b); }
SACCADE_KERNEL_TARGET inline Vec xor_(Vec a, Vec b) { return _mm256_xor_si256(a, b); }
SACCADE_KERNEL_TARGET inline Vec sub8(Vec a, Vec b) { return _mm256_sub_epi8(a, b); }
SACCADE_KERNEL_TARGET inline std::uint64_t nonzero_bits(Vec v) {
  const auto zero = static_cast<std::uint32_t>(_mm256_movemask_epi8(_mm256_cmpeq_epi8(v, _mm256_setzero_si256())));
  return static_cast<std::uint64_t>(~zero);
}
SACCADE_KERNEL_TARGET inline bool any_nonzero(Vec v) { return _mm256_testz_si256(v, v) == 0; }
SACCADE_KERNEL_TARGET inline void deinterleave_block(const std::uint8_t* raw, std::uint8_t* e, std::uint8_t* o) {
  const Vec a = load(raw);
  const Vec b = load(raw + 32);
  const Vec low = _mm256_set1_epi16(0x00FF);
  // packus works per 128-bit half: reorder the 64-bit quarters 0, 2, 1, 3 afterwards.
  store(e, _mm256_permute4x64_epi64(_mm256_packus_epi16(_mm256_and_si256(a, low), _mm256_and_si256(b, low)), 0xD8));
  store(o, _mm256_permute4x64_epi64(_mm256_packus_epi16(_mm256_srli_epi16(a, 8), _mm256_srli_epi16(b, 8)), 0xD8));
}
#include "estimation/bayer_pixel_screen_kernel.inl"
#undef SACCADE_KERNEL_TARGET
}  // namespace avx2

#else  // not x86-64: one-byte "vectors"

namespace sse2 {
#define SACCADE_KERNEL_TARGET
using Vec = std::uint8_t;
constexpr int kLanes = 1;
inline Vec load(const std::uint8_t* p) { return *p; }
inline void store(std::uint8_t* p, Vec v) { *p = v; }
inline Vec set1(int v) { return static_cast<Vec>(v); }
inline Vec avg(Vec a, Vec b) { return static_cast<Vec>((a + b + 1) >> 1); }
inline Vec subs(Vec a, Vec b) { return static_cast<Vec>(a > b ? a - b : 0); }
inline Vec adds(Vec a, Vec b) { return static_cast<Vec>(a + b > 255 ? 255 : a + b); }
inline Vec min8(Vec a, Vec b) { return a < b ? a : b; }
struct Shift {
  int k;
};
inline Shift make_shift(int k) { return Shift{k}; }
inline Vec srl8(Vec v, const Shift& s) { return static_cast<Vec>(v >> s.k); }
inline Vec max8(Vec a, Vec b) { return a > b ? a : b; }
inline Vec and_(Vec a, Vec b) { return static_cast<Vec>(a & b); }
inline Vec or_(Vec a, Vec b) { return static_cast<Vec>(a | b); }
inline Vec xor_(Vec a, Vec b) { return static_cast<Vec>(a ^ b); }
inline Vec sub8(Vec a, Vec b) { return static_cast<Vec>(a - b); }
inline std::uint64_t nonzero_bits(Vec v) { return v != 0 ? 1u : 0u; }
inline bool any_nonzero(Vec v) { return v != 0; }
inline void deinterleave_block(const std::uint8_t* raw, std::uint8_t* e, std::uint8_t* o) {
  *e = raw[0];
  *o = raw[1];
}
#include "estimation/bayer_pixel_screen_kernel.inl"
#undef SACCADE_KERNEL_TARGET
}  // namespace sse2

#endif

const ScreenKernels& sse2_screen_kernels() noexcept {
  static const ScreenKernels kernels{&sse2::frame_moments, &sse2::frame_survivors, "sse2"};
  return kernels;
}

const ScreenKernels& screen_kernels() noexcept {
#if defined(SACCADE_SCREEN_X86)
  static const ScreenKernels avx2_kernels{&avx2::frame_moments, &avx2::frame_survivors, "avx2"};
  return model::cpu_has_avx2() ? avx2_kernels : sse2_screen_kernels();
#else
  return sse2_screen_kernels();
#endif
}

}  // namespace saccade::estimation::internal
