// The conservative screen of the fused Bayer front end (bayer_front_end.hpp): the exact
// bilinear demosaic of a whole pixel row in 8-bit SIMD lanes, and on it a necessary condition
// of Zhao et al.'s eq. (8) made of byte compares, which can only discard pixels that eq. (8)
// rejects. The pixels it keeps (the survivors, with their demosaiced colour) are then decided
// exactly by HueDecisionTable. Built for AVX2 and for the SSE2 baseline; the CPU picks at run
// time.
#pragma once

#include <array>
#include <cstdint>

#include "estimation/hue_decision_table.hpp"
#include "estimation/hue_segmentation.hpp"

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

struct ScreenSetup {
  std::array<ScreenGroup, 3> groups{};
  int group_count = 0;
  int group_mask = 0;  ///< bit c set if a group has channel c
  /// Colour (0 R, 1 G, 2 B) of the sites (x & 1, y & 1), index (y & 1) * 2 + (x & 1).
  std::array<int, 4> colour{};
};

/// The groups for eq. (8) with these thresholds (table: the same thresholds' decision table).
ScreenSetup make_screen_setup(const HueThresholds& thresholds, const HueDecisionTable& table,
                              const std::array<int, 4>& colour);

/// Whether one colour passes the necessary condition (scalar form of the SIMD test).
bool screen_passes(const ScreenSetup& setup, int r, int g, int b) noexcept;

/// A pixel kept by the screen: its column and its exact demosaiced colour.
struct Survivor {
  std::int32_t x;
  std::uint8_t r, g, b;
};

/// Lanes of padding a plane row needs on each side (loads of index -1 .. n + kPlanePad - 1).
inline constexpr int kPlanePad = 64;

/// Splits one raw row of 2 n pixels into its even columns e[0..n) and odd columns o[0..n), and
/// writes the reflect-101 neighbours o[-1] = o[0] and e[n] = e[n - 1] (pixel columns -1 and 2n).
using DeinterleaveFn = void (*)(const std::uint8_t* raw, int n, std::uint8_t* e, std::uint8_t* o);

/// Screens one pixel row of row parity `row_parity`: planes[r][p] are the even (p = 0) and odd
/// (p = 1) column planes of the rows above (r = 0), this one (r = 1) and below (r = 2), each
/// written by the deinterleave function (reflect-101 rows at the frame's top and bottom are the
/// caller's). Writes the survivors to out (room for 2 n; block by block, even columns first) and
/// returns how many.
using ScreenRowFn = int (*)(const ScreenSetup& setup, const std::uint8_t* const (&planes)[3][2], int n,
                            int row_parity, Survivor* out);

struct ScreenKernels {
  DeinterleaveFn deinterleave;
  ScreenRowFn screen_row;
  const char* isa;  ///< "avx2" or "sse2"
};

/// The kernels for this CPU (AVX2 if __builtin_cpu_supports("avx2"), else SSE2).
const ScreenKernels& screen_kernels() noexcept;
/// The SSE2 kernels, whatever the CPU (for the tests: both builds must agree).
const ScreenKernels& sse2_screen_kernels() noexcept;

}  // namespace saccade::estimation::internal
