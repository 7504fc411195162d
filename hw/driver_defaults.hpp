// What a run gives every unit driver it builds from a URI (pan-tilt and zoom-focus units,
// hw/pan_tilt_uri.hpp, hw/zoom_focus_uri.hpp) where the URI says nothing itself: the
// configuration layer's channel from the run (its clock, hw/run/run_clock.hpp driver_defaults)
// to the drivers' settings. A key the URI sets (timeout_ms=...) wins over reply_timeout; an
// empty value leaves the driver's own default. min_reply_timeout is a floor under either.
#pragma once

#include <chrono>
#include <optional>

namespace saccade::hw {

struct DriverDefaults {
  /// Per-reply timeout of the real-time path; nullopt: the driver's own (DYNAMIXEL 20 ms per
  /// status, PTU and VISCA 100 ms per reply).
  std::optional<std::chrono::milliseconds> reply_timeout;
  /// The least any reply is given, whatever the URI says; nullopt: no floor. On the world's
  /// clock (lockstep) a URI's timeout_ms is a wall-time bound written for a real link: there a
  /// loaded machine that deschedules a simulator longer than it would turn a late reply into a
  /// device error and the run into a different run (seen: a `timeout_ms=500` VISCA reply under
  /// `stress-ng --cpu 2`, Oike2007ViscaRun.LockstepRunIsAFunctionOfItsConfigOnBothTransports).
  std::optional<std::chrono::milliseconds> min_reply_timeout;

  /// `timeout` raised to min_reply_timeout.
  [[nodiscard]] std::chrono::milliseconds floored(std::chrono::milliseconds timeout) const {
    return min_reply_timeout && *min_reply_timeout > timeout ? *min_reply_timeout : timeout;
  }
};

}  // namespace saccade::hw
