// What a run gives every unit driver it builds from a URI (pan-tilt and zoom-focus units,
// hw/pan_tilt_uri.hpp, hw/zoom_focus_uri.hpp) where the URI says nothing itself: the
// configuration layer's channel from the run (its clock, hw/run/run_clock.hpp driver_defaults)
// to the drivers' settings. The reply timeout is the URI's timeout_ms, else the driver's own
// default, raised to min_reply_timeout where the run sets one.
#pragma once

#include <chrono>
#include <optional>

namespace saccade::hw {

struct DriverDefaults {
  /// The least any reply of the real-time path is given, whatever the URI or the driver's own
  /// default (DYNAMIXEL 20 ms per status, PTU and VISCA 100 ms per reply) says; nullopt: no
  /// floor. On the world's
  /// clock (lockstep) a URI's timeout_ms is a wall-time bound written for a real link: there a
  /// loaded machine that deschedules a simulator longer than it would turn a late reply into a
  /// device error and the run into a different run (seen: a `timeout_ms=500` VISCA reply under
  /// `stress-ng --cpu 2`, Oike2007ViscaRun.LockstepRunIsAFunctionOfItsConfigOnBothTransports).
  std::optional<std::chrono::milliseconds> min_reply_timeout;

  /// `timeout` (any duration type) raised to min_reply_timeout.
  template <class Duration>
  [[nodiscard]] Duration floored(Duration timeout) const {
    return min_reply_timeout && timeout < *min_reply_timeout ? Duration(*min_reply_timeout) : timeout;
  }
};

}  // namespace saccade::hw
