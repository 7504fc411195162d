// Builds a pan-tilt driver from a device URI (the form configs and `saccade run` use).
//
//   ptu:/dev/ttyUSB0?baud=38400                 FLIR/DP PTU on a serial port
//   ptu+tcp://192.168.1.110:4000                 PTU through TCP (E-series network port, bridges)
//   dynamixel:/dev/ttyUSB0?baud=4000000&ids=1,2  two X-series servos (pan ID, tilt ID)
//   devsim+dynamixel:?ids=1,2                    simulated servos (DynamixelSimulator) on a pty
//   devsim+ptu:                                  a simulated PTU (PtuSimulator) on a pty
//   visca:/dev/ttyUSB0?baud=9600&address=1      a VISCA PTZ camera's head (hw/visca/visca_uri.hpp;
//   visca-ip:HOST[:52381], devsim+visca:NAME,    also its zoom-focus unit, hw/zoom_focus_uri.hpp)
//   devsim+visca-ip:NAME
// devsim+ forms also take the simulator's link-fault keys (drop_every, corrupt_every,
// disconnect_every_s, disconnect_phase_s, reconnect_after_s, quiet_replies, fault_seed;
// hw/devsim/link_fault_schedule.hpp), for soak runs (bench/soak.sh, docs/soak.md).
// Optional keys: mode=velocity|position, timeout_ms=<per reply, 1..60000>, for ptu accel=<rad/s^2>
// (the acceleration PA/TA programmed at start-up and read back), and for dynamixel
// watchdog_ms=<multiple of 20> and fast_sync_read=auto|on|off (auto: Fast Sync Read when both
// servos' model number and firmware support it). Defaults: PTU 38400 baud, Dynamixel 57600 baud (factory),
// ids=1,2, velocity mode.
// The devsim+ forms start the simulator on the master side of a pseudo-terminal (openpty)
// at once and connect the normal driver (the dynamixel: / ptu: form, with the same keys) to
// its slave side, so everything from termios up is the real driver path; no path is given
// (the pty's). The returned device is a devsim::DevsimPanTilt, whose true_angles() are the
// simulator's motion model (for simulated cameras). devsim+dynamixel: also takes the
// simulator's motion-model keys sim_accel_rad_s2=<acceleration limit, default 47.96> and
// sim_position_gain=<position-mode gain [1/s], default 10> (DynamixelSimConfig), which it
// keeps from the driver. Simulated servos start at the zero count
// (0 rad) with firmware 46, which answers Fast Sync Read; the simulated PTU at position 0,
// with the simulator's default model.
// Host limits (the safety supervisor's) are programmed into units that take them: for
// Dynamixel the position limits (48/52) and the velocity limit (44, one value for both axes:
// the larger of the two axes' rates, a backstop above the supervisor's per-axis limit). The
// PTU reports its own limits at start-up and takes none.
#pragma once

#include <memory>
#include <optional>
#include <string_view>

#include "hw/driver_defaults.hpp"
#include "hw/pan_tilt_device.hpp"

namespace saccade::hw {

/// Returns an unconfigured driver for `uri`, with `host_limits` programmed where the unit
/// takes limits (see above), and `defaults` (hw/driver_defaults.hpp) where the URI sets no
/// value of its own.
/// @throws std::invalid_argument naming the URI and the offending part (scheme, key, value).
std::unique_ptr<PanTiltDevice> make_pan_tilt(std::string_view uri, std::string_view name = "pan_tilt",
                                             const std::optional<PanTiltLimits>& host_limits = std::nullopt,
                                             const DriverDefaults& defaults = {});

}  // namespace saccade::hw
