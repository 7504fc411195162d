// Shared by the motor identification tests: the simulated sensors (16-bit encoder, 2 mA current
// noise) and the short log chirp whose fits are cheap enough to repeat over seeds.
#pragma once

#include <cmath>
#include <numbers>

#include "identification/motor/excitation_log.hpp"
#include "identification/motor/input_design.hpp"

namespace saccade::identification::motor::test_logs {

inline constexpr double kCounts = 65536.0;     // q = 9.59e-5 rad
inline constexpr double kCurrentNoise = 2e-3;  // A
inline const double kAngleNoise = 2.0 * std::numbers::pi / kCounts / std::sqrt(12.0);  // quantisation std, rad

/// Encoder of kCounts per revolution, the current logged (with kCurrentNoise) or not.
inline SensorModel sensors(bool current) {
  SensorModel s;
  s.encoder_counts_per_rev = kCounts;
  s.log_current = current;
  s.current_noise_std = kCurrentNoise;
  return s;
}

/// A 0.15 s logarithmic chirp 0.5 -> 150 Hz at 3 V, sampled at 1 kHz.
inline InputSignal short_chirp() {
  InputDesign chirp;
  chirp.kind = InputKind::kChirp;
  chirp.sweep = ChirpSweep::kLog;
  chirp.amplitude = 3.0;
  chirp.f0 = 0.5;
  chirp.f1 = 150.0;
  chirp.duration = 0.15;
  return design_input(chirp, 1e-3);
}

}  // namespace saccade::identification::motor::test_logs
