// The stalled-axis rule of the safety supervisor: a unit that answers but does not move (an
// unpowered amplifier, a blocked joint, a servo that ignores its goals) is a fault, not a
// unit the loop keeps commanding.
//
// Per axis, each cycle k, with the measured position p_k and the direction d_k the axis is
// commanded to move in (velocity commands: sign u_{k-1} where the previous supervised command
// |u_{k-1}| >= r_min; position commands: sign (u_{k-1} - p_k) where the goal is farther than
// s_tol from p_k; 0 otherwise):
//
//   the window restarts at (t_k, p_k)  when the axis is not commanded to move (d_k = 0), when
//                                      the direction has turned (d_k = -d_{k-1}), or when it
//                                      has moved |p_k - p_start| >= s_tol since the window began;
//   stall                              when it has been commanded one way through the whole
//                                      window for t_k - t_start >= t_stall and moved < s_tol,
//
// with s_tol = r_min t_stall / 2: half the least distance an axis commanded at r_min covers in
// t_stall, so a unit still accelerating (the supervisor's ramp, the unit's own profile) is not
// taken for a stalled one. The direction matters: a command that changes sign (a velocity loop
// chattering on late frames, +-0.2 rad/s every other cycle) moves a healthy axis back and forth
// within s_tol, and without the restart the rule took it for a stalled one (docs/safety.md).
// t_stall = 0 switches the rule off.
#pragma once

#include <cmath>

namespace saccade::hw::safety {

struct StallParams {
  double time = 0.0;      ///< t_stall, s; 0: off
  double min_rate = 0.05; ///< r_min, rad/s, > 0

  [[nodiscard]] bool enabled() const { return time > 0.0; }
  /// s_tol = r_min t_stall / 2 [rad].
  [[nodiscard]] double tolerance() const { return 0.5 * min_rate * time; }
};

/// One axis's window (no allocation; the supervisor holds one per axis).
class StallRule {
 public:
  // Nominal instants differ by rounding (0.15 - 0.10 < 0.05): within this, the time is reached.
  static constexpr double kTimeEpsilon = 1e-9;

  void reset() { started_ = false; }
  /// Feeds cycle k with the commanded direction d_k (-1, +1; 0: not commanded to move);
  /// returns true when the axis is stalled (see above).
  bool update(const StallParams& p, double t, double position, int direction) {
    if (!p.enabled()) return false;
    const bool turned = direction != 0 && direction_ != 0 && direction != direction_;
    if (!started_ || direction == 0 || turned || std::abs(position - start_position_) >= p.tolerance()) {
      started_ = true;
      start_time_ = t;
      start_position_ = position;
      direction_ = direction;
      return false;
    }
    // A window begun on a cycle not commanded (d = 0) runs from there: u_{k-1} drove the axis
    // from t_{k-1} on. It takes the direction of its first commanded cycle.
    direction_ = direction;
    return t - start_time_ + kTimeEpsilon >= p.time;
  }
  /// Distance moved since the window began [rad] (for the fault message).
  [[nodiscard]] double moved(double position) const { return std::abs(position - start_position_); }

 private:
  bool started_ = false;
  int direction_ = 0;
  double start_time_ = 0.0, start_position_ = 0.0;
};

}  // namespace saccade::hw::safety
