// eq. (8) of Zhao et al. for 8-bit RGB colours without division or floating point on the
// per-pixel path: small lookup tables built once from the reference decision
// (is_target_rgb), so the fast decision equals the reference for every 8-bit colour.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>

#include "estimation/hue_segmentation.hpp"

namespace saccade::estimation {

/// eq. (8) on integer channels r, g, b in [0, 255]. With M = max, m = min, d = M - m and the
/// hexcone perimeter coordinate P = H_std d / 60, an integer in [0, 6d):
///   P = g - b (+ 6d if g < b) if M = r;  2d + b - r if M = g;  4d + r - g otherwise,
/// the three conditions become
///   V > thetaV  <=>  M >= v_min_,
///   S > thetaS  <=>  d >= d_min_[M],
///   |H - H0| < thetaH  <=>  (P - p_start_[d]) mod 6d < p_length_[d]
/// (the selected hues of one chroma d form one arc, i.e. one cyclic run of P). The tables are
/// filled by evaluating is_target_rgb's conditions on every (M, d) and (d, P), so the result is
/// identical to the reference on all 2^24 colours. 3 kB, fits in L1.
class HueDecisionTable {
 public:
  /// @throws std::invalid_argument if the thresholds are invalid (see validate)
  explicit HueDecisionTable(const HueThresholds& thresholds);

  /// Zhao et al., eq. (8) for one 8-bit colour (branch-free: edge pixels of a blob, whose
  /// outcome is unpredictable, cost no mispredicted branches).
  bool accepts(int r, int g, int b) const noexcept {
    const int mx = std::max(r, std::max(g, b));
    const int mn = std::min(r, std::min(g, b));
    const int d = mx - mn;
    const int six_d = 6 * d;
    // Ties resolved in the order r, g, b as in rgb_to_hsv; selections by all-ones masks, not
    // by branches (the compiler turns ternaries on unpredictable data into jumps).
    const int max_is_r = -static_cast<int>(mx == r);
    const int max_is_g = -static_cast<int>(mx == g) & ~max_is_r;
    const int max_is_b = ~(max_is_r | max_is_g);
    const int p_r = g - b + (-static_cast<int>(g < b) & six_d);
    const int p_g = 2 * d + b - r;
    const int p_b = 4 * d + r - g;
    const int p = (p_r & max_is_r) | (p_g & max_is_g) | (p_b & max_is_b);
    int q = p - p_start_[static_cast<std::size_t>(d)];
    q += (q >> 31) & six_d;  // q < 0: one turn up
    return (mx >= v_min_) & (d >= d_min_[static_cast<std::size_t>(mx)]) &
           (q < p_length_[static_cast<std::size_t>(d)]);
  }

  /// Least max(r, g, b) that passes V > thetaV (256: none).
  int value_level() const noexcept { return v_min_; }
  /// Least chroma max - min that passes S > thetaS at max(r, g, b) = mx in [0, 255] (mx + 1:
  /// none, the chroma cannot exceed mx).
  int chroma_min(int mx) const noexcept { return d_min_[static_cast<std::size_t>(mx)]; }

 private:
  int v_min_ = 256;
  std::array<std::int32_t, 256> d_min_{};
  std::array<std::int32_t, 256> p_start_{};
  std::array<std::int32_t, 256> p_length_{};
};

}  // namespace saccade::estimation
