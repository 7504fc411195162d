// Which clock a `saccade run` loop runs on (`--clock wall|lockstep`) and what a lockstep run
// needs around its devices (DESIGN.md section 8, docs/fixed-rate-loop.md):
//   wall      SteadyClock: absolute deadlines in real time, for real devices (the default);
//   lockstep  LockstepClock: the simulated world's time. Only simulated devices may take
//             part: `sim:` cameras, devsim+ pan-tilt and zoom-focus units (devsim+ptu:,
//             devsim+dynamixel:, devsim+visca:, devsim+visca-ip:), the simulated motor. A config that
//             names a real device is refused when it is read (exit 2, naming the key and the
//             device), before anything opens.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "hw/clock.hpp"
#include "hw/driver_defaults.hpp"
#include "hw/loop_device.hpp"
#include "model/config/yaml_config.hpp"

namespace saccade::hw {

class PanTiltLoopDevice;
class ZoomFocusLoopDevice;
namespace camera {
class CameraSetDevice;
}

enum class RunClock { kWall, kLockstep };

/// "wall" or "lockstep".
[[nodiscard]] std::string_view to_string(RunClock clock);
/// @throws std::invalid_argument naming the accepted values.
[[nodiscard]] RunClock parse_run_clock(std::string_view text);

/// The loop's clock: a SteadyClock with `spin_margin` [s] (wall) or a LockstepClock at 0.
[[nodiscard]] std::unique_ptr<Clock> make_run_clock(RunClock clock, double spin_margin);

/// Lockstep only: fails `node`.`key` unless `uri` is a simulated pan-tilt or zoom-focus unit (devsim+...).
void require_simulated_pan_tilt(RunClock clock, const model::config::ConfigNode& node, const std::string& key,
                                const std::string& uri);
/// What the run's unit drivers get (hw/driver_defaults.hpp). On the wall clock nothing: each
/// driver's reply timeout (the URI's timeout_ms, else 20 ms / 100 ms), which models a real link.
/// Lockstep: every reply timeout raised to LockstepClock::kSettleTimeout (min_reply_timeout).
/// The simulated world stands still while the loop waits for a reply, so a reply late in wall
/// time (a loaded machine) is no link fault there; with the real-time timeouts a descheduled
/// simulator thread cost a reading, and two runs of one config differed (also through a shipped
/// config's wall-clock timeout_ms=500 on a VISCA link under stress-ng).
[[nodiscard]] DriverDefaults driver_defaults(RunClock clock);
/// Lockstep only: fails `root`.cameras naming the first camera whose URI is not `sim:`.
void require_simulated_cameras(RunClock clock, const model::config::ConfigNode& root,
                               const std::vector<std::string>& names, const std::vector<std::string>& uris);

/// On a LockstepClock (nothing otherwise): puts the simulator behind every unit and lens on the
/// world clock and registers it as a participant (once: a simulated VISCA camera is behind a
/// unit and a lens), then the cameras (motion before the frames that see it). Call after the
/// devices are built and before the loop starts.
/// @throws std::logic_error for a device that is not simulated (the config check refuses those).
void join_lockstep(Clock& clock, const std::vector<PanTiltLoopDevice*>& units, camera::CameraSetDevice* cameras,
                   const std::vector<ZoomFocusLoopDevice*>& lenses = {});

}  // namespace saccade::hw
