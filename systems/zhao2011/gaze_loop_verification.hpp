// `saccade verify` of Zhao et al.'s gaze loop (system kind gaze_loop), the one verify kind that
// is still partly built by hand: its inner loop is the servo-step system's own diagram
// (systems/step/servo_step_system.cpp) linearised at rest (linearise_servo_step), closed from
// the reference to the angle, T_s(z); the visual loop around it is written here,
//   L(z) = C_g(z) (f / delta) z^-m T_s(z),   C_g(z) = k_p + k_i T z / (z - 1)  [rad/px],
// because Zhao et al.'s diagram (systems/zhao2011/) has no public builder to linearise yet and
// its gaze law is the WeightedCentroidController, not this PI (docs/verification.md says what
// remains).
//
// Config keys (configs/verification/zhao_gaze_loop.yaml):
//   system: gaze_loop
//   system_config: PATH            the servo-step system config of the pan axis
//   operating_point: {angle_rad}
//   vision: {focal_length_m, pixel_pitch [m], latency_frames}
//   gaze: {kp_rad_per_px, ki_rad_per_px_s}
//   spec, monte_carlo (DcMotorParams fields)
#pragma once

#include <memory>

#include "model/config/yaml_config.hpp"
#include "verification/verify_config.hpp"

namespace saccade::systems::zhao2011 {

/// The VerifySystem of a `system: gaze_loop` config. @throws model::config::ConfigError
std::shared_ptr<const verification::VerifySystem> make_gaze_loop_verification(const model::config::ConfigNode& root);

}  // namespace saccade::systems::zhao2011
