// `saccade verify` of Oike et al.'s active cameras (system kind oike2007): the system's own
// controller (add_oike_controller: pixel -> angle, the PIDs of eq. (14)-(18), the lost-target
// rule, the zoom/focus control) and its simulation boundary's plants (add_oike_plants: the PTU
// with its command delay line, the zoom lens, the focus mechanism), with a geometric
// measurement standing in for the render blocks and the K-means tracker
// (geometric_stereo_measurement.hpp), linearised block by block at the operating point
// (verification/diagram_linearization.hpp) and simulated.
//
// Config keys (configs/verification/oike2007.yaml; docs/verification.md):
//   system: oike2007
//   system_config: PATH              the Oike system config analysed (e.g. ../oike2007/pendulum.yaml:
//                                    frame rate, camera, ptu, zoom, focus, pid, lost_target, ...)
//   operating_points:                where the loop is linearised (one or more); the margins of
//                                    each are NAME.gain_margin_db, NAME.phase_margin_deg, ...; the
//                                    unprefixed margin metrics are the worst over the points
//     - name: NAME                   a-z, 0-9, _
//       target_position_m: [x, y, z] the target at rest in W (x right, y down, z forward, origin
//                                    midway between the units); each unit aimed at it
//       system_config: PATH          optional: this point's system (e.g. ../oike2007/head.yaml)
//   pid:                             optional: {pan: {kp, ki, kd}, tilt: {...}} replacing every
//                                    point's gains (other gains on the same system)
//   loop_break: block.port[i]        the input cut for the margins (default ptu_left_delay.u[0]:
//                                    the left unit's pan command into its PTU)
//   step_comparison:
//     target_offset_m: dx            a step of the target along x (lateral) at the first point,
//                                    the left unit's pan angle compared; amplitude = the pan
//     duration_s: D                  step it asks for [rad]
//   monte_carlo                      as for every verify config; parameters `servo_time_constant`
//                                    and `latency` of the PTU (the latency rounded to whole slots
//                                    of the config's delay line, ptu.delay_step)
//   spec                             as for every verify config (margins, poles; step metrics
//                                    of the step_comparison step: no prefix the simulation,
//                                    linear_ the linear model)
#pragma once

#include <memory>

#include "model/config/yaml_config.hpp"
#include "verification/verify_config.hpp"

namespace saccade::systems::oike2007 {

/// The VerifySystem of a `system: oike2007` config. @throws model::config::ConfigError
std::shared_ptr<const verification::VerifySystem> make_oike_verification(const model::config::ConfigNode& root);

}  // namespace saccade::systems::oike2007
