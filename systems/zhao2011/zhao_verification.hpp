// `saccade verify` of Zhao et al.'s head (system kind zhao2011): the system's own controller
// (add_zhao2011_controller: stereo eq. (14) and (7), the predictor, the weighted-centroid
// controller eq. (15)-(16) with its feed-forward, the lost-target rule) and its simulation
// boundary's actuator (add_zhao2011_actuator: velocity observer, JointServo, PanTiltPlatform),
// with a geometric point measurement standing in for the four renderers and the vision block
// (geometric_zhao_vision.hpp, the same one frame of processing latency), linearised block by
// block at the operating point (verification/diagram_linearization.hpp) and simulated.
//
// Config keys (configs/verification/zhao2011.yaml; docs/verification.md):
//   system: zhao2011
//   system_config: PATH              the Zhao system config analysed (e.g. ../zhao2011/rotation.yaml)
//   operating_point:
//     target_position_m: [x, y, z]   the target at rest in W; the head aimed at it
//   loop_break: block.port[i]        the input cut for the margins (default platform.voltage[0]:
//                                    the pan motor's voltage)
//   step_comparison:
//     target_offset_m: dx            a lateral step of the target; the pan angle compared
//     duration_s: D
//   spec, monte_carlo                as for every verify config; the Monte Carlo parameters are
//                                    DcMotorParams fields of the platform's pan motor (the
//                                    controller, feed-forward gain included, keeps its nominal values)
#pragma once

#include <memory>

#include "model/config/yaml_config.hpp"
#include "verification/verify_config.hpp"

namespace saccade::systems::zhao2011 {

/// The VerifySystem of a `system: zhao2011` config. @throws model::config::ConfigError
std::shared_ptr<const verification::VerifySystem> make_zhao_verification(const model::config::ConfigNode& root);

}  // namespace saccade::systems::zhao2011
