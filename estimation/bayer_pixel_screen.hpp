// The conservative screen of the fused Bayer front end (bayer_front_end.hpp): the exact
// bilinear demosaic of a whole frame, row by row, in 8-bit SIMD lanes; on it a necessary
// condition of Zhao et al.'s eq. (8) made of byte compares, which can only discard pixels that
// eq. (8) rejects; then, for the pixels it keeps (the survivors), a sufficient condition and its
// converse in SIMD and HueDecisionTable for the rest, summed into eq. (9)-(12). Built for AVX2
// and for the SSE2 baseline; the CPU picks at run time.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "estimation/hue_decision_table.hpp"
#include "estimation/hue_segmentation.hpp"
#include "estimation/image_moments.hpp"

namespace saccade::estimation::internal {

/// The necessary condition, one group per channel c that is the largest channel in some hexcone
/// sector the hue window touches. A colour (R, G, B) passes if for some group
///   x_c >= v_min  and  x_c - x_o >= k_o for both other channels o (terms with k_o <= 0 dropped).
///
/// Why it is necessary (why the screen never discards a pixel eq. (8) accepts). Let a colour be
/// accepted, M = max, m = min, d = M - m. Its hue lies in the window, in some sector
/// [60 j, 60 j + 60) of the standard hexcone with channel roles (max c, mid, min) and position
/// f = (h - 60 j) / 60 in [fa_j, fb_j], the part of the window inside the sector; there
/// mid - min = f d and max - mid = (1 - f) d where the hue rises with (mid - min) (even j), and
/// max - mid = f d, mid - min = (1 - f) d where it falls (odd j). eq. (8) needs V = M > thetaV,
/// i.e. M >= v_min (HueDecisionTable's level), and S > thetaS, i.e. d >= d_min(M) >= d_min(v_min)
/// =: d0 (d_min is non-decreasing in M). Hence x_c - x_min = d >= d0 and x_c - x_mid >=
/// (1 - fb_j) d0 (rising) or fa_j d0 (falling). The channels are integers, so each bound may be
/// rounded up; k_o is the smallest such bound over the group's sectors (a pixel of any of them
/// passes), lowered by a margin of 1e-6 against the rounding of fa, fb. The test
/// BayerPixelScreen.PassesEveryColourEq8Accepts checks this on all 2^24 colours, and
/// BayerPixelScreen.KernelDemosaicIsExact the exactness of the SIMD demosaic; with both, the
/// screened front end equals the exhaustive one on every frame.
struct ScreenGroup {
  int channel = 0;              ///< c: 0 = R, 1 = G, 2 = B
  int v_min = 256;              ///< x_c >= v_min
  std::array<int, 2> other{};   ///< the two other channels
  std::array<int, 2> k{};       ///< x_c - x_other >= k (unused when <= 0)
};

/// A sufficient condition of eq. (8) on the colours whose largest channel is c: the screen's
/// survivors that meet it are selected without the table (most of a target's pixels), the
/// others go to HueDecisionTable. With m = min of the other two channels, d = x_c - m and
/// t = (x_next - x_prev) / d, where (next, prev) = (G, B) for R, (B, R) for G, (R, G) for B,
/// the standard hue of such a colour is 120 c + 60 t deg (exactly, ties included: the hexcone
/// formulas agree where two channels tie). It holds if
///   x_c >= x_o (both others),  x_c >= v_min,  m <= x_c >> shift_s,
///   x_next - x_prev <= d >> shift_up  and  x_prev - x_next <= d >> shift_down.
/// Why it is sufficient: V is x_c >= v_min exactly; m <= x_c / 2^shift_s gives
/// S = d / x_c >= 1 - 2^-shift_s, chosen > thetaS + 1e-9; the last two give
/// t in [-2^-shift_down, 2^-shift_up], chosen inside the window's part (t_lo, t_hi) of the
/// sector pair around c's primary hue with a margin of 1e-6 (6e-5 deg, far above the double
/// rounding of the reference). Enabled only where the window contains c's primary hue
/// (120 c deg) and 1 - 2^-7 > thetaS; BayerPixelScreen.PassesEveryColourEq8Accepts checks it
/// on all 2^24 colours.
struct SureGroup {
  bool enabled = false;
  int channel = 0;      ///< c: 0 = R, 1 = G, 2 = B
  int v_min = 256;      ///< x_c >= v_min
  int shift_s = 0;      ///< S: min(others) <= x_c >> shift_s
  int shift_up = 0;     ///< hue: x_next - x_prev <= d >> shift_up
  int shift_down = 0;   ///< hue: x_prev - x_next <= d >> shift_down
  /// The converse for the survivors it leaves: where x_c >= both others and
  /// x_next - x_prev > d >> reject_up (t > 2^-reject_up), or x_prev - x_next > d >> reject_down,
  /// the hue is outside the window and eq. (8) rejects. -1: no such bound. Chosen so that the
  /// hues 120 c + 60 [2^-k, 1] (or 120 c - 60 [2^-k, 1]) lie outside the window by 1e-6 deg
  /// (checked with the others on all 2^24 colours).
  int reject_up = -1;
  int reject_down = -1;
};

struct ScreenSetup {
  std::array<ScreenGroup, 3> groups{};
  int group_count = 0;
  int group_mask = 0;  ///< bit c set if a group has channel c
  /// sure[c]: the sufficient condition for largest channel c (enabled only if group c exists).
  std::array<SureGroup, 3> sure{};
  /// Colour (0 R, 1 G, 2 B) of the sites (x & 1, y & 1), index (y & 1) * 2 + (x & 1).
  std::array<int, 4> colour{};
};

/// The groups for eq. (8) with these thresholds (table: the same thresholds' decision table).
ScreenSetup make_screen_setup(const HueThresholds& thresholds, const HueDecisionTable& table,
                              const std::array<int, 4>& colour);

/// Whether one colour passes the necessary condition (scalar form of the SIMD test).
bool screen_passes(const ScreenSetup& setup, int r, int g, int b) noexcept;

/// Whether one colour meets the sufficient condition (scalar form of the SIMD test).
bool sure_accepts(const ScreenSetup& setup, int r, int g, int b) noexcept;

/// Whether one colour is rejected by SureGroup's converse bounds (scalar form of the SIMD test).
bool sure_rejects(const ScreenSetup& setup, int r, int g, int b) noexcept;

/// Largest frame width [px] the kernels take (their row planes live on the stack).
inline constexpr int kMaxScreenWidth = 2048;

/// Lanes of padding a plane row has on each side (loads of index -1 .. n + kPlanePad - 1).
inline constexpr int kPlanePad = 64;

/// Receives one pixel the screen keeps: column x, row y and its exact demosaiced colour.
using SurvivorFn = void (*)(void* context, int x, int y, std::uint8_t r, std::uint8_t g, std::uint8_t b);

/// The screened front end on one frame (even width in [4, kMaxScreenWidth], even height >= 4,
/// rows `step` bytes apart, colour layout setup.colour): every pixel row is demosaiced exactly
/// in SIMD lanes, the pixels failing the necessary condition are dropped, eq. (8) (`table`,
/// the same thresholds as setup) decides the rest, and the selected pixels are summed into
/// eq. (9), (10) and (12).
using FrameMomentsFn = ImageMoments (*)(const ScreenSetup& setup, const HueDecisionTable& table,
                                        const std::uint8_t* frame, std::ptrdiff_t step, int width, int height);

/// The same screen on one frame, handing every pixel it keeps to visit (rows in order; within a
/// row block by block of 2 kLanes pixels, even columns first). The inspectable path: tests and
/// BayerHueFrontEnd::binary_image.
using FrameSurvivorsFn = void (*)(const ScreenSetup& setup, const std::uint8_t* frame, std::ptrdiff_t step,
                                  int width, int height, SurvivorFn visit, void* context);

struct ScreenKernels {
  FrameMomentsFn moments;
  FrameSurvivorsFn survivors;
  const char* isa;  ///< "avx2" or "sse2"
};

/// The kernels for this CPU (AVX2 if __builtin_cpu_supports("avx2"), else SSE2).
const ScreenKernels& screen_kernels() noexcept;
/// The SSE2 kernels, whatever the CPU (for the tests: both builds must agree).
const ScreenKernels& sse2_screen_kernels() noexcept;

}  // namespace saccade::estimation::internal
