// Construction of the eq. (8) lookup tables from the reference conditions.
#include "estimation/hue_decision_table.hpp"

#include <stdexcept>
#include <string>

namespace saccade::estimation {

HueDecisionTable::HueDecisionTable(const HueThresholds& t) {
  validate(t);
  // V > thetaV: v = M exactly in rgb_to_hsv.
  for (int mx = 0; mx <= 255; ++mx) {
    if (static_cast<double>(mx) > t.value_min) {
      v_min_ = mx;
      break;
    }
  }
  // S > thetaS with s = d / M as rgb_to_hsv computes it; monotone in d.
  for (int mx = 0; mx <= 255; ++mx) {
    int d = 0;
    while (d <= mx && !(mx > 0 && static_cast<double>(d) / mx > t.saturation_min)) {
      ++d;
    }
    d_min_[static_cast<std::size_t>(mx)] = static_cast<std::int32_t>(d);  // 256: never
  }
  // |H - H0| < thetaH on H = 60 P / d + offset. The selected P of one d are a cyclic run:
  // find its first element (selected, predecessor not) and its length.
  p_start_[0] = 0;
  p_length_[0] = 0;
  for (int d = 1; d <= 255; ++d) {
    const int n = 6 * d;
    const auto selected = [&](int p) {
      const double h = 60.0 * ((p % n + n) % n) / d;
      return hue_distance_deg(h + t.hue_offset_deg, t.hue_center_deg) < t.hue_half_width_deg;
    };
    int count = 0;
    int start = -1;
    for (int p = 0; p < n; ++p) {
      if (selected(p)) {
        ++count;
        if (!selected(p - 1)) {
          if (start >= 0) {
            throw std::logic_error("HueDecisionTable: selected hues of chroma " +
                                   std::to_string(d) + " are not one arc");
          }
          start = p;
        }
      }
    }
    p_start_[static_cast<std::size_t>(d)] = static_cast<std::int32_t>(start < 0 ? 0 : start);
    p_length_[static_cast<std::size_t>(d)] = static_cast<std::int32_t>(count);
  }
}

}  // namespace saccade::estimation
